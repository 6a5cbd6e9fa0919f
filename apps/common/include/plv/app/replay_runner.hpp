#pragma once
// One replay of an ASL sequence through the robot's path: the EuRoC replay sources (drivers/euroc) ->
// platform::run_sequential -> the VIO engine (core/vio, plv/vio/engine.hpp: front end -> estimator adapter
// -> initialization -> plv::Filter<kRobotWindow>). The threaded runtime (platform::Pipeline, plv_latency,
// plv_live's wiring in tests/live) drives the same engine and gives the same trajectory to the bit.
//
// It lives in apps/common, not core/vio: it reads an EurocSequence and the drivers' replay sources, and
// core never includes drivers. What it adds to the engine (source wiring, joining the timing records,
// the dataset's drop counters) is about the dataset, not the VIO system.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "plv/app/euroc_replay.hpp"
#include "plv/app/init_summary.hpp"
#include "plv/app/replay_sources.hpp"
#include "plv/drivers/euroc/dataset.hpp"
#include "plv/eval/trajectory.hpp"
#include "plv/health/health_monitor.hpp"
#include "plv/health/pose_health.hpp"
#include "plv/health/registry.hpp"
#include "plv/platform/sensor_source.hpp"
#include "plv/vio/engine.hpp"

namespace plv::replay {

struct ReplayOptions {
  std::string variant = "plv-iekf";  ///< plv-iekf | pl-iekf | iekf | plv-msckf | pl-msckf | msckf
  plv::vio::InitMethod init = plv::vio::InitMethod::kGroundTruth;
  bool realtime = false;
  int max_frames = 0;  ///< 0: all
  /// A caller's verdict on each output pose instead of the engine's own health monitor
  /// (EngineOptions::pose_verdict; kLost resets and re-initializes). Not set: the engine's.
  std::function<plv::vio::PoseVerdict(std::int64_t, const ImuState&)> pose_verdict;
};

/// Per-frame cost [ms] (wall clock): decode = the camera source's read (PNG decode) without the wait for
/// the frame's release time, front end, back end = the estimator_frame call (adapter, initialization,
/// filter update); total = decode + front end + back end. wait = the realtime replay's pacing wait (0
/// in fast mode), not a cost: it is kept out of total.
struct FrameTiming {
  std::int64_t t_ns = 0;
  double decode_ms = 0, points_ms = 0, lines_ms = 0, vps_ms = 0, frontend_ms = 0, backend_ms = 0, total_ms = 0;
  double wait_ms = 0;
};

struct ReplayResult {
  bool ok = false;
  std::string message;        ///< why not ok, or a note (e.g. where static initialization happened)
  plv::eval::Trajectory est;  ///< IMU pose per processed frame, in the filter's G
  std::vector<FrameTiming> timing;
  std::uint64_t frames_read = 0;  ///< frames the camera source delivered
  /// camera-source drops (bad PNG, rows of cam0/data.csv the reader rejected) + missing frames (gaps)
  std::uint64_t frames_dropped = 0;
  std::uint64_t imu_dropped = 0;  ///< rows of imu0/data.csv the reader rejected + samples the filter rejected
  /// The engine's counters at the end of the run (VioEngine::counters(): the filter's FilterStats and
  /// ZuptStats as they are, and the engine's own: frames before initialization or held at the standstill,
  /// t_init_ns, frames at rest, refused or frozen frames, ...).
  plv::vio::EngineCounters counters;
  plv::app::InitSummary init;           ///< summary.json "init": who started the filter, when, attempts, refusals
  std::vector<std::string> warnings;    ///< drop reasons (file:line) from the reader and the sources
  std::uint64_t warnings_left_out = 0;  ///< reader reasons beyond ReadLog::kMaxMessages (counted, not kept)
  /// The run's findings (docs/health.md): collect_result() merges the engine's into it. Load-time checks
  /// (calibration, streams) record into a Registry of their own and merge() it here (before or after the
  /// run: the writers list refusals first either way); summary.json's "warnings" and "ok" come from it.
  plv::health::Registry findings;
  plv::health::HealthSummary health;                 ///< the engine's health monitor over the run
  std::vector<plv::health::PoseHealth> pose_health;  ///< per pose of est (health.csv)
};

/// summary.json's "ok": r.ok and plv::health::run_ok(r.findings, r.health).
bool run_ok(const ReplayResult& r);

/// Run the replay. progress(frames_done, frames_total, est_so_far) is called after each frame.
ReplayResult run_replay(
    const plv::drivers::euroc::EurocSequence& seq, const ReplayOptions& opt,
    const std::function<void(std::size_t, std::size_t, const plv::eval::Trajectory&)>& progress = {});

/// The result of a finished run of `engine` fed by `camera` and `imu` (any driver: run_sequential or
/// the threaded pipeline). ok is false when the filter never started and nothing was held.
ReplayResult collect_result(const plv::drivers::euroc::EurocSequence& seq, const plv::vio::VioEngine& engine,
                            const LimitedCamera& camera, const plv::platform::ImuSource& imu);

}  // namespace plv::replay
