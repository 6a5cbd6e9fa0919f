#pragma once
// Counters: every rejected input is counted with its reason (never silently lost).
#include <array>
#include <cstddef>
#include <cstdint>

#include "plv/estimator/triangulation.hpp"

namespace plv {

enum class ImuReject : std::uint8_t { kNonFinite, kNonMonotonic, kGap, kOutOfRange, kBufferFull, kCount };

inline const char* to_string(ImuReject r) {
  switch (r) {
    case ImuReject::kNonFinite: return "non-finite sample";
    case ImuReject::kNonMonotonic: return "time not increasing";
    case ImuReject::kGap: return "gap over bound";
    case ImuReject::kOutOfRange: return "value out of range";
    case ImuReject::kBufferFull: return "buffer full";
    case ImuReject::kCount: break;
  }
  return "?";
}

enum class ObsReject : std::uint8_t { kNonFinite, kDuplicate, kStoreFull, kCount };

inline const char* to_string(ObsReject r) {
  switch (r) {
    case ObsReject::kNonFinite: return "non-finite or implausible coordinates";
    case ObsReject::kDuplicate: return "duplicate track id in one frame";
    case ObsReject::kStoreFull: return "track store full";
    case ObsReject::kCount: break;
  }
  return "?";
}

enum class FrameReject : std::uint8_t { kNotInitialized, kTimeBackwards, kCount };

/// Every counter of a filter since construction: the one source of truth (a frame's FrameReport is
/// derived from it, frame_report()). Counts are of events, never reset by Filter::initialize().
struct FilterStats {
  // IMU samples (Filter::add_imu).
  std::uint64_t imu_accepted = 0;
  std::array<std::uint64_t, static_cast<int>(ImuReject::kCount)> imu_rejected{};  ///< by ImuReject
  std::uint64_t imu_extrapolations = 0;  ///< frames propagated past the newest IMU sample
  // Frames (Filter::add_frame).
  std::uint64_t frames = 0;                                                            ///< frames accepted
  std::array<std::uint64_t, static_cast<int>(FrameReject::kCount)> frames_rejected{};  ///< by FrameReject
  std::array<std::uint64_t, static_cast<int>(ObsReject::kCount)> obs_rejected{};       ///< observations, by ObsReject
  // Point tracks offered to the update (ended, or on the clone being marginalised), by outcome.
  std::uint64_t tracks_used = 0;
  std::uint64_t tracks_too_short = 0;              ///< ended with fewer than min_track_length views
  std::uint64_t tracks_chi2 = 0;                   ///< rejected by the chi-square gate
  std::array<std::uint64_t, 8> tracks_geometry{};  ///< rejected by geometry, by TriangulationStatus
  // Line tracks, likewise.
  std::uint64_t lines_used = 0;
  std::uint64_t lines_too_short = 0;
  std::uint64_t lines_chi2 = 0;
  std::array<std::uint64_t, 8> lines_geometry{};  ///< by LineTriangulationStatus
  std::uint64_t vp_rows = 0;                      ///< VP measurement rows used (before projection)
  std::uint64_t lines_vp_dropped = 0;  ///< line tracks that failed the gate with their VP rows and were used without
  // Updates.
  std::uint64_t rows_stacked = 0;     ///< measurement rows used, after null-space projection
  std::uint64_t rows_compressed = 0;  ///< rows after compression (sum of the ranks)
  std::uint64_t updates = 0;          ///< EKF updates applied
  std::uint64_t update_failures = 0;  ///< innovation covariance not positive definite: update skipped

  std::uint64_t imu_rejected_total() const {
    std::uint64_t s = 0;
    for (auto v : imu_rejected) s += v;
    return s;
  }
  /// Point / line tracks rejected by geometry, all reasons together.
  std::uint64_t tracks_geometry_total() const {
    std::uint64_t s = 0;
    for (auto v : tracks_geometry) s += v;
    return s;
  }
  std::uint64_t lines_geometry_total() const {
    std::uint64_t s = 0;
    for (auto v : lines_geometry) s += v;
    return s;
  }
};

/// Outcome of one zero-velocity update (zupt_update.hpp, Filter::zero_velocity_update).
enum class ZuptStatus : std::uint8_t {
  kApplied,
  kChi2,                 ///< the innovation failed the gate: the platform is probably moving
  kBadInput,             ///< non-positive or non-finite sigma, or non-finite gyro mean
  kNotPositiveDefinite,  ///< S not positive definite, or a non-finite correction: skipped
  kNotInitialized,
};

inline const char* to_string(ZuptStatus s) {
  switch (s) {
    case ZuptStatus::kApplied: return "applied";
    case ZuptStatus::kChi2: return "chi-square gate";
    case ZuptStatus::kBadInput: return "bad measurement";
    case ZuptStatus::kNotPositiveDefinite: return "innovation covariance not positive definite";
    case ZuptStatus::kNotInitialized: return "filter not initialized";
  }
  return "?";
}

/// Counts by outcome (Filter::zupt_stats()).
struct ZuptStats {
  std::uint64_t applied = 0;
  std::uint64_t chi2 = 0;
  std::uint64_t bad_input = 0;
  std::uint64_t failures = 0;
  std::uint64_t not_initialized = 0;

  /// Updates that could not be computed: bad input or an innovation covariance not positive definite.
  std::uint64_t failed() const { return failures + bad_input; }

  void count(ZuptStatus s) {
    switch (s) {
      case ZuptStatus::kApplied: ++applied; break;
      case ZuptStatus::kChi2: ++chi2; break;
      case ZuptStatus::kBadInput: ++bad_input; break;
      case ZuptStatus::kNotPositiveDefinite: ++failures; break;
      case ZuptStatus::kNotInitialized: ++not_initialized; break;
    }
  }
};

/// What one frame did: the change of FilterStats over one Filter::add_frame() (frame_report()).
struct FrameReport {
  bool accepted = false;  ///< the frame was processed (else it was rejected and counted)
  int tracks_used = 0;
  int tracks_chi2 = 0;
  int tracks_geometry = 0;  ///< all geometry reasons together
  int tracks_too_short = 0;
  int lines_used = 0;
  int lines_chi2 = 0;
  int lines_geometry = 0;
  int lines_too_short = 0;
  int vp_rows = 0;
  int lines_vp_dropped = 0;
  int rows_stacked = 0;     ///< measurement rows after null-space projection
  int rows_compressed = 0;  ///< rows after compression
  bool updated = false;     ///< an EKF update was applied
};

namespace detail {
/// after - before of one counter, as a frame's count (a frame's counts are far below INT_MAX: at most
/// the track stores' capacities and their rows).
inline int frame_count(std::uint64_t before, std::uint64_t after) { return static_cast<int>(after - before); }

template <std::size_t K>
inline int frame_count(const std::array<std::uint64_t, K>& before, const std::array<std::uint64_t, K>& after) {
  std::uint64_t d = 0;
  for (std::size_t i = 0; i < K; ++i) d += after[i] - before[i];
  return static_cast<int>(d);
}
}  // namespace detail

/// The report of the frame that took the counters from `before` to `after`.
inline FrameReport frame_report(const FilterStats& before, const FilterStats& after) {
  using detail::frame_count;
  FrameReport r;
  r.accepted = after.frames != before.frames;
  r.tracks_used = frame_count(before.tracks_used, after.tracks_used);
  r.tracks_chi2 = frame_count(before.tracks_chi2, after.tracks_chi2);
  r.tracks_geometry = frame_count(before.tracks_geometry, after.tracks_geometry);
  r.tracks_too_short = frame_count(before.tracks_too_short, after.tracks_too_short);
  r.lines_used = frame_count(before.lines_used, after.lines_used);
  r.lines_chi2 = frame_count(before.lines_chi2, after.lines_chi2);
  r.lines_geometry = frame_count(before.lines_geometry, after.lines_geometry);
  r.lines_too_short = frame_count(before.lines_too_short, after.lines_too_short);
  r.vp_rows = frame_count(before.vp_rows, after.vp_rows);
  r.lines_vp_dropped = frame_count(before.lines_vp_dropped, after.lines_vp_dropped);
  r.rows_stacked = frame_count(before.rows_stacked, after.rows_stacked);
  r.rows_compressed = frame_count(before.rows_compressed, after.rows_compressed);
  r.updated = after.updates != before.updates;
  return r;
}

}  // namespace plv
