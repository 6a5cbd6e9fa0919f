// IMU propagation: the transition matrix Phi against finite differences of the nonlinear mean
// propagation, for both error forms; Qd symmetric positive semi-definite.
#include <gtest/gtest.h>

#include "common/jacobian_check.hpp"
#include "common/ref_math.hpp"  // symmetric_eigenvalues, compiled once in plv_test_math
#include "plv/estimator/imu_propagator.hpp"

namespace plv {
namespace {

ImuState sample_state() {
  ImuState x;
  x.R_G_I = so3::Exp(Vec3(0.3, -0.2, 1.0));
  x.v_I_in_G = Vec3(1.0, -0.5, 0.2);
  x.p_I_in_G = Vec3(3.0, 1.0, -2.0);
  x.b_g = Vec3(0.01, -0.02, 0.005);
  x.b_a = Vec3(0.05, 0.1, -0.08);
  return x;
}

class PropagatorForms : public ::testing::TestWithParam<ErrorForm> {};

TEST_P(PropagatorForms, PhiMatchesFiniteDifferencesOfTheMean) {
  const ErrorForm form = GetParam();
  const ImuNoise noise;
  const Vec3 g(0, 0, -9.81);
  const Vec3 gyro(0.4, -0.3, 0.9), accel(0.5, 0.3, 9.5);
  for (const double dt : {0.005, 0.05}) {
    const ImuState x0 = sample_state();
    ImuState x1 = x0;
    Mat15 Phi, Qd;
    propagate_imu_interval(form, noise, g, gyro, accel, dt, x1, Phi, Qd);
    // Perturb the start by d, propagate with the same measurements, take the error at the end.
    test::expect_jacobian_near(
        Phi,
        [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
          ImuState xs = x0;
          retract_imu(form, Vec<15>(d), xs);
          Mat15 P2, Q2;
          propagate_imu_interval(form, noise, g, gyro, accel, dt, xs, P2, Q2);
          return imu_error(form, xs, x1);
        },
        // RK4 over the interval: a tight tolerance at 200 Hz, a looser one at 20 Hz.
        dt < 0.01 ? 1e-6 : 2e-4, "Phi dt=" + std::to_string(dt), 1e-6);
    EXPECT_LT((Qd - Qd.transpose()).norm(), 1e-18);
    EXPECT_GE(test::symmetric_eigenvalues(Qd).minCoeff(), -1e-18);
  }
}

TEST_P(PropagatorForms, NoiseFreeConstantInputsIntegrateExactly) {
  // Constant body rate and specific force: closed-form mean equals a fine Euler integration.
  const ErrorForm form = GetParam();
  ImuState x = sample_state();
  x.b_g.setZero();
  x.b_a.setZero();
  const Vec3 g(0, 0, -9.81), gyro(0.2, 0.1, -0.5), accel(0.3, -0.2, 9.7);
  ImuState coarse = x;
  Mat15 Phi, Qd;
  propagate_imu_interval(form, ImuNoise{}, g, gyro, accel, 0.1, coarse, Phi, Qd);
  ImuState fine = x;
  const int n = 100000;
  const double h = 0.1 / n;
  for (int i = 0; i < n; ++i) {
    const Vec3 a_G = fine.R_G_I * accel + g;
    fine.p_I_in_G += fine.v_I_in_G * h + 0.5 * a_G * h * h;
    fine.v_I_in_G += a_G * h;
    fine.R_G_I = fine.R_G_I * so3::Exp(gyro * h);
  }
  EXPECT_LT((coarse.p_I_in_G - fine.p_I_in_G).norm(), 1e-6);
  EXPECT_LT((coarse.v_I_in_G - fine.v_I_in_G).norm(), 1e-6);
  EXPECT_LT(so3::Log(coarse.R_G_I * fine.R_G_I.transpose()).norm(), 1e-9);
}

TEST(Propagator, QdMatchesFineIntegral) {
  // Qd by Simpson against a fine Riemann sum of Phi(dt,s) G Qc G^T Phi(dt,s)^T.
  for (const ErrorForm form : {ErrorForm::kRightInvariant, ErrorForm::kStandard}) {
    const ImuNoise noise;
    const Vec3 g(0, 0, -9.81), gyro(0.4, -0.3, 0.9), accel(0.5, 0.3, 9.5);
    const ImuState x0 = sample_state();
    const double dt = 0.01;
    ImuState x1 = x0;
    Mat15 Phi, Qd;
    propagate_imu_interval(form, noise, g, gyro, accel, dt, x1, Phi, Qd);
    const int n = 200;
    Mat15 acc = Mat15::Zero();
    for (int i = 0; i < n; ++i) {
      const double s = (i + 0.5) * dt / n;
      // State at s, then transition from s to dt by propagating the remaining interval.
      ImuState xs = x0;
      Mat15 P_0s, Q_0s, P_sd, Q_sd;
      propagate_imu_interval(form, noise, g, gyro, accel, s, xs, P_0s, Q_0s);
      const Vec3 a = accel - x0.b_a;
      ErrorDynamics d;
      error_dynamics(form, xs.R_G_I, xs.v_I_in_G, xs.p_I_in_G, a, g, d);
      ImuState xr = xs;
      propagate_imu_interval(form, noise, g, gyro, accel, dt - s, xr, P_sd, Q_sd);
      Mat<12, 12> Qc = Mat<12, 12>::Zero();
      Qc.diagonal() << Vec3::Constant(noise.gyro_noise_density * noise.gyro_noise_density),
          Vec3::Constant(noise.gyro_random_walk * noise.gyro_random_walk),
          Vec3::Constant(noise.accel_noise_density * noise.accel_noise_density),
          Vec3::Constant(noise.accel_random_walk * noise.accel_random_walk);
      acc += (dt / n) * (P_sd * d.G * Qc * d.G.transpose() * P_sd.transpose());
    }
    EXPECT_LT((acc - Qd).norm(), 1e-4 * Qd.norm()) << to_string(form);
  }
}

INSTANTIATE_TEST_SUITE_P(BothForms, PropagatorForms,
                         ::testing::Values(ErrorForm::kRightInvariant, ErrorForm::kStandard));

}  // namespace
}  // namespace plv
