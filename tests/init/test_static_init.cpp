// Static initialization: on a simulated standstill (tilted IMU, gyro bias, white noise and a rotor-like
// vibration) it recovers gravity's direction and the gyro bias; it refuses a moving IMU, moving images,
// an uncovered window and a specific force that is not gravity.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "plv/estimator/so3.hpp"
#include "plv/init/static_init.hpp"

namespace plv::init {
namespace {

struct Standstill {
  Mat3 R_G_I = so3::Exp(Vec3(0.3, -0.2, 1.0));
  Vec3 b_g = Vec3(0.01, -0.02, 0.08);
  double vib = 0.3;         // [m/s^2] sinusoidal vibration amplitude
  double move_accel = 0.0;  // [m/s^2] a real acceleration (moving platform)
};

void feed(StaticInitializer& init, const Standstill& s, double seconds, double disparity_px) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  const Vec3 f_I = s.R_G_I.transpose() * Vec3(0, 0, 9.81);
  for (int i = 0; i <= static_cast<int>(seconds * 200); ++i) {
    const double t = i / 200.0;
    ImuSample m;
    m.t_ns = s_to_ns(t);
    m.gyro_rad_s = s.b_g + 0.003 * Vec3(n(rng), n(rng), n(rng));
    m.accel_m_s2 = f_I + 0.03 * Vec3(n(rng), n(rng), n(rng)) + s.vib * std::sin(2 * M_PI * 37 * t) * Vec3(1, 0.5, 0.2) +
                   s.move_accel * std::sin(2 * M_PI * 0.7 * t) * Vec3(1, 0, 0) * 4.0;
    init.add_imu(m);
    if (i % 10 == 0) init.add_frame(m.t_ns, disparity_px);
  }
}

TEST(StaticInit, RecoversGravityDirectionAndGyroBias) {
  StaticInitializer init;
  const Standstill s;
  feed(init, s, 1.5, 0.2);
  const StaticInitResult r = init.try_initialize(s_to_ns(1.5));
  ASSERT_EQ(r.status, StaticInitStatus::kOk) << to_string(r.status);
  // Roll and pitch: R_G_I maps the IMU's up direction to G's up.
  const Vec3 up_true = s.R_G_I.transpose() * Vec3::UnitZ();
  EXPECT_LT(std::acos(std::min(1.0, (r.x0.R_G_I.transpose() * Vec3::UnitZ()).dot(up_true))), 2e-3);
  EXPECT_LT((r.x0.b_g - s.b_g).norm(), 1e-3);
  EXPECT_EQ(r.x0.t_ns, s_to_ns(1.5));
  EXPECT_TRUE(r.x0.v_I_in_G.isZero() && r.x0.p_I_in_G.isZero());
  EXPECT_GT(r.P0(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(r.P0(1, 0), 0.0);
}

TEST(StaticInit, AlignsGravityInEveryAttitudeIncludingUpsideDown) {
  // Level, tilted, on its side, nearly and exactly upside down (the antiparallel case of the
  // two-vector rotation): R_G_I must be a rotation taking the measured up direction to G's z.
  for (const Vec3& rv : {Vec3(0, 0, 0), Vec3(0.3, -0.2, 1.0), Vec3(M_PI / 2, 0, 0), Vec3(M_PI - 1e-6, 0, 0.2),
                         Vec3(M_PI, 0, 0), Vec3(0, M_PI, 0)}) {
    StaticInitializer init;
    Standstill s;
    s.R_G_I = so3::Exp(rv);
    feed(init, s, 1.5, 0.2);
    const StaticInitResult r = init.try_initialize(s_to_ns(1.5));
    ASSERT_EQ(r.status, StaticInitStatus::kOk) << to_string(r.status);
    const Mat3& R = r.x0.R_G_I;
    EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 1e-9) << rv.transpose();
    EXPECT_NEAR(R.determinant(), 1.0, 1e-9) << rv.transpose();
    const Vec3 up_true = s.R_G_I.transpose() * Vec3::UnitZ();
    EXPECT_LT(std::acos(std::min(1.0, (R.transpose() * Vec3::UnitZ()).dot(up_true))), 2e-3) << rv.transpose();
  }
}

TEST(StaticInit, RefusesMotionAndMissingData) {
  {
    StaticInitializer init;
    Standstill s;
    feed(init, s, 0.5, 0.2);
    EXPECT_EQ(init.try_initialize(s_to_ns(0.5)).status, StaticInitStatus::kNotEnoughData);
  }
  {
    StaticInitializer init;
    Standstill s;
    s.move_accel = 1.0;
    feed(init, s, 1.5, 0.2);
    EXPECT_EQ(init.try_initialize(s_to_ns(1.5)).status, StaticInitStatus::kImuMoving);
  }
  {
    StaticInitializer init;
    feed(init, Standstill{}, 1.5, 3.0);
    const StaticInitResult r = init.try_initialize(s_to_ns(1.5));
    EXPECT_EQ(r.status, StaticInitStatus::kImageMoving);
    EXPECT_DOUBLE_EQ(r.max_disparity_px, 3.0);
  }
  {
    StaticInitializer init;
    feed(init, Standstill{}, 1.5, 0.2);
    EXPECT_EQ(init.try_initialize(s_to_ns(1.5), 3.7).status, StaticInitStatus::kBadGravity);
  }
}

}  // namespace
}  // namespace plv::init
