// The analytic trajectory derivatives against finite differences.
#include <gtest/gtest.h>

#include <cmath>

#include "plv/estimator/so3.hpp"
#include "plv/sim/trajectory.hpp"

namespace plv::sim {
namespace {

constexpr double kTimes[] = {0.0, 0.37, 3.3, 7.77, 12.5, 24.99, 101.1, 249.0};

TEST(SimTrajectory, VelocityAndAccelerationMatchFiniteDifferences) {
  const CircleTrajectory traj;
  const double h = 1e-4;
  for (double t : kTimes) {
    const TrajectoryState s = traj.at(t), sp = traj.at(t + h), sm = traj.at(t - h);
    const Vec3 v_fd = (sp.p_I_in_G - sm.p_I_in_G) / (2.0 * h);
    const Vec3 a_fd = (sp.v_I_in_G - sm.v_I_in_G) / (2.0 * h);
    EXPECT_LT((v_fd - s.v_I_in_G).norm(), 1e-6) << "t=" << t;
    EXPECT_LT((a_fd - s.a_I_in_G).norm(), 1e-6) << "t=" << t;
  }
}

TEST(SimTrajectory, AngularVelocityMatchesFiniteDifferences) {
  const CircleTrajectory traj;
  const double h = 1e-4;
  for (double t : kTimes) {
    const TrajectoryState s = traj.at(t), sp = traj.at(t + h), sm = traj.at(t - h);
    // dR/dt = R [w]x  =>  R(t-h)^T R(t+h) ~ Exp(2 h w).
    const Vec3 w_fd = so3::Log(sm.R_G_I.transpose() * sp.R_G_I) / (2.0 * h);
    EXPECT_LT((w_fd - s.w_I).norm(), 1e-7) << "t=" << t;
    EXPECT_LT((s.R_G_I.transpose() * s.R_G_I - Mat3::Identity()).norm(), 1e-12);
    EXPECT_NEAR(s.R_G_I.determinant(), 1.0, 1e-12);
  }
}

TEST(SimTrajectory, ScenarioGeometry) {
  const TrajectoryConfig cfg;
  const CircleTrajectory traj(cfg);
  EXPECT_NEAR(traj.duration_s(), 250.0, 1e-12);  // ten loops of 25 s
  EXPECT_GT(cfg.speed_m_s(), 1.0);
  EXPECT_LT(cfg.speed_m_s(), 2.0);
  for (double t : kTimes) {
    const TrajectoryState s = traj.at(t);
    EXPECT_NEAR(s.p_I_in_G.head<2>().norm(), 6.0, 1e-12);
    EXPECT_NEAR(s.p_I_in_G.z(), cfg.height_m, cfg.height_amplitude_m + 1e-12);
    // The IMU x axis points along the horizontal velocity (up to the roll/pitch wobble).
    const Vec3 fwd = s.R_G_I.col(0);
    const Vec3 vh(s.v_I_in_G.x(), s.v_I_in_G.y(), 0.0);
    EXPECT_GT(fwd.dot(vh.normalized()), std::cos(0.07));
    // z stays close to up.
    EXPECT_GT(s.R_G_I.col(2).z(), std::cos(0.07));
  }
  // Ten full loops end where they started (horizontally).
  EXPECT_LT((traj.at(traj.duration_s()).p_I_in_G - traj.at(0.0).p_I_in_G).head<2>().norm(), 1e-9);
}

TEST(SimTrajectory, WobbleExcitesAllAxes) {
  const CircleTrajectory traj;
  Vec3 wmax = Vec3::Zero();
  for (int i = 0; i < 1000; ++i) wmax = wmax.cwiseMax(traj.at(0.025 * i).w_I.cwiseAbs());
  EXPECT_GT(wmax.x(), 0.02);
  EXPECT_GT(wmax.y(), 0.02);
  EXPECT_GT(wmax.z(), 0.2);
}

}  // namespace
}  // namespace plv::sim
