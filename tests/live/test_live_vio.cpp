// plv_live's estimator wiring (apps/live/live_vio.hpp: LiveSystem, what plv_live's main runs) fed by the
// EuRoC replay sources paced in real time instead of the devices:
//   - MH_05 (in flight, so initialized from the ground truth): poses come out, finite, in the pose
//     stream and the per-frame trajectory; the recording holds every processed frame and IMU sample, and
//     replaying it through plv_replay's path (run_replay -> run_sequential) gives the live trajectory to
//     the bit.
//   - V1_01 (at rest: static initialization, plv_live's mode), stopped from outside as Ctrl-C does: the
//     run ends promptly, the standstill estimate comes out, and the recording replays to the same
//     estimates.
//   - a rendered room (core/render: at rest for a second, then moving), static initialization as on the
//     robot: held first, then the filter runs; ATE against the renderer's truth; the recording replays
//     to the bit.
//   - an IMU that fails stops the run, and finish() names it; one that ends stops it after the grace.
//   - the calibration checks (missing files, IMU T_BS, image size) name the problem.
// Skips when ../shared/data/euroc is absent.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "common/slow_build.hpp"
#include "common/temp_dir.hpp"
#include "live_vio.hpp"
#include "plv/app/euroc_replay.hpp"
#include "plv/app/euroc_vio.hpp"
#include "plv/app/replay_runner.hpp"
#include "plv/app/trajectory_metrics.hpp"
#include "plv/eval/tum_io.hpp"
#include "plv/health/report.hpp"
#if defined(PLV_HAVE_RENDER)
#include "plv/render/sequence.hpp"
#endif

namespace {

namespace fs = std::filesystem;

// Unoptimised, sanitizer and emulator builds run the front end and the PNG writer many times slower, so
// the paced pipeline and the recorder drop frames there (counted): exactness is then checked only when
// nothing was lost.
using plv::drivers::euroc::EurocSequence;
using plv::test::kSlowBuild;

std::string clip(const char* name) { return std::string(PLV_EUROC_DIR) + "/" + name; }

bool load(const char* name, EurocSequence* seq) {
  std::string err;
  if (!std::ifstream(clip(name) + "/mav0/cam0/data.csv")) return false;
  EXPECT_TRUE(seq->load(clip(name), &err)) << err;
  return true;
}

/// The replay sources as plv_latency wires them (plv::replay::EurocReplay): paced in real time, the first `frames`
/// frames.
struct ReplayFeed {
  ReplayFeed(const EurocSequence& seq, std::size_t frames)
      : src(seq, frames, true, 0), camera(src.camera), imu(src.imu), stamp_to_mono_ns(src.anchor_pacer()) {}
  plv::replay::EurocReplay src;
  plv::replay::LimitedCamera& camera;
  plv::replay::ReplayImu& imu;
  plv::TimeNs stamp_to_mono_ns = 0;
};

plv::live::LiveOptions options(const EurocSequence& seq, const std::string& out, const std::string& rec) {
  plv::live::LiveOptions o;
  o.variant = "plv-iekf";
  o.max_frames = seq.images.size() + 16;
  o.out_dir = out;
  o.record_path = rec;
  o.cam_yaml = seq.mav0_dir + "/cam0/sensor.yaml";
  o.imu_yaml = seq.mav0_dir + "/imu0/sensor.yaml";
  o.measure_jitter = false;
  o.end_grace_s = 0;  // the replay camera lags its stamps when decoding is slow: wait for both sources
  o.camera_decodes_png = true;
  o.label = seq.mav0_dir;
  o.ground_truth = plv::replay::ground_truth_of(seq);  // used by the tests that start with init gt
  return o;
}

void expect_finite(const plv::eval::Trajectory& t, const char* what) {
  for (const auto& p : t) {
    ASSERT_TRUE(p.R_W_I.allFinite() && p.p_I_in_W.allFinite()) << what << " at t=" << p.t_ns;
    EXPECT_NEAR((p.R_W_I.transpose() * p.R_W_I - plv::Mat3::Identity()).norm(), 0.0, 1e-6) << what;
  }
}

/// In optimised builds the recorder keeps up and loses nothing; in slow builds it may fall behind.
bool recording_complete(const plv::live::RecordCounters& rc) {
  if (!kSlowBuild) {
    EXPECT_EQ(rc.frames_dropped, 0u);
    EXPECT_EQ(rc.imu_dropped, 0u);
  } else if (rc.frames_dropped + rc.imu_dropped > 0) {
    std::printf(
        "slow build: the recorder fell behind (%llu frames, %llu IMU samples not recorded): the replay "
        "comparison is skipped\n",
        static_cast<unsigned long long>(rc.frames_dropped), static_cast<unsigned long long>(rc.imu_dropped));
  }
  return rc.frames_dropped + rc.imu_dropped == 0;
}

/// `live` must be the first live.size() poses of `replayed`, to the bit.
void expect_prefix_bit_identical(const plv::eval::Trajectory& live, const plv::eval::Trajectory& replayed) {
  ASSERT_LE(live.size(), replayed.size());
  for (std::size_t i = 0; i < live.size(); ++i) {
    ASSERT_EQ(live[i].t_ns, replayed[i].t_ns) << i;
    ASSERT_EQ(std::memcmp(live[i].R_W_I.data(), replayed[i].R_W_I.data(), sizeof(double) * 9), 0)
        << "rotation differs at " << i;
    ASSERT_EQ(std::memcmp(live[i].p_I_in_W.data(), replayed[i].p_I_in_W.data(), sizeof(double) * 3), 0)
        << "position differs at " << i;
  }
}

TEST(LiveVio, RunsThePipelineAndTheRecordingReplaysToTheSameTrajectory) {
  EurocSequence seq;
  if (!load("MH_05_difficult_clip", &seq)) GTEST_SKIP() << "EuRoC clips not found at " << PLV_EUROC_DIR;
  const plv::test::TempDir tmp;  // removed however the test ends
  const std::string out = tmp.file("mh05_out"), rec = tmp.file("mh05_rec");
  constexpr std::size_t kFrames = 60;  // 3 s
  ReplayFeed feed(seq, kFrames);
  plv::live::LiveOptions opt = options(seq, out, rec);
  opt.init = plv::vio::InitMethod::kGroundTruth;  // the clip is in flight: no standstill to start from
  opt.stamp_to_mono_ns = feed.stamp_to_mono_ns;
  opt.measure_jitter = true;
  std::string err;
  auto sys = plv::live::LiveSystem::create(plv::replay::calibration_of(seq), feed.imu, feed.camera, opt, &err);
  ASSERT_TRUE(sys) << err;
  const std::atomic<bool> stop{false};
  sys->run(stop);                                 // ends with the sources
  ASSERT_TRUE(sys->finish(stdout, &err)) << err;  // the summary plv_live prints, in the test log

  const plv::platform::PipelineStats& st = sys->stats();
  EXPECT_EQ(st.frames_read, kFrames);
  ASSERT_GT(st.frames_updated, 0u);
  EXPECT_EQ(st.frames_updated + st.frames_dropped_pool + st.packets_dropped, st.frames_read);
  const plv::eval::Trajectory& live = sys->engine().trajectory();
  EXPECT_EQ(live.size(), st.frames_updated);  // ground-truth start: every processed frame is estimated
  expect_finite(live, "trajectory");
  EXPECT_GT((live.back().p_I_in_W - live.front().p_I_in_W).norm(), 0.1) << "the estimate follows the flight";
  EXPECT_GT(sys->poses_streamed(), 0u);

  // The written outputs read back.
  plv::eval::Trajectory tum, stream;
  ASSERT_TRUE(plv::eval::read_tum(out + "/trajectory.tum", tum, &err)) << err;
  EXPECT_EQ(tum.size(), live.size());
  ASSERT_TRUE(plv::eval::read_tum(out + "/poses.tum", stream, &err)) << err;  // stamps strictly increase
  EXPECT_EQ(stream.size(), sys->poses_streamed());
  expect_finite(stream, "pose stream");
  EXPECT_TRUE(fs::exists(out + "/summary.json") && fs::exists(out + "/latency.csv"));

  // The recording: exactly what the estimator processed, nothing lost.
  const plv::live::RecordCounters& rc = sys->record();
  if (!recording_complete(rc)) return;
  EXPECT_EQ(rc.images, st.frames_updated);
  EurocSequence recorded;
  ASSERT_TRUE(recorded.load(rec, &err)) << err;
  EXPECT_EQ(recorded.images.size(), rc.images);
  EXPECT_EQ(recorded.imu.size(), rc.imu_rows);
  recorded.gt = seq.gt;  // the live run started from the source clip's ground truth
  recorded.gt_poses = seq.gt_poses;
  plv::replay::ReplayOptions ro;
  ro.variant = opt.variant;
  ro.init = plv::vio::InitMethod::kGroundTruth;
  const plv::replay::ReplayResult r = plv::replay::run_replay(recorded, ro);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.est.size(), live.size());
  expect_prefix_bit_identical(live, r.est);
}

TEST(LiveVio, StaticInitializationAndAStopFromOutside) {
  EurocSequence seq;
  if (!load("V1_01_easy_clip", &seq)) GTEST_SKIP() << "EuRoC clips not found at " << PLV_EUROC_DIR;
  const plv::test::TempDir tmp;  // removed however the test ends
  const std::string out = tmp.file("v101_out"), rec = tmp.file("v101_rec");
  ReplayFeed feed(seq, seq.images.size());  // 4.7 s; stopped after 2.5 s
  plv::live::LiveOptions opt = options(seq, out, rec);
  opt.stamp_to_mono_ns = feed.stamp_to_mono_ns;
  std::string err;
  auto sys = plv::live::LiveSystem::create(plv::replay::calibration_of(seq), feed.imu, feed.camera, opt, &err);
  ASSERT_TRUE(sys) << err;
  std::atomic<bool> stop{false};
  std::thread ctrl_c([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(2500));
    stop.store(true);
  });
  const auto t0 = std::chrono::steady_clock::now();
  sys->run(stop);
  const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ctrl_c.join();
  ASSERT_TRUE(sys->finish(stdout, &err)) << err;  // the summary plv_live prints, in the test log
  EXPECT_LT(feed.camera.delivered(), seq.images.size()) << "the stop must end the run before the sources end";
  // Optimised: within about a frame of the stop (the recorder's backlog is small). Slow builds: the
  // front end's frame in progress and the recorder's backlog take longer.
  EXPECT_LT(run_s, kSlowBuild ? 15.0 : 3.5);

  // At rest: the initializer's window frames at the standstill estimate (the origin), then the
  // filter at rest with zero-velocity updates: within millimetres of the origin.
  const plv::eval::Trajectory& live = sys->engine().trajectory();
  const plv::vio::EngineCounters c = sys->engine().counters();
  if (kSlowBuild && live.empty()) {  // the frames processed by the stop cover less than the 1 s window
    std::printf("slow build: static initialization not reached before the stop (%s)\n", c.init_reason.c_str());
    return;
  }
  ASSERT_GT(live.size(), 0u) << "static initialization did not succeed: " << c.init_reason;
  ASSERT_LE(c.frames_static_hold, live.size());
  EXPECT_GT(c.frames_static_hold, 0u);
  expect_finite(live, "trajectory");
  for (std::size_t k = 0; k < live.size(); ++k) {
    if (k < c.frames_static_hold) {
      EXPECT_EQ(live[k].p_I_in_W.norm(), 0.0) << k;
    } else {
      EXPECT_LT(live[k].p_I_in_W.norm(), 0.01) << k;  // measured: <= 1.1 mm over 2.5 s
    }
  }
  if (live.size() > c.frames_static_hold + 5) {
    EXPECT_GT(c.zupt.applied, 0u);
  }
  EXPECT_GT(sys->poses_streamed(), 0u);

  if (!recording_complete(sys->record())) return;
  EurocSequence recorded;
  ASSERT_TRUE(recorded.load(rec, &err)) << err;
  EXPECT_TRUE(recorded.gt.empty());
  plv::replay::ReplayOptions ro;
  ro.variant = opt.variant;
  ro.init = plv::vio::InitMethod::kStatic;
  const plv::replay::ReplayResult r = plv::replay::run_replay(recorded, ro);
  ASSERT_TRUE(r.ok) << r.message;
  expect_prefix_bit_identical(live, r.est);  // frames taken before the stop but not yet applied follow
}

#if defined(PLV_HAVE_RENDER)

// plv_live's own situation: the robot at rest for a second, then moving (a rendered room, core/render).
TEST(LiveVio, StaticStartThenMotionOnARenderedSequence) {
  if (kSlowBuild) GTEST_SKIP() << "rendering skipped in unoptimised / sanitizer / emulator builds";
  const plv::test::TempDir tmp;  // removed however the test ends
  const std::string data = tmp.file("render"), out = tmp.file("render_out"), rec = tmp.file("render_rec");
  plv::render::SequenceConfig rc;
  rc.seconds = 3.0;  // 1 s at rest, then the smooth start
  rc.seed = 3;
  plv::render::SequenceStats rs;
  std::string err;
  ASSERT_TRUE(plv::render::write_sequence(data, rc, &rs, &err)) << err;
  EurocSequence seq;
  ASSERT_TRUE(seq.load(data, &err)) << err;
  ReplayFeed feed(seq, seq.images.size());
  plv::live::LiveOptions opt = options(seq, out, rec);
  opt.stamp_to_mono_ns = feed.stamp_to_mono_ns;
  auto sys = plv::live::LiveSystem::create(plv::replay::calibration_of(seq), feed.imu, feed.camera, opt, &err);
  ASSERT_TRUE(sys) << err;
  const std::atomic<bool> stop{false};
  sys->run(stop);
  ASSERT_TRUE(sys->finish(stdout, &err)) << err;

  const plv::vio::EngineCounters c = sys->engine().counters();
  const plv::eval::Trajectory& live = sys->engine().trajectory();
  EXPECT_GT(c.frames_static_hold, 0u) << "held at rest first";
  ASSERT_TRUE(c.filter_started) << "the filter starts when the robot moves: " << c.init_reason;
  EXPECT_GT(c.filter.updates, 5u);
  expect_finite(live, "trajectory");
  const plv::replay::TrajectoryMetrics m = plv::replay::evaluate_trajectory(live, seq.gt_poses);
  ASSERT_TRUE(m.ok) << m.message;
  EXPECT_GT(m.path_length_m, 0.3);
  EXPECT_LT(m.ate_se3.position_rmse_m, 0.15);  // test_replay_rendered's bound (over 8 s there)
  std::printf("rendered, through the live wiring: %zu poses, path %.2f m, ATE RMSE (SE3) %.4f m\n", live.size(),
              m.path_length_m, m.ate_se3.position_rmse_m);

  ASSERT_TRUE(recording_complete(sys->record()));
  EurocSequence recorded;
  ASSERT_TRUE(recorded.load(rec, &err)) << err;
  plv::replay::ReplayOptions ro;
  ro.variant = opt.variant;
  ro.init = plv::vio::InitMethod::kStatic;
  const plv::replay::ReplayResult r = plv::replay::run_replay(recorded, ro);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.est.size(), live.size());
  expect_prefix_bit_identical(live, r.est);
}
#endif

/// An IMU that ends (`end`: kEnd, a closed socket; kError, a fatal driver error) after `n` samples.
class FailingImu final : public plv::platform::ImuSource {
 public:
  FailingImu(plv::platform::ImuSource& inner, std::uint64_t n,
             plv::platform::SourceStatus end = plv::platform::SourceStatus::kError)
      : inner_(inner), n_(n), end_(end) {}
  plv::platform::SourceStatus read(plv::platform::ImuSample* out, plv::TimeNs timeout_ns) override {
    if (delivered_ >= n_) {
      plv::TimeNs zero = 0;
      ended_ns.compare_exchange_strong(zero, plv::platform::now_ns());
      return end_;
    }
    const plv::platform::SourceStatus st = inner_.read(out, timeout_ns);
    if (st == plv::platform::SourceStatus::kOk) ++delivered_;
    return st;
  }
  plv::platform::SourceStats stats() const override { return inner_.stats(); }
  const char* last_error() const override { return delivered_ >= n_ ? "test IMU: bus gone" : ""; }
  std::atomic<plv::TimeNs> ended_ns{0};  ///< CLOCK_MONOTONIC when it first returned end_

 private:
  plv::platform::ImuSource& inner_;
  std::uint64_t n_, delivered_ = 0;
  plv::platform::SourceStatus end_;
};

TEST(LiveVio, AFailedSensorStopsTheRunWithItsMessage) {
  EurocSequence seq;
  if (!load("V1_01_easy_clip", &seq)) GTEST_SKIP() << "EuRoC clips not found at " << PLV_EUROC_DIR;
  const plv::test::TempDir tmp;  // removed however the test ends
  const std::string out = tmp.file("fail_out");
  ReplayFeed feed(seq, seq.images.size());
  FailingImu imu(feed.imu, 200);  // 1 s of IMU, then an error; the camera goes on (4.7 s)
  plv::live::LiveOptions opt = options(seq, out, "");
  opt.stamp_to_mono_ns = feed.stamp_to_mono_ns;
  std::string err;
  auto sys = plv::live::LiveSystem::create(plv::replay::calibration_of(seq), imu, feed.camera, opt, &err);
  ASSERT_TRUE(sys) << err;
  const std::atomic<bool> stop{false};
  const auto t0 = std::chrono::steady_clock::now();
  sys->run(stop);
  const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(run_s, kSlowBuild ? 15.0 : 3.0) << "a failed IMU must stop the run";
  EXPECT_EQ(sys->stats().imu_end, plv::platform::SourceStatus::kError);
  EXPECT_FALSE(sys->finish(stdout, &err));
  EXPECT_NE(err.find("IMU: test IMU: bus gone"), std::string::npos) << err;
}

TEST(LiveVio, AnEndedSensorStopsTheRunAfterTheGrace) {
  EurocSequence seq;
  if (!load("V1_01_easy_clip", &seq)) GTEST_SKIP() << "EuRoC clips not found at " << PLV_EUROC_DIR;
  const plv::test::TempDir tmp;  // removed however the test ends
  const std::string out = tmp.file("end_out");
  ReplayFeed feed(seq, seq.images.size());
  FailingImu imu(feed.imu, 200, plv::platform::SourceStatus::kEnd);  // 1 s, then a closed socket
  plv::live::LiveOptions opt = options(seq, out, "");
  opt.stamp_to_mono_ns = feed.stamp_to_mono_ns;
  opt.end_grace_s = 0.5;
  std::string err;
  auto sys = plv::live::LiveSystem::create(plv::replay::calibration_of(seq), imu, feed.camera, opt, &err);
  ASSERT_TRUE(sys) << err;
  const std::atomic<bool> stop{false};
  sys->run(stop);
  ASSERT_NE(imu.ended_ns.load(), 0);
  const double after_end_s = static_cast<double>(plv::platform::now_ns() - imu.ended_ns.load()) / 1e9;
  EXPECT_GT(after_end_s, 0.45) << "the camera goes on for the grace (0.5 s) after the IMU ended";
  EXPECT_LT(after_end_s, kSlowBuild ? 15.0 : 1.5) << "an ended IMU must stop the run (the camera runs 4.7 s)";
  EXPECT_EQ(sys->stats().imu_end, plv::platform::SourceStatus::kEnd);
  EXPECT_LT(feed.camera.delivered(), seq.images.size());
  EXPECT_TRUE(sys->finish(stdout, &err)) << err;  // an ended source is not an error
}

std::string write_file(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

/// The replay IMU with its stamps on another clock (+1e6 s), released at the real samples' times.
class OtherClockImu final : public plv::platform::ImuSource {
 public:
  explicit OtherClockImu(plv::platform::ImuSource& inner) : inner_(inner) {}
  plv::platform::SourceStatus read(plv::platform::ImuSample* out, plv::TimeNs timeout_ns) override {
    const plv::platform::SourceStatus st = inner_.read(out, timeout_ns);
    if (st == plv::platform::SourceStatus::kOk) out->t_ns += 1'000'000 * plv::kNsPerS;
    return st;
  }
  plv::platform::SourceStats stats() const override { return inner_.stats(); }
  const char* last_error() const override { return inner_.last_error(); }

 private:
  plv::platform::ImuSource& inner_;
};

// Issue 13: the live stream checks (docs/health.md "Where each check runs") refuse an IMU on another
// clock; the clean feeds of the other tests give no finding (their finish() would fail on a refusal).
TEST(LiveVio, AnImuOnAnotherClockIsRefusedByTheLiveChecks) {
  EurocSequence seq;
  if (!load("V1_01_easy_clip", &seq)) GTEST_SKIP() << "EuRoC clips not found at " << PLV_EUROC_DIR;
  const plv::test::TempDir tmp;  // removed however the test ends
  ReplayFeed feed(seq, 30);
  OtherClockImu imu(feed.imu);
  plv::live::LiveOptions opt = options(seq, tmp.file("clock_out"), "");
  opt.stamp_to_mono_ns = feed.stamp_to_mono_ns;
  std::string err;
  auto sys = plv::live::LiveSystem::create(plv::replay::calibration_of(seq), imu, feed.camera, opt, &err);
  ASSERT_TRUE(sys) << err;
  const std::atomic<bool> stop{false};
  sys->run(stop);
  EXPECT_FALSE(sys->finish(stdout, &err));
  EXPECT_NE(err.find("live stream checks refused"), std::string::npos) << err;
  const plv::health::Finding* f = sys->findings().find(plv::health::Code::kClockDomain);
  ASSERT_NE(f, nullptr) << plv::health::format_console(sys->findings());
  EXPECT_EQ(f->severity, plv::health::Severity::kRefusal);
}

TEST(LiveVio, CalibrationErrorsNameTheProblem) {
  EurocSequence seq;
  if (!load("V1_01_easy_clip", &seq)) GTEST_SKIP() << "EuRoC clips not found at " << PLV_EUROC_DIR;
  const std::string cam = seq.mav0_dir + "/cam0/sensor.yaml", imu = seq.mav0_dir + "/imu0/sensor.yaml";
  plv::vio::Calibration calib;
  std::string err;
  ASSERT_TRUE(plv::live::load_live_calibration(cam, imu, &calib, &err)) << err;
  EXPECT_EQ(calib.cam.width, seq.cam.width);
  EXPECT_EQ(calib.cam.fx, seq.cam.fx);
  EXPECT_EQ(calib.cam.R_I_C, seq.cam.R_I_C);
  EXPECT_EQ(calib.cam.p_C_in_I, seq.cam.p_C_in_I);
  EXPECT_EQ(calib.imu_noise.gyro_noise_density, seq.imu_calib.gyro_noise_density);
  EXPECT_EQ(calib.imu_noise.gyro_random_walk, seq.imu_calib.gyro_random_walk);
  EXPECT_EQ(calib.imu_noise.accel_noise_density, seq.imu_calib.accel_noise_density);
  EXPECT_EQ(calib.imu_noise.accel_random_walk, seq.imu_calib.accel_random_walk);
  EXPECT_EQ(calib.imu_rate_hz, seq.imu_calib.rate_hz);
  EXPECT_TRUE(plv::live::check_image_size(calib.cam, 752, 480, &err)) << err;
  EXPECT_FALSE(plv::live::check_image_size(calib.cam, 640, 480, &err));
  EXPECT_NE(err.find("752x480"), std::string::npos) << err;
  EXPECT_NE(err.find("640x480"), std::string::npos) << err;

  EXPECT_FALSE(plv::live::load_live_calibration("", imu, &calib, &err));
  EXPECT_NE(err.find("camera.calibration"), std::string::npos) << err;
  EXPECT_FALSE(plv::live::load_live_calibration(cam, "/nonexistent/imu.yaml", &calib, &err));
  EXPECT_NE(err.find("/nonexistent/imu.yaml"), std::string::npos) << err;

  // An IMU that is not the body frame.
  std::stringstream ss;
  ss << std::ifstream(imu).rdbuf();
  std::string text = ss.str();
  const plv::test::TempDir tmp;  // removed however the test ends
  const std::string dir = tmp.file("calib");
  fs::create_directories(dir);
  const auto at = text.find("[1.0, 0.0, 0.0, 0.0,");
  ASSERT_NE(at, std::string::npos);
  std::string moved = text;
  moved.replace(at, 20, "[1.0, 0.0, 0.0, 0.05,");  // the IMU 5 cm off the body origin
  EXPECT_FALSE(plv::live::load_live_calibration(cam, write_file(dir + "/moved.yaml", moved), &calib, &err));
  // The shared calibration loader's refusal (plv/app/calibration_loader.hpp), as in plv_replay.
  EXPECT_NE(err.find("refusal [calib_imu_body_transform]"), std::string::npos) << err;
  EXPECT_NE(err.find("T_BS is not identity"), std::string::npos) << err;
}

}  // namespace
