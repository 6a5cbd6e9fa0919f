#pragma once
// The VIO system as a runtime engine (plv/platform/engine.hpp), the composition root of core: front end
// (core/frontend) with a gyro rotation prior on the front-end side; estimator adapter -> initialization
// (core/init) -> plv::Filter<kRobotWindow> (core/estimator) with zero-velocity updates on the estimator
// side. plv_replay (platform::run_sequential), plv_latency and plv_live (platform::Pipeline) run this
// engine, so they compute the same thing (docs/replay.md, "Engine"). It knows sensors only through a
// Calibration and ground truth only through EngineOptions::ground_truth: no driver, no dataset.
//
// engine.cpp is the only translation unit of the system that uses plv::Filter<kRobotWindow> (compiled
// once, in core/estimator/src/filter_20.cpp).
//
// Determinism: the front-end half never reads estimator state. Its gyro prior uses a bias fixed at
// construction (EngineOptions::ground_truth.frontend_gyro_bias): the ground-truth b_g at the first frame
// inside the ground truth for InitMethod::kGroundTruth, zero for kStatic (the prior only seeds KLT / line
// matching / VP tracking; 0.02 rad/s of bias over a 50 ms frame interval is 1 mrad, about half a pixel).
//
// Memory: everything the estimator half touches per frame is preallocated at construction (trajectory
// and timing records for `max_frames` frames); only the pre-initialization buffering (frames waiting for
// the ground truth or the standstill window, the IMU before the start) may allocate: start-up, and a
// re-initialization after a reset (a lost health state, docs/init.md "Recovery"). The dynamic initializer
// (kDynamic, kAuto) is allocated at construction and never after.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "plv/estimator/robot_window.hpp"
#include "plv/estimator/state.hpp"
#include "plv/estimator/stats.hpp"
#include "plv/eval/trajectory.hpp"
#include "plv/frontend/packet.hpp"
#include "plv/health/health_monitor.hpp"
#include "plv/health/registry.hpp"
#include "plv/platform/engine.hpp"
#include "plv/vio/calibration.hpp"
#include "plv/vio/engine_health.hpp"

namespace plv::vio {

/// How the filter is started (docs/init.md, "In the engine"): from a detected standstill (static
/// initialization, core/init), from a ground-truth state at the first frame that has one (datasets only),
/// from a window of motion (dynamic initialization, core/init), or automatically: static when the
/// standstill test passes, dynamic while it fails, whichever succeeds first.
enum class InitMethod { kStatic, kGroundTruth, kDynamic, kAuto };

/// "static" / "gt" / "dynamic" / "auto" (the command lines' --init values).
inline const char* to_string(InitMethod m) {
  switch (m) {
    case InitMethod::kGroundTruth: return "gt";
    case InitMethod::kDynamic: return "dynamic";
    case InitMethod::kAuto: return "auto";
    case InitMethod::kStatic: break;
  }
  return "static";
}

/// A dynamic start's state at the initialization instant (for comparisons with a ground truth).
struct DynamicStartInfo {
  bool valid = false;
  std::int64_t t_ns = 0;        ///< the window's newest frame (the filter's first)
  std::int64_t t_first_ns = 0;  ///< the window's first frame
  Mat3 R_G_I = Mat3::Identity();
  Vec3 v_I_in_G = Vec3::Zero();
  Vec3 p_I_first_in_G = Vec3::Zero();  ///< IMU position at the first frame (the newest at 0)
  double sigma_tilt_rad = 0, sigma_velocity_m_s = 0, scale_linear = 0;
  int tracks = 0;
};

/// The ground truth a kGroundTruth start needs, from the caller (the replay: the dataset's
/// state_groundtruth_estimate0). state_at(t, &x) fills the IMU state at t (R_G_I, p_I_in_G, v_I_in_G, b_g,
/// b_a; x->t_ns is set by the engine) and returns false where there is none (the frame is then not
/// given to the filter, and the next one is tried). Called on the estimator half only, before the start.
struct GroundTruth {
  std::function<bool(std::int64_t t_ns, ImuState* x)> state_at;
  /// The front end's gyro bias (see above): the ground-truth b_g at the first frame inside the ground truth.
  Vec3 frontend_gyro_bias = Vec3::Zero();
};

/// The health of an output pose: the engine's own plv::health::HealthMonitor state in kAuto / kDynamic runs,
/// or a caller's judgement (EngineOptions::pose_verdict, e.g. a forced trigger in tests). Lost resets the
/// filter (docs/init.md, "Recovery").
enum class PoseVerdict { kOk, kDegraded, kLost };

struct EngineOptions {
  std::string variant = "plv-iekf";  ///< a name variant_from_name() knows (variant.hpp)
  InitMethod init = InitMethod::kStatic;
  std::size_t max_frames = 0;        ///< trajectory and timing records preallocated (more: counted, not kept)
  GroundTruth ground_truth;          ///< needed (state_at set) for kGroundTruth only
  plv::health::HealthConfig health;  ///< the health monitor's platform bounds (docs/health.md "Health")
  /// The verdict on every pose the filter output (estimator half). Not set: the engine's health monitor's
  /// state in kAuto / kDynamic runs, no verdict (never reset) in kStatic / kGroundTruth runs. Set: the
  /// caller's, in every mode. kLost: the filter is reset and re-initialized (same InitMethod) while the run
  /// goes on; the new start keeps the position and yaw of the last kOk pose, so the output remains one
  /// trajectory.
  std::function<PoseVerdict(std::int64_t t_ns, const ImuState& x)> pose_verdict;
};

/// The front end's cost of one frame [ms] (front-end thread).
struct FrontendTime {
  std::int64_t t_ns = 0;
  double points_ms = 0, lines_ms = 0, vps_ms = 0, total_ms = 0;
};

/// The estimator's cost of one frame [ms] (estimator thread): the estimator_frame call (adapter,
/// initialization, filter update, trajectory record).
struct BackendTime {
  std::int64_t t_ns = 0;
  double backend_ms = 0;
};

/// Filter and initialization counters (valid once the run is over): the filter's own counters as the filter
/// keeps them (filter, zupt: one source, FilterStats and ZuptStats) and the engine's.
struct EngineCounters {
  plv::FilterStats filter;  ///< Filter::stats(): IMU, frames, tracks, lines, VPs, updates
  plv::ZuptStats zupt;      ///< Filter::zupt_stats(): zero-velocity updates by outcome

  InitMethod init = InitMethod::kGroundTruth;
  InitMethod init_started_by = InitMethod::kGroundTruth;             ///< kStatic, kDynamic or kGroundTruth once started
  std::int64_t t_first_frame_ns = 0;                                 ///< the first frame the estimator half received
  std::uint64_t init_attempts = 0;                                   ///< initializer tries (static, dynamic or gt)
  std::vector<std::pair<std::string, std::uint64_t>> init_refusals;  ///< by reason, in order of first refusal
  DynamicStartInfo dynamic_start;
  std::uint64_t resets = 0;              ///< filter resets on a lost verdict
  std::uint64_t recoveries = 0;          ///< re-initializations after a reset
  double reinit_s = 0;                   ///< time from the resets to the re-initializations (sensor time) [s]
  bool reinitializing = false;           ///< a reset is not yet followed by a re-initialization (run ended lost)
  std::uint64_t frames_before_init = 0;  ///< frames never given to the filter (before initialization)
  std::uint64_t frames_static_hold = 0;  ///< static init: window frames output at the static estimate
  std::uint64_t poses_not_recorded = 0;  ///< frames beyond the preallocated max_frames
  std::int64_t t_init_ns = 0;
  bool filter_started = false;
  std::string init_reason;              ///< why initialization has not happened (yet)
  std::uint64_t zupt_still_frames = 0;  ///< frames the standstill detector found at rest
  /// Pre-initialization IMU samples no longer needed (older than the newest one at or before the latest
  /// frame) or beyond the buffer before the first frame: the start needs none of them (info, no finding).
  std::uint64_t imu_pre_init_discarded = 0;
  std::uint64_t frames_unusable = 0;  ///< frames the image checks refused (never given to the front end)
  std::uint64_t frames_frozen = 0;    ///< frozen-camera frames (their observations not used)
};

class VioEngine : public plv::platform::Engine<plv::frontend::FramePacket> {
 public:
  /// The estimate per frame given to the filter (or held at the standstill estimate), in order.
  virtual const plv::eval::Trajectory& trajectory() const = 0;
  virtual const std::vector<FrontendTime>& frontend_times() const = 0;
  virtual const std::vector<BackendTime>& backend_times() const = 0;
  virtual EngineCounters counters() const = 0;
  /// True once the estimator half has finished its start-up: the filter has processed its first frame.
  /// From then on the estimator half does not allocate (tests/replay/test_vio_pipeline.cpp).
  virtual bool started() const = 0;
  /// The health state of every recorded pose (same order and stamps as trajectory()).
  virtual const std::vector<PoseHealth>& pose_health() const = 0;
  /// The current health state (estimator thread, or after the run): dynamic initialization / recovery
  /// reads it to decide a reset.
  virtual plv::health::HealthState health_state() const = 0;
  virtual plv::health::HealthSummary health_summary() const = 0;
  /// Adds the engine's findings (front-end and estimator halves) to *into. After the run only (the
  /// halves' registries belong to their threads while it runs).
  virtual void merge_findings(plv::health::Registry* into) const = 0;
};

/// The engine for calib (copied) and opt; nullptr for an unknown variant or a kGroundTruth start without
/// ground_truth.state_at.
std::unique_ptr<VioEngine> make_vio_engine(const Calibration& calib, const EngineOptions& opt);

}  // namespace plv::vio
