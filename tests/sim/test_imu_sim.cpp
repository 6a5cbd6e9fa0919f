// Synthetic IMU: integrating noise-free samples reproduces the truth; noise has the modelled size.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "plv/estimator/so3.hpp"
#include "plv/sim/imu_sim.hpp"
#include "plv/sim/rng.hpp"
#include "plv/sim/trajectory.hpp"

namespace plv::sim {
namespace {

ImuSimConfig noise_free() {
  ImuSimConfig c;
  c.white_noise = false;
  c.bias_walk = false;
  return c;
}

TEST(SimImu, IdealSamplesSatisfyTheMeasurementModel) {
  const CircleTrajectory traj;
  const ImuSimConfig cfg = noise_free();
  Rng n(1), w(2);
  const std::vector<ImuSample> imu = simulate_imu(traj, cfg, 1'000'000'000, 101, n, w);
  ASSERT_EQ(imu.size(), 101U);
  for (std::size_t k = 0; k < imu.size(); ++k) {
    EXPECT_EQ(imu[k].t_ns, 1'000'000'000 + static_cast<TimeNs>(k) * 10'000'000);
    const TrajectoryState s = traj.at(0.01 * static_cast<double>(k));
    // R a_meas + g = kinematic acceleration.
    EXPECT_LT((s.R_G_I * imu[k].accel_m_s2 + cfg.gravity_in_G - s.a_I_in_G).norm(), 1e-12);
    EXPECT_LT((imu[k].gyro_rad_s - s.w_I).norm(), 1e-15);
  }
  // At rest the accelerometer would read +9.81 up; here it reads about that plus the centripetal part.
  EXPECT_NEAR(imu[0].accel_m_s2.norm(), std::sqrt(9.81 * 9.81 + std::pow(traj.config().speed_m_s(), 4) / 36.0), 0.2);
}

// Strapdown integration of the noise-free samples (second order: rotation with the trapezoidal rate and
// the Magnus correction, velocity and position with linearly interpolated world-frame acceleration)
// must track the analytic trajectory over a whole loop.
TEST(SimImu, IntegratingNoiseFreeSamplesReproducesTheTrajectory) {
  const CircleTrajectory traj;
  const ImuSimConfig cfg = noise_free();
  Rng n(1), w(2);
  const int count = 2501;  // one loop of 25 s
  const std::vector<ImuSample> imu = simulate_imu(traj, cfg, 0, count, n, w);
  const double dt = 0.01;
  const TrajectoryState s0 = traj.at(0.0);
  Mat3 R = s0.R_G_I;
  Vec3 v = s0.v_I_in_G, p = s0.p_I_in_G;
  const Vec3 g = cfg.gravity_in_G;
  double max_p = 0.0, max_th = 0.0, max_v = 0.0;
  for (int k = 0; k + 1 < count; ++k) {
    const ImuSample& a = imu[static_cast<std::size_t>(k)];
    const ImuSample& b = imu[static_cast<std::size_t>(k) + 1];
    const Mat3 R1 =
        R * so3::Exp(0.5 * dt * (a.gyro_rad_s + b.gyro_rad_s) + dt * dt / 12.0 * a.gyro_rad_s.cross(b.gyro_rad_s));
    const Vec3 acc0 = R * a.accel_m_s2 + g;
    const Vec3 acc1 = R1 * b.accel_m_s2 + g;
    p += v * dt + dt * dt / 6.0 * (2.0 * acc0 + acc1);
    v += 0.5 * dt * (acc0 + acc1);
    R = so3::normalized(R1);
    const TrajectoryState s = traj.at(dt * (k + 1));
    max_p = std::max(max_p, (p - s.p_I_in_G).norm());
    max_v = std::max(max_v, (v - s.v_I_in_G).norm());
    max_th = std::max(max_th, so3::Log(s.R_G_I * R.transpose()).norm());
  }
  EXPECT_LT(max_th, 1e-6);
  EXPECT_LT(max_v, 1e-3);
  EXPECT_LT(max_p, 5e-3);
}

TEST(SimImu, NoiseAndBiasWalkHaveTheModelledSize) {
  const CircleTrajectory traj;
  ImuSimConfig cfg;
  cfg.b_g0 = Vec3(0.001, -0.002, 0.003);
  cfg.b_a0 = Vec3(0.01, 0.02, -0.03);
  Rng n(3), w(4);
  const int count = 5000;
  std::vector<ImuBias> bias;
  const std::vector<ImuSample> imu = simulate_imu(traj, cfg, 0, count, n, w, &bias);
  ASSERT_EQ(bias.size(), static_cast<std::size_t>(count));
  EXPECT_EQ(bias[0].b_g, cfg.b_g0);
  EXPECT_EQ(bias[0].b_a, cfg.b_a0);
  double sg = 0.0, sa = 0.0, swg = 0.0, swa = 0.0;
  for (int k = 0; k < count; ++k) {
    const auto i = static_cast<std::size_t>(k);
    Vec3 w_true, f_true;
    ideal_imu(traj.at(0.01 * k), cfg.gravity_in_G, w_true, f_true);
    sg += (imu[i].gyro_rad_s - w_true - bias[i].b_g).squaredNorm();
    sa += (imu[i].accel_m_s2 - f_true - bias[i].b_a).squaredNorm();
    if (k > 0) {
      swg += (bias[i].b_g - bias[i - 1].b_g).squaredNorm();
      swa += (bias[i].b_a - bias[i - 1].b_a).squaredNorm();
    }
  }
  const double n3 = 3.0 * count;
  const double dt = 0.01;
  EXPECT_NEAR(std::sqrt(sg / n3), cfg.noise.gyro_noise_density / std::sqrt(dt), 0.03 * 1.6968e-3);
  EXPECT_NEAR(std::sqrt(sa / n3), cfg.noise.accel_noise_density / std::sqrt(dt), 0.03 * 2.0e-2);
  EXPECT_NEAR(std::sqrt(swg / (n3 - 3)), cfg.noise.gyro_random_walk * std::sqrt(dt), 0.03 * 1.9393e-6);
  EXPECT_NEAR(std::sqrt(swa / (n3 - 3)), cfg.noise.accel_random_walk * std::sqrt(dt), 0.03 * 3.0e-4);
}

}  // namespace
}  // namespace plv::sim
