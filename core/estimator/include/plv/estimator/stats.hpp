#pragma once
// Counters: every rejected input is counted with its reason (never silently lost).
#include <array>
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

struct FilterStats {
  std::uint64_t imu_accepted = 0;
  std::array<std::uint64_t, static_cast<int>(ImuReject::kCount)> imu_rejected{};
  std::uint64_t imu_extrapolations = 0;  ///< frames propagated past the newest IMU sample
  std::uint64_t frames = 0;
  std::array<std::uint64_t, static_cast<int>(FrameReject::kCount)> frames_rejected{};
  std::array<std::uint64_t, static_cast<int>(ObsReject::kCount)> obs_rejected{};
  std::uint64_t tracks_used = 0;
  std::uint64_t tracks_too_short = 0;
  std::uint64_t tracks_chi2 = 0;
  std::array<std::uint64_t, 8> tracks_geometry{};  ///< by TriangulationStatus
  std::uint64_t lines_used = 0;
  std::uint64_t lines_too_short = 0;
  std::uint64_t lines_chi2 = 0;
  std::array<std::uint64_t, 8> lines_geometry{};  ///< by LineTriangulationStatus
  std::uint64_t vp_rows = 0;                      ///< VP measurement rows used
  std::uint64_t lines_vp_dropped = 0;  ///< line tracks that failed the gate with their VP rows and were used without
  std::uint64_t updates = 0;
  std::uint64_t update_failures = 0;  ///< innovation covariance not positive definite: update skipped

  std::uint64_t imu_rejected_total() const {
    std::uint64_t s = 0;
    for (auto v : imu_rejected) s += v;
    return s;
  }
};

/// What one frame did.
struct FrameReport {
  bool accepted = false;
  int tracks_used = 0;
  int tracks_chi2 = 0;
  int tracks_geometry = 0;
  int tracks_too_short = 0;
  int lines_used = 0;
  int lines_chi2 = 0;
  int lines_geometry = 0;
  int lines_too_short = 0;
  int vp_rows = 0;
  int lines_vp_dropped = 0;
  int rows_stacked = 0;     ///< measurement rows after null-space projection
  int rows_compressed = 0;  ///< rows after compression
  bool updated = false;
};

}  // namespace plv
