// Gyro against a visual rotation estimate: deg/s, wrong scale and a consistent gyro.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "plv/health/gyro_vision.hpp"
#include "plv/health/report.hpp"

namespace plv::health {
namespace {

/// Feed n frame intervals of a rotation of 1..3 deg, the visual estimate with 0.05 deg noise.
double feed(GyroVisionMonitor& m, double gyro_scale, int n) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> angle(1.0, 3.0);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (int i = 0; i < n; ++i) {
    const double a = angle(rng) / 57.29577951308232;
    m.feed(s_to_ns(0.05 * i), gyro_scale * a, a + noise(rng) / 57.29577951308232);
  }
  return m.ratio();
}

TEST(GyroVision, ConsistentGyroGivesNoFinding) {
  Registry reg;
  GyroVisionMonitor m(GyroVisionConfig{}, &reg, "imu");
  EXPECT_NEAR(feed(m, 1.0, 100), 1.0, 0.05);
  EXPECT_EQ(reg.size(), 0) << format_console(reg);
}

TEST(GyroVision, DegreesPerSecondIsRefused) {
  Registry reg;
  GyroVisionMonitor m(GyroVisionConfig{}, &reg, "imu");
  EXPECT_NEAR(feed(m, 57.29577951308232, 40), 57.3, 3.0);
  ASSERT_EQ(reg.size(), 1) << format_console(reg);
  EXPECT_EQ(reg[0].code, Code::kGyroUnits);
  EXPECT_EQ(reg[0].severity, Severity::kRefusal);
  EXPECT_EQ(reg[0].count, 2u);  // two batches of 20 intervals
}

TEST(GyroVision, ScaleErrorIsAWarning) {
  Registry reg;
  GyroVisionMonitor m(GyroVisionConfig{}, &reg, "imu");
  feed(m, 2.0, 20);
  ASSERT_EQ(reg.size(), 1);
  EXPECT_EQ(reg[0].code, Code::kGyroVisionMismatch);
  EXPECT_EQ(reg[0].severity, Severity::kWarning);
}

TEST(GyroVision, SmallAndInvalidIntervalsAreSkipped) {
  Registry reg;
  GyroVisionMonitor m(GyroVisionConfig{}, &reg, "imu");
  for (int i = 0; i < 100; ++i) {
    m.feed(i, 57.0 * 1e-4, 1e-4);  // below the visual resolution
    m.feed(i, std::nan(""), 0.1);
    m.feed(i, 0.1, std::numeric_limits<double>::infinity());
  }
  EXPECT_EQ(m.intervals(), 0);
  EXPECT_EQ(m.evaluate(), 0.0);
  EXPECT_EQ(reg.size(), 0);
}

}  // namespace
}  // namespace plv::health
