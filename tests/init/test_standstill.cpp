// The standstill detector on its own: window statistics, samples after the tested time ignored, a
// non-finite disparity counted as motion, and the bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "plv/init/standstill.hpp"

namespace plv::init {
namespace {

/// 2 s at 200 Hz with a constant gyro and accel reading plus a +-a square wave on accel x; a frame every
/// 50 ms with the given disparity.
void feed(StandstillDetector& d, double seconds, double square_m_s2, double disparity_px) {
  for (int i = 0; i <= static_cast<int>(seconds * 200); ++i) {
    ImuSample s;
    s.t_ns = s_to_ns(i / 200.0);
    s.gyro_rad_s = Vec3(0.01, -0.02, 0.03);
    s.accel_m_s2 = Vec3((i % 2 == 0 ? 1.0 : -1.0) * square_m_s2, 0.0, 9.81);
    d.add_imu(s);
    if (i % 10 == 0) d.add_frame(s.t_ns, disparity_px);
  }
}

TEST(Standstill, WindowStatisticsAndStatus) {
  StandstillDetector d;
  feed(d, 2.0, 0.5, 0.3);
  const StandstillResult r = d.test(s_to_ns(2.0));
  ASSERT_EQ(r.status, StandstillStatus::kStill) << to_string(r.status);
  EXPECT_EQ(r.imu_samples, 201);  // [1 s, 2 s] at 200 Hz
  EXPECT_EQ(r.frames, 21);
  EXPECT_LT((r.gyro_mean - Vec3(0.01, -0.02, 0.03)).norm(), 1e-12);
  EXPECT_NEAR(r.accel_mean.z(), 9.81, 1e-12);
  EXPECT_NEAR(r.accel_std.x(), 0.5, 0.01);
  EXPECT_NEAR(r.gyro_std.norm(), 0.0, 1e-7);
  EXPECT_DOUBLE_EQ(r.max_disparity_px, 0.3);
  // Tested at 1.5 s, the samples after it do not count.
  EXPECT_EQ(d.test(s_to_ns(1.5)).imu_samples, 201);
  EXPECT_EQ(d.test(s_to_ns(0.5)).status, StandstillStatus::kNotEnoughData);
}

TEST(Standstill, RefusesMotion) {
  {
    StandstillDetector d;
    feed(d, 2.0, 2.5, 0.3);  // spread 2.5 m/s^2 > 2.0
    EXPECT_EQ(d.test(s_to_ns(2.0)).status, StandstillStatus::kImuMoving);
  }
  {
    StandstillDetector d;
    feed(d, 2.0, 0.5, 1.5);
    EXPECT_EQ(d.test(s_to_ns(2.0)).status, StandstillStatus::kImageMoving);
  }
  {
    StandstillDetector d;
    feed(d, 2.0, 0.5, 0.3);
    d.add_frame(s_to_ns(2.01), std::numeric_limits<double>::quiet_NaN());
    EXPECT_EQ(d.test(s_to_ns(2.01)).status, StandstillStatus::kImageMoving);
    EXPECT_EQ(d.test(s_to_ns(2.0)).status, StandstillStatus::kStill);  // the NaN frame is after 2.0 s
  }
  {
    StandstillConfig cfg;
    cfg.max_disparity_px = 0.2;
    StandstillDetector d(cfg);
    feed(d, 2.0, 0.5, 0.3);
    EXPECT_EQ(d.test(s_to_ns(2.0)).status, StandstillStatus::kImageMoving);
  }
}

}  // namespace
}  // namespace plv::init
