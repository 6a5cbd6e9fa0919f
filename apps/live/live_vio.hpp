#pragma once
// plv_live's estimator mode (docs/drivers.md, "plv_live"): the live sources drive platform::Pipeline
// (IMU, camera, front-end and estimator threads over rings, fixed-rate estimator loop) with the VIO
// engine of core/vio (front end -> static initialization -> plv::Filter<kRobotWindow>), the same path
// plv_latency runs with the replay sources. Sources are interfaces, so tests feed this exact wiring with
// the EuRoC replay sources (tests/live/test_live_vio.cpp).
//
// Outputs, in LiveOptions::out_dir:
//   poses.tum       the published pose stream (IMU pose predicted to the newest sample), sampled every
//                   5 ms by the monitoring thread and written while the run goes on
//   poses_health.csv the health state of each poses.tum pose (t_ns, state, reason: health.csv's columns),
//                   the engine's verdict on the frame estimate the pose is predicted from
//                   (platform::PoseStamped::health); the status lines show it too
//   trajectory.tum  the filter's estimate per processed frame (what plv_replay writes)
//   health.csv      the health state of each trajectory.tum pose (t_ns, state, reason)
//   latency.csv, summary.json (and latency.png where plots are built): plv_latency's latency report
//
// Recording (LiveOptions::record_path): an ASL folder of exactly what the estimator processed. The
// engine is wrapped by a tee that copies every frame the front end takes (into a pool of its own) and
// every IMU sample the estimator is given (into a ring of its own); a recorder thread writes them. The
// estimator never waits for the disk: when the recorder falls behind, the tee drops and counts. With no
// recording drops, run_sequential on the folder (plv_replay) reproduces trajectory.tum to the bit;
// frames the pipeline itself dropped (pool, packet ring) are not in the folder, as they are not in the
// estimate.
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "plv/camera/camera_model.hpp"
#include "plv/health/registry.hpp"
#include "plv/platform/pipeline.hpp"
#include "plv/platform/sensor_source.hpp"
#include "plv/vio/calibration.hpp"
#include "plv/vio/engine.hpp"

namespace plv::live {

/// The estimator's calibration from Kalibr/EuRoC sensor.yaml files: calib->cam from the camera's
/// (intrinsics, distortion, T_BS = T_I_C), calib->imu_noise and imu_rate_hz from the IMU's (noise densities,
/// random walks, rate). The IMU's T_BS must be the identity (the body frame is the IMU frame, as in the
/// replay). False with *error naming the file and the problem (*calib then unchanged).
bool load_live_calibration(const std::string& cam_yaml, const std::string& imu_yaml, vio::Calibration* calib,
                           std::string* error);

/// The camera calibration must be for the image size the camera delivers.
bool check_image_size(const plv::CameraModel& cam, std::uint32_t width, std::uint32_t height, std::string* error);

struct LiveOptions {
  std::string variant = "plv-iekf";
  /// plv_live: static (the robot starts at rest). kGroundTruth only with ground_truth set (tests feeding
  /// a dataset through this wiring: plv::replay::ground_truth_of(seq)).
  vio::InitMethod init = vio::InitMethod::kStatic;
  vio::GroundTruth ground_truth;         ///< for kGroundTruth only
  double rate_hz = 200.0;                ///< estimator loop
  double duration_s = 0.0;               ///< 0: until stop or the sources end
  std::size_t max_frames = 20'000;       ///< per-frame records preallocated (more frames: counted, not kept)
  std::string out_dir = "plv_live_out";  ///< created if missing
  std::string record_path;               ///< empty: no recording; ROOT/mav0 must not exist
  std::string cam_yaml, imu_yaml;        ///< copied into the recording
  TimeNs stamp_to_mono_ns = 0;           ///< 0 for live drivers (their stamps are CLOCK_MONOTONIC)
  bool rt = false;                       ///< SCHED_FIFO priorities as plv_latency --rt
  bool pin = false;                      ///< CPU pinning as plv_latency --pin
  /// One source ended (kEnd) while the other runs: the run stops this much later (<= 0: it waits for the
  /// other; tests feeding replay sources, whose camera can lag its stamps when decoding is slow).
  double end_grace_s = 1.0;
  bool measure_jitter = true;       ///< concurrent cyclictest-style timer jitter (1 ms)
  std::FILE* status = nullptr;      ///< once-per-second status lines, or nullptr
  std::string label = "live";       ///< what the report calls the input
  bool camera_decodes_png = false;  ///< replay sources: the report describes the replay camera
};

/// The recording's counters (valid after run()).
struct RecordCounters {
  std::uint64_t imu_rows = 0, images = 0;
  std::uint64_t imu_dropped = 0;     ///< tee ring full (recorder behind) or after a write error
  std::uint64_t frames_dropped = 0;  ///< tee pool empty (recorder behind) or after a write error
  std::string error;                 ///< the write error that stopped the recording, if any
};

class LiveSystem {
 public:
  /// calib is copied. False (nullptr) with *error: unknown variant, output folder, recording, a
  /// kGroundTruth start without opt.ground_truth.
  static std::unique_ptr<LiveSystem> create(const vio::Calibration& calib, platform::ImuSource& imu,
                                            platform::CameraSource& camera, const LiveOptions& opt, std::string* error);
  ~LiveSystem();
  LiveSystem(const LiveSystem&) = delete;
  LiveSystem& operator=(const LiveSystem&) = delete;

  /// Runs until `stop` is set (signal handler), duration_s has passed, both sources have ended, a source
  /// failed (kError), or one source ended end_grace_s ago; then stops the pipeline and drains the
  /// recording. Call once.
  void run(const std::atomic<bool>& stop);

  /// Writes trajectory.tum, latency.csv, summary.json (latency.png) and prints the latency table and the
  /// per-source summary to `out`, and the live stream checks' findings on stderr. False with *error when
  /// an output, the recording or a source failed, or a live stream check refused.
  bool finish(std::FILE* out, std::string* error);
  /// The live stream checks' findings (ImuMonitor on the IMU thread; StampMonitor and live
  /// CoverageMonitor on the camera thread), merged when run() returns: for summary.json.
  const health::Registry& findings() const;

  const platform::PipelineStats& stats() const;
  const vio::VioEngine& engine() const;
  const RecordCounters& record() const;
  std::uint64_t poses_streamed() const;
  /// Findings recorded outside the engine (the live stream / calibration monitors: record into a
  /// registry of their own thread and merge() it here before finish()). finish() adds the engine's and
  /// writes them all to summary.json and the console.
  plv::health::Registry& findings();
  /// After finish(): summary.json's "ok" (an estimate exists, no source failed, no refusal, not lost).
  bool run_ok() const;

 private:
  struct Impl;
  explicit LiveSystem(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace plv::live
