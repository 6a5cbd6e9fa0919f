#pragma once
// The engine's health component (docs/health.md "Integration", docs/replay.md "Health"): the two halves
// the VIO engine calls, one per thread, each with its own plv::health::Registry (merged at the end).
// - FrontendHealth (front-end thread): plv::health::ImageMonitor on every frame before the front end
//   (frozen, black, saturated, size against the calibration, too small: an unusable image never reaches
//   OpenCV), the verdict travels to the estimator half in FramePacket::image.
// - EstimatorHealth (estimator thread): plv::health::HealthMonitor fed per output pose from the filter
//   (frame_health_input()), the state of every recorded pose, the engine's IMU buffer findings.
//   Allocation-free after construction (the per-pose records are preallocated for max_frames).
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "plv/camera/camera_model.hpp"
#include "plv/estimator/state.hpp"
#include "plv/estimator/stats.hpp"
#include "plv/frontend/packet.hpp"
#include "plv/health/health_monitor.hpp"
#include "plv/health/image_monitor.hpp"
#include "plv/health/pose_health.hpp"
#include "plv/health/registry.hpp"

namespace plv::vio {

/// The health state of one output pose (same order and stamps as VioEngine::trajectory()).
using plv::health::PoseHealth;

class FrontendHealth {
 public:
  /// Checks images against cam's resolution (the ImageMonitor's defaults for everything else).
  explicit FrontendHealth(const plv::CameraModel& cam);

  /// Checks one 8-bit frame (width x height, stride bytes per row) and fills *flags. False: the frame is
  /// not usable (refusal recorded) and must not be given to the front end.
  bool check_frame(std::int64_t t_ns, const std::uint8_t* pixels, std::uint32_t width, std::uint32_t height,
                   std::uint32_t stride, plv::frontend::ImageFlags* flags);

  /// The front end's IMU FIFO had forgotten `forgotten_total` samples by t_ns; the increase since the
  /// previous call is a warning once a frame has been processed (before the first frame forgetting is
  /// normal: the prior only needs the samples since the previous frame).
  void note_imu_forgotten(std::uint64_t forgotten_total, std::int64_t t_ns);

  const plv::health::Registry& registry() const { return *reg_; }

 private:
  std::unique_ptr<plv::health::Registry> reg_;
  plv::health::ImageMonitor images_;
  long frames_ = 0;
  std::uint64_t forgotten_seen_ = 0;
  bool have_frame_ = false;
};

/// What the engine knows about one frame beyond the filter's report.
struct FrameFacts {
  bool zupt_applied = false;  ///< a zero-velocity update was applied at this frame
  bool imu_only = false;      ///< the frame's observations were not used (unusable or frozen image)
  bool camera_frozen = false;
  bool gap_bridged = false;      ///< the filter rejected an IMU sample for a gap since the previous frame
  int tracks_contradicting = 0;  ///< tracks whose triangulation contradicted the filter's poses (contradicting_tracks)
};

/// Point and line tracks the filter refused since the counts in *seen_points / *seen_lines because their
/// triangulation with the filter's own clone poses contradicts them: a point or line behind a camera, beyond
/// the triangulation's range, or with a reprojection residual over its bound (FilterStats' geometry counters
/// by reason; too few views, low parallax and ill-conditioned or rank-deficient geometry carry no
/// information and are not counted). Updates the seen counts.
int contradicting_tracks(const FilterStats& stats, std::array<std::uint64_t, 8>* seen_points,
                         std::array<std::uint64_t, 8>* seen_lines);

/// The health monitor's input from the filter after a frame (docs/health.md "Filling FrameHealthInput"):
/// tracks tested / rejected count the gate's and the contradicting tracks (facts.tracks_contradicting).
/// nis_accepted / dof_accepted stay 0: the estimator does not expose the full gate statistic per frame
/// yet, so the NIS rule is silent (every other rule works).
plv::health::FrameHealthInput frame_health_input(std::int64_t t_ns, const FrameReport& rep, const FrameFacts& facts,
                                                 const ImuState& x, const Mat<15, 15>& P_imu);

class EstimatorHealth {
 public:
  EstimatorHealth(const plv::health::HealthConfig& cfg, std::size_t max_frames);

  /// A pose the filter produced: updates the monitor; records the pose's state when `keep` (the engine
  /// recorded the pose: up to max_frames).
  plv::health::HealthStatus on_filter_pose(const plv::health::FrameHealthInput& in, bool keep);
  /// A pose output before the filter runs (static initialization's held window): ok, the monitor is not fed.
  void on_held_pose(std::int64_t t_ns);

  /// An engine IMU FIFO (`what`, a static string) had forgotten `forgotten_total` samples by t_ns: the
  /// increase since the previous call for the same counter (`*seen`) is a warning.
  void note_imu_forgotten(const char* what, std::uint64_t forgotten_total, std::uint64_t* seen, std::int64_t t_ns);

  /// The current state (the last filter pose's). The engine's recovery (kAuto / kDynamic) resets the filter
  /// when it is lost and calls reset() after re-initializing it.
  plv::health::HealthState state() const { return monitor_.status().state; }
  const plv::health::HealthStatus& status() const { return monitor_.status(); }
  /// Forgets the monitor's windows and its latched lost (the summary's times are kept).
  void reset() { monitor_.reset(); }

  const plv::health::HealthSummary& summary() const { return monitor_.summary(); }
  const std::vector<PoseHealth>& poses() const { return poses_; }
  plv::health::Registry& registry() { return *reg_; }
  const plv::health::Registry& registry() const { return *reg_; }

 private:
  void record(const PoseHealth& p);

  std::unique_ptr<plv::health::Registry> reg_;
  plv::health::HealthMonitor monitor_;
  std::vector<PoseHealth> poses_;
};

}  // namespace plv::vio
