// Stream checks on constructed streams: every rule triggers on its case, with its code and severity, and
// stays quiet on a clean stream. Batch (check_streams) and the live monitors share the rules.
#include <gtest/gtest.h>

#include <limits>
#include <memory>

#include "plv/health/report.hpp"
#include "plv/health/stream_checks.hpp"
#include "synthetic_streams.hpp"

namespace plv::health {
namespace {

using test::SyntheticSpec;

struct StreamRun {
  std::unique_ptr<Registry> reg = std::make_unique<Registry>();
  bool ok = false;
  std::string text() const { return format_console(*reg, 64); }
};

StreamRun run(const std::vector<ImuSample>& imu, const std::vector<TimeNs>& frames, double imu_rate = 200.0,
              double cam_rate = 20.0) {
  StreamRun r;
  StreamCheckConfig cfg;
  cfg.imu = imu_check_config(imu_rate);
  cfg.camera = camera_stamp_config(cam_rate);
  StreamInput in;
  in.imu = imu.data();
  in.imu_count = imu.size();
  in.frames = frames.data();
  in.frame_count = frames.size();
  in.imu_source = "imu.csv";
  in.cam_source = "cam.csv";
  r.ok = check_streams(in, cfg, *r.reg);
  return r;
}

/// Exactly one distinct finding, with this code and severity.
void expect_only(const StreamRun& r, Code code, Severity sev) {
  ASSERT_EQ(r.reg->size(), 1) << r.text();
  EXPECT_EQ((*r.reg)[0].code, code) << r.text();
  EXPECT_EQ((*r.reg)[0].severity, sev) << r.text();
  EXPECT_EQ(r.ok, sev != Severity::kRefusal);
}

TEST(StreamChecks, CleanStreamsGiveNoFinding) {
  const SyntheticSpec s;
  const StreamRun r = run(test::synthetic_imu(s), test::synthetic_frames(s));
  EXPECT_EQ(r.reg->size(), 0) << r.text();
  EXPECT_TRUE(r.ok);
}

TEST(StreamChecks, EmptyStreamsAreRefused) {
  const SyntheticSpec s;
  const StreamRun a = run({}, test::synthetic_frames(s));
  expect_only(a, Code::kImuEmpty, Severity::kRefusal);
  const StreamRun b = run(test::synthetic_imu(s), {});
  expect_only(b, Code::kCameraEmpty, Severity::kRefusal);
}

TEST(StreamChecks, NonFiniteAndNonMonotonicSamplesAreCounted) {
  const SyntheticSpec s;
  auto imu = test::synthetic_imu(s);
  imu[100].gyro_rad_s.x() = std::nan("");
  imu[200].accel_m_s2.z() = std::numeric_limits<double>::infinity();
  StreamRun a = run(imu, test::synthetic_frames(s));
  expect_only(a, Code::kImuNonFinite, Severity::kWarning);
  EXPECT_EQ(a.reg->count(Code::kImuNonFinite), 2u);
  EXPECT_NE(std::string((*a.reg)[0].message).find("sample 100"), std::string::npos) << a.text();

  imu = test::synthetic_imu(s);
  imu[300].t_ns = imu[299].t_ns;  // repeated stamp
  const StreamRun b = run(imu, test::synthetic_frames(s));
  expect_only(b, Code::kImuTimeNotIncreasing, Severity::kWarning);
}

TEST(StreamChecks, SamplesBeyondFullScaleAreCounted) {
  const SyntheticSpec s;
  auto imu = test::synthetic_imu(s);
  imu[500].gyro_rad_s.y() = 40.0;  // > 2000 deg/s
  imu[600].accel_m_s2.x() = -200.0;
  const StreamRun r = run(imu, test::synthetic_frames(s));
  expect_only(r, Code::kImuOutOfRange, Severity::kWarning);
  EXPECT_EQ(r.reg->count(Code::kImuOutOfRange), 2u);
}

TEST(StreamChecks, GapsAreCountedWithTheirLength) {
  const SyntheticSpec s;
  auto imu = test::synthetic_imu(s);
  imu.erase(imu.begin() + 1000, imu.begin() + 1010);  // 10 samples = 55 ms step
  imu.erase(imu.begin() + 2000, imu.begin() + 2001);  // a single missing sample is not a gap (2.5 periods)
  const StreamRun r = run(imu, test::synthetic_frames(s));
  expect_only(r, Code::kImuGap, Severity::kWarning);
  EXPECT_EQ(r.reg->count(Code::kImuGap), 1u);
  EXPECT_NE(std::string((*r.reg)[0].message).find("about 10 samples missing"), std::string::npos) << r.text();
}

TEST(StreamChecks, DeclaredRateDifferentFromMeasuredIsAWarning) {
  SyntheticSpec s;
  s.imu_rate_hz = 100.0;
  const StreamRun r = run(test::synthetic_imu(s), test::synthetic_frames(s), /*imu_rate=*/200.0);
  expect_only(r, Code::kImuRateMismatch, Severity::kWarning);
  // 1 % off is within the tolerance (crystal drift is 1e-4; 5 % is the bound).
  s.imu_rate_hz = 202.0;
  EXPECT_EQ(run(test::synthetic_imu(s), test::synthetic_frames(s)).reg->size(), 0);
}

TEST(StreamChecks, ImuSlowerThanTheCameraIsAWarning) {
  SyntheticSpec s;
  s.imu_rate_hz = 30.0;
  s.cam_rate_hz = 20.0;
  const StreamRun r = run(test::synthetic_imu(s), test::synthetic_frames(s), 30.0, 20.0);
  expect_only(r, Code::kImuRateMismatch, Severity::kWarning);
  EXPECT_NE(r.text().find("at least 2 IMU samples per frame"), std::string::npos) << r.text();
}

TEST(StreamChecks, ImuStampsInMicrosecondsAreRefused) {
  const SyntheticSpec s;
  auto imu = test::synthetic_imu(s);
  auto frames = test::synthetic_frames(s);
  for (auto& x : imu) x.t_ns /= 1000;
  for (auto& t : frames) t /= 1000;
  const StreamRun r = run(imu, frames);
  EXPECT_GE(r.reg->count(Code::kImuTimestampUnits, Severity::kRefusal), 1u) << r.text();
  EXPECT_GE(r.reg->count(Code::kCameraTimestampUnits, Severity::kRefusal), 1u) << r.text();
  EXPECT_NE(r.text().find("microseconds"), std::string::npos) << r.text();
  EXPECT_FALSE(r.ok);
  // Units wrong: no rate or gap noise on top.
  EXPECT_EQ(r.reg->count(Code::kImuRateMismatch) + r.reg->count(Code::kImuGap), 0u) << r.text();
}

TEST(StreamChecks, AccelerometerInGIsRefused) {
  const SyntheticSpec s;
  auto imu = test::synthetic_imu(s);
  for (auto& x : imu) x.accel_m_s2 /= 9.81;
  const StreamRun r = run(imu, test::synthetic_frames(s));
  expect_only(r, Code::kAccelUnits, Severity::kRefusal);
  EXPECT_NE(r.text().find("units of g"), std::string::npos) << r.text();
}

TEST(StreamChecks, AccelerometerScaleOffIsAWarning) {
  const SyntheticSpec s;
  auto imu = test::synthetic_imu(s);
  for (auto& x : imu) x.accel_m_s2 *= 0.4;  // 3.9 m/s^2: possible for a moment, not sustained
  const StreamRun r = run(imu, test::synthetic_frames(s));
  expect_only(r, Code::kAccelMagnitude, Severity::kWarning);
}

TEST(StreamChecks, GyroInDegreesPerSecondIsRefusedWhenMoving) {
  const SyntheticSpec s;
  auto imu = test::synthetic_imu(s);
  for (auto& x : imu) x.gyro_rad_s *= 57.29577951308232;
  const StreamRun r = run(imu, test::synthetic_frames(s));
  EXPECT_GE(r.reg->count(Code::kGyroUnits, Severity::kRefusal), 1u) << r.text();
  EXPECT_FALSE(r.ok);
}

TEST(StreamChecks, CameraGapRateAndOrder) {
  const SyntheticSpec s;
  const auto imu = test::synthetic_imu(s);
  auto frames = test::synthetic_frames(s);
  frames.erase(frames.begin() + 100);  // one missing frame: a gap for a camera (1.5 periods)
  StreamRun a = run(imu, frames);
  expect_only(a, Code::kCameraGap, Severity::kWarning);

  frames = test::synthetic_frames(s);
  std::swap(frames[50], frames[51]);
  const StreamRun b = run(imu, frames);
  EXPECT_EQ(b.reg->count(Code::kCameraTimeNotIncreasing, Severity::kWarning), 1u) << b.text();

  const StreamRun c = run(imu, test::synthetic_frames(s), 200.0, /*cam_rate=*/30.0);
  expect_only(c, Code::kCameraRateMismatch, Severity::kWarning);
}

TEST(StreamChecks, ImuStartingLateOrEndingEarlyIsCountedInFrames) {
  SyntheticSpec s;
  s.imu_lead_s = -2.0;  // IMU starts 2 s after the first frame
  StreamRun a = run(test::synthetic_imu(s), test::synthetic_frames(s));
  expect_only(a, Code::kImuStartsAfterCamera, Severity::kWarning);
  EXPECT_NE(a.text().find("40 of 400 frames"), std::string::npos) << a.text();

  s = SyntheticSpec{};
  s.imu_trail_s = -5.0;  // IMU ends 5 s before the last frame
  const StreamRun b = run(test::synthetic_imu(s), test::synthetic_frames(s));
  expect_only(b, Code::kImuEndsBeforeCamera, Severity::kWarning);

  s = SyntheticSpec{};
  s.imu_trail_s = -15.0;  // most frames uncovered: refusal
  const StreamRun c = run(test::synthetic_imu(s), test::synthetic_frames(s));
  expect_only(c, Code::kImuEndsBeforeCamera, Severity::kRefusal);
}

TEST(StreamChecks, StreamsOnDifferentClocksAreRefused) {
  const SyntheticSpec s;
  auto imu = test::synthetic_imu(s);
  for (auto& x : imu) x.t_ns += s_to_ns(1e6);
  const StreamRun r = run(imu, test::synthetic_frames(s));
  expect_only(r, Code::kClockDomain, Severity::kRefusal);
}

TEST(LiveCoverage, FramesBeforeTheImuAndALaggingClock) {
  Registry reg;
  CoverageMonitor live(CoverageMonitor::Mode::kLive, CoverageConfig{}, &reg, "imu", "cam");
  live.on_frame(s_to_ns(10.0));  // no IMU yet
  EXPECT_EQ(reg.count(Code::kImuStartsAfterCamera, Severity::kWarning), 1u);
  for (int i = 0; i < 400; ++i) live.on_imu(s_to_ns(10.01 + 0.005 * i));  // IMU 10.01 .. 12.005
  live.on_frame(s_to_ns(12.02));                                          // 15 ms ahead of the IMU: normal latency
  EXPECT_EQ(reg.size(), 1) << format_console(reg);
  live.on_frame(s_to_ns(15.0));  // 3 s ahead: another clock or a stalled IMU
  EXPECT_EQ(reg.count(Code::kClockDomain, Severity::kRefusal), 1u) << format_console(reg);
  live.finish();  // the frames at 12.02 and 15.0 never got IMU
  EXPECT_EQ(live.frames_after_imu(), 2);
  EXPECT_EQ(reg.count(Code::kImuEndsBeforeCamera), 1u) << format_console(reg);
}

TEST(LiveCoverage, InterleavedHealthyStreamsGiveNoFinding) {
  Registry reg;
  CoverageMonitor live(CoverageMonitor::Mode::kLive, CoverageConfig{}, &reg, "imu", "cam");
  for (int i = 0; i < 4000; ++i) {
    live.on_imu(s_to_ns(0.005 * i));
    if (i % 10 == 5) live.on_frame(s_to_ns(0.005 * i + 0.004));  // frame 4 ms ahead of the newest IMU
  }
  live.on_imu(s_to_ns(20.0));
  live.finish();
  EXPECT_EQ(reg.size(), 0) << format_console(reg);
}

TEST(ImuMonitor, LiveFeedingGivesTheBatchResult) {
  // The same stream fed sample by sample through ImuMonitor yields the same findings as check_streams.
  const SyntheticSpec s;
  auto imu = test::synthetic_imu(s);
  for (auto& x : imu) x.accel_m_s2 /= 9.81;
  imu.erase(imu.begin() + 1000, imu.begin() + 1010);
  auto reg = std::make_unique<Registry>();
  ImuMonitor m(imu_check_config(200.0), reg.get(), "imu.csv");
  for (std::size_t i = 0; i < imu.size(); ++i) m.feed(imu[i], static_cast<long>(i));
  m.finish();
  const StreamRun batch = run(imu, test::synthetic_frames(s));
  ASSERT_EQ(reg->size(), batch.reg->size()) << format_console(*reg) << batch.text();
  for (int i = 0; i < reg->size(); ++i) {
    EXPECT_EQ((*reg)[i].code, (*batch.reg)[i].code);
    EXPECT_EQ((*reg)[i].count, (*batch.reg)[i].count);
    EXPECT_STREQ((*reg)[i].message, (*batch.reg)[i].message);
  }
  EXPECT_EQ(m.stamps().gaps(), 1u);
  EXPECT_NEAR(m.stamps().period_ns(), 5e6, 1.0);
}

}  // namespace
}  // namespace plv::health
