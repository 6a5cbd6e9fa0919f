// The batch stream checks on the real EuRoC clips (read in place from ../shared): the clean clips give no
// finding; copies modified in memory the way users get them wrong are each flagged with the right code and
// severity. Skips when ../shared is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "plv/health/report.hpp"
#include "plv/health/stream_checks.hpp"

namespace plv::health {
namespace {

struct Clip {
  std::vector<ImuSample> imu;
  std::vector<TimeNs> frames;
};

/// The first column (and for the IMU the next six) of an ASL CSV; '#' lines are headers. Rows that do
/// not parse fail the test (the clips are clean).
bool read_clip(const std::string& mav0, Clip* out, std::string* error) {
  std::ifstream imu(mav0 + "/imu0/data.csv");
  std::ifstream cam(mav0 + "/cam0/data.csv");
  if (!imu || !cam) {
    *error = "cannot open " + mav0 + "/{imu0,cam0}/data.csv";
    return false;
  }
  std::string line;
  int n = 0;
  while (std::getline(imu, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    ImuSample s;
    char c = 0;
    double v[6];
    ss >> s.t_ns;
    for (double& x : v) ss >> c >> x;
    if (!ss) {
      *error = "imu0/data.csv:" + std::to_string(n) + ": cannot parse";
      return false;
    }
    s.gyro_rad_s = Vec3(v[0], v[1], v[2]);
    s.accel_m_s2 = Vec3(v[3], v[4], v[5]);
    out->imu.push_back(s);
  }
  n = 0;
  while (std::getline(cam, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    TimeNs t = 0;
    if (!(ss >> t)) {
      *error = "cam0/data.csv:" + std::to_string(n) + ": cannot parse";
      return false;
    }
    out->frames.push_back(t);
  }
  return true;
}

struct Result {
  std::unique_ptr<Registry> reg = std::make_unique<Registry>();
  bool ok = false;
  std::string text() const { return format_console(*reg, 64); }
};

/// The rates EuRoC's sensor.yaml files declare: imu0 200 Hz, cam0 20 Hz.
Result check(const Clip& c, double imu_rate = 200.0) {
  Result r;
  StreamCheckConfig cfg;
  cfg.imu = imu_check_config(imu_rate);
  cfg.camera = camera_stamp_config(20.0);
  StreamInput in;
  in.imu = c.imu.data();
  in.imu_count = c.imu.size();
  in.frames = c.frames.data();
  in.frame_count = c.frames.size();
  in.imu_source = "imu0/data.csv";
  in.cam_source = "cam0/data.csv";
  r.ok = check_streams(in, cfg, *r.reg);
  return r;
}

/// The clips' folder: PLV_EUROC_DIR from the environment if set (a worktree outside the repository's usual
/// place), else the build's ../shared/data/euroc next to the repository.
std::string euroc_dir() {
  const char* env = std::getenv("PLV_EUROC_DIR");
  return env != nullptr && env[0] != '\0' ? std::string(env) : std::string(PLV_EUROC_DIR);
}

class EurocStreams : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    const std::string mav0 = euroc_dir() + "/" + GetParam() + "/mav0";
    if (!std::ifstream(mav0 + "/imu0/data.csv")) {
      GTEST_SKIP() << "EuRoC clips not found at " << euroc_dir() << " (set PLV_EUROC_DIR to override)";
    }
    std::string err;
    ASSERT_TRUE(read_clip(mav0, &clip_, &err)) << err;
    ASSERT_GT(clip_.imu.size(), 500u);
    ASSERT_GT(clip_.frames.size(), 50u);
  }
  Clip clip_;
};

void expect_flagged(const Result& r, Code code, Severity sev) {
  EXPECT_GE(r.reg->count(code, sev), 1u) << to_string(code) << " " << to_string(sev) << " expected:\n" << r.text();
  if (sev == Severity::kRefusal) {
    EXPECT_FALSE(r.ok);
  }
}

TEST_P(EurocStreams, CleanClipGivesNoFinding) {
  const Result r = check(clip_);
  EXPECT_EQ(r.reg->size(), 0) << r.text();
  EXPECT_TRUE(r.ok);
}

TEST_P(EurocStreams, ImuStartingTwoSecondsLate) {
  Clip c = clip_;
  const TimeNs start = c.frames.front() + s_to_ns(2.0);
  c.imu.erase(std::remove_if(c.imu.begin(), c.imu.end(), [&](const ImuSample& s) { return s.t_ns < start; }),
              c.imu.end());
  const Result r = check(c);
  expect_flagged(r, Code::kImuStartsAfterCamera, Severity::kWarning);
  EXPECT_EQ(r.reg->size(), 1) << r.text();
}

TEST_P(EurocStreams, ImuEndingFiveSecondsEarly) {
  Clip c = clip_;
  const TimeNs end = c.frames.back() - s_to_ns(5.0);
  c.imu.erase(std::remove_if(c.imu.begin(), c.imu.end(), [&](const ImuSample& s) { return s.t_ns > end; }),
              c.imu.end());
  const Result r = check(c);
  // V1_01 is 4.7 s long: cutting 5 s leaves no overlap at all.
  if (c.imu.empty() || c.imu.back().t_ns < c.frames.front()) {
    expect_flagged(r, c.imu.empty() ? Code::kImuEmpty : Code::kClockDomain, Severity::kRefusal);
  } else {
    expect_flagged(r, Code::kImuEndsBeforeCamera, Severity::kWarning);
  }
}

TEST_P(EurocStreams, ImuOnAnotherClock) {
  Clip c = clip_;
  for (auto& s : c.imu) s.t_ns += s_to_ns(1e6);
  const Result r = check(c);
  expect_flagged(r, Code::kClockDomain, Severity::kRefusal);
  EXPECT_EQ(r.reg->size(), 1) << r.text();
}

TEST_P(EurocStreams, CameraStampsInMicroseconds) {
  Clip c = clip_;
  for (auto& t : c.frames) t /= 1000;
  const Result r = check(c);
  expect_flagged(r, Code::kCameraTimestampUnits, Severity::kRefusal);
  expect_flagged(r, Code::kClockDomain, Severity::kRefusal);
  EXPECT_NE(r.text().find("microseconds"), std::string::npos) << r.text();
}

TEST_P(EurocStreams, GyroInDegreesPerSecond) {
  Clip c = clip_;
  for (auto& s : c.imu) s.gyro_rad_s *= 57.3;
  const Result r = check(c);
  expect_flagged(r, Code::kGyroUnits, Severity::kRefusal);
}

TEST_P(EurocStreams, AccelerometerInG) {
  Clip c = clip_;
  for (auto& s : c.imu) s.accel_m_s2 /= 9.81;
  const Result r = check(c);
  expect_flagged(r, Code::kAccelUnits, Severity::kRefusal);
  EXPECT_EQ(r.reg->size(), 1) << r.text();
}

TEST_P(EurocStreams, ImuAtHundredHertzDeclaredTwoHundred) {
  Clip c = clip_;
  std::vector<ImuSample> half;
  for (std::size_t i = 0; i < c.imu.size(); i += 2) half.push_back(c.imu[i]);
  c.imu = half;
  const Result r = check(c, 200.0);
  expect_flagged(r, Code::kImuRateMismatch, Severity::kWarning);
  EXPECT_EQ(r.reg->size(), 1) << r.text();
  EXPECT_NE(r.text().find("measured rate 100 Hz"), std::string::npos) << r.text();
}

TEST_P(EurocStreams, ImuGap) {
  Clip c = clip_;
  c.imu.erase(c.imu.begin() + 300, c.imu.begin() + 340);  // 0.2 s
  const Result r = check(c);
  expect_flagged(r, Code::kImuGap, Severity::kWarning);
  EXPECT_EQ(r.reg->size(), 1) << r.text();
}

INSTANTIATE_TEST_SUITE_P(Clips, EurocStreams, ::testing::Values("MH_05_difficult_clip", "V1_01_easy_clip"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                           return std::string(p.param).substr(0, 5);
                         });

}  // namespace
}  // namespace plv::health
