// Zero-velocity update: the model's Jacobians against central differences (both error forms), the
// gated update against a dense textbook EKF update, the gate, and a filter at rest with and without ZUPT.
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "common/jacobian_check.hpp"
#include "common/ref_math.hpp"       // inverse, compiled once in plv_test_math
#include "plv/estimator/filter.hpp"  // Filter<kRobotWindow>, compiled once in plv::filter
#include "plv/estimator/zupt_model.hpp"
#include "plv/estimator/zupt_update.hpp"

namespace plv {
namespace {

ImuState moving_state() {
  ImuState x;
  x.R_G_I = so3::Exp(Vec3(0.3, -0.2, 0.9));
  x.v_I_in_G = Vec3(0.4, -0.7, 0.25);
  x.p_I_in_G = Vec3(1.0, 2.0, -0.5);
  x.b_g = Vec3(0.01, -0.02, 0.005);
  x.b_a = Vec3(0.1, 0.05, -0.08);
  return x;
}

class ZuptForms : public ::testing::TestWithParam<ErrorForm> {};

TEST_P(ZuptForms, VelocityJacobianMatchesFiniteDifferences) {
  const ErrorForm form = GetParam();
  const ImuState x = moving_state();  // v != 0, so the invariant rotation column is exercised
  Vec3 r;
  Mat<3, 15> H;
  zupt_velocity_residual(form, x, r, &H);
  EXPECT_LT((r + x.v_I_in_G).norm(), 1e-15);
  test::expect_jacobian_near(
      H,
      [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
        ImuState xp = x;
        retract_imu(form, Vec<15>(d), xp);
        Vec3 rp;
        zupt_velocity_residual(form, xp, rp);
        return -rp;  // h(x (+) d) - h(x) ~ H d
      },
      1e-7, "H_v");
  if (form == ErrorForm::kRightInvariant) {
    EXPECT_GT((H.block<3, 3>(0, idx::kTh).norm()), 0.1);
  } else {
    EXPECT_EQ((H.block<3, 3>(0, idx::kTh).norm()), 0.0);
  }
}

TEST_P(ZuptForms, GyroJacobianMatchesFiniteDifferences) {
  const ErrorForm form = GetParam();
  const ImuState x = moving_state();
  const Vec3 w_mean(0.012, -0.018, 0.004);
  Vec3 r;
  Mat<3, 15> H;
  zupt_gyro_residual(x, w_mean, r, &H);
  EXPECT_LT((r - (w_mean - x.b_g)).norm(), 1e-15);
  test::expect_jacobian_near(
      H,
      [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
        ImuState xp = x;
        retract_imu(form, Vec<15>(d), xp);
        Vec3 rp;
        zupt_gyro_residual(xp, w_mean, rp);
        return -rp;
      },
      1e-7, "H_w");
}

// The reference math below is in dynamic-size Eigen: the same numbers to the tests' tolerances, a
// fraction of the fixed-size instantiations (a 27x27 fixed-size inverse and products cost ~15 s of CPU
// to compile at -O3, more under the sanitizers).

/// A random SPD covariance of dimension d.
Eigen::MatrixXd random_spd(int d, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd A(d, d);
  for (int i = 0; i < d; ++i)
    for (int j = 0; j < d; ++j) A(i, j) = 0.05 * n(rng);
  return A * A.transpose() + 1e-4 * Eigen::MatrixXd::Identity(d, d);
}

/// Textbook EKF update with whitened-or-not rows on a covariance P0: K = P H^T (H P H^T + R)^-1,
/// dx = K r, P - K H P; gamma = r^T S^-1 r.
void dense_ekf(const Eigen::MatrixXd& P0, const Eigen::MatrixXd& H, const Eigen::VectorXd& r,
               const Eigen::VectorXd& sigma, Eigen::VectorXd& dx, Eigen::MatrixXd& P, double& gamma) {
  const Eigen::MatrixXd S = H * P0 * H.transpose() + Eigen::MatrixXd(sigma.cwiseProduct(sigma).asDiagonal());
  const Eigen::MatrixXd K = P0 * H.transpose() * test::inverse(S);
  dx = K * r;
  P = P0 - K * H * P0;
  gamma = r.dot(test::inverse(S) * r);
}

// One instantiation of the update for the tests below (IMU + two clones).
constexpr int kZuptTestDim = 27;

TEST_P(ZuptForms, UpdateEqualsTheDenseEkfUpdate) {
  constexpr int D = kZuptTestDim;
  const ErrorForm form = GetParam();
  ImuState x = moving_state();
  x.v_I_in_G *= 0.01;  // within the gate
  const Eigen::MatrixXd P0 = random_spd(D, 7);
  for (const bool gyro : {false, true}) {
    ZuptMeasurement z;
    z.sigma_velocity_m_s = 0.05;
    z.use_gyro = gyro;
    z.gyro_mean_rad_s = x.b_g + Vec3(0.002, -0.001, 0.001);
    z.sigma_gyro_rad_s = 0.01;
    Mat<D, D> P = P0;
    Vec<D> dx;
    linalg::GemmWorkspace ws;
    ZuptUpdate<D> upd(0.95);
    const ZuptResult res = upd.update(form, x, P, ws, z, dx);
    ASSERT_EQ(res.status, ZuptStatus::kApplied) << "chi2 " << res.chi2;
    ASSERT_EQ(res.rows, gyro ? 6 : 3);
    Vec3 rv, rw;
    Mat<3, 15> Hv, Hw;
    zupt_velocity_residual(form, x, rv, &Hv);
    zupt_gyro_residual(x, z.gyro_mean_rad_s, rw, &Hw);
    const int m = gyro ? 6 : 3;
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m, D);
    Eigen::VectorXd r(m), sig(m);
    H.block<3, 15>(0, 0) = Hv;  // fixed-size blocks: GCC 12 -Warray-bounds on AVX-512 otherwise
    r.head<3>() = rv;
    sig.head<3>().setConstant(z.sigma_velocity_m_s);
    if (gyro) {
      H.block<3, 15>(3, 0) = Hw;
      r.tail<3>() = rw;
      sig.tail<3>().setConstant(z.sigma_gyro_rad_s);
    }
    Eigen::VectorXd dx_ref;
    Eigen::MatrixXd P_ref;
    double gamma = 0.0;
    dense_ekf(P0, H, r, sig, dx_ref, P_ref, gamma);
    EXPECT_LT((Eigen::VectorXd(dx) - dx_ref).norm(), 1e-12 * (1.0 + dx_ref.norm()));
    EXPECT_LT((Eigen::MatrixXd(P) - P_ref).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(res.chi2, gamma, 1e-9 * (1.0 + gamma));
    EXPECT_EQ((P - P.transpose()).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST_P(ZuptForms, GateRejectsAMovingPlatformAndBadInput) {
  constexpr int D = kZuptTestDim;     // the gate does not depend on the dimension: the update's one instantiation
  const ImuState x = moving_state();  // 0.85 m/s against a 1 cm/s ZUPT
  Mat<D, D> P = 1e-4 * Mat<D, D>::Identity();
  const Mat<D, D> P0 = P;
  Vec<D> dx = Vec<D>::Zero();
  linalg::GemmWorkspace ws;
  ZuptUpdate<D> upd(0.95);
  ZuptMeasurement z;
  ZuptResult res = upd.update(GetParam(), x, P, ws, z, dx);
  EXPECT_EQ(res.status, ZuptStatus::kChi2);
  EXPECT_GT(res.chi2, res.threshold);
  EXPECT_NEAR(res.threshold, 7.8147, 1e-3);  // chi2(3) at 95 %
  EXPECT_EQ(P, P0);
  z.sigma_velocity_m_s = 0.0;
  EXPECT_EQ(upd.update(GetParam(), x, P, ws, z, dx).status, ZuptStatus::kBadInput);
  z.sigma_velocity_m_s = 0.01;
  z.use_gyro = true;
  z.gyro_mean_rad_s.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(upd.update(GetParam(), x, P, ws, z, dx).status, ZuptStatus::kBadInput);
  EXPECT_EQ(P, P0);
}

// A filter standing still for 5 s with a wrong initial velocity (2 cm/s) and an accelerometer bias it
// does not know (0.05 m/s^2): dead reckoning drifts by decimetres; with a ZUPT at every 20 Hz frame the
// velocity stays near 0 and the position within a few millimetres.
struct AtRestRun {
  double max_drift_m = 0.0;
  double final_speed_m_s = 0.0;
  double final_ba_error = 0.0;  ///< accelerometer bias error along gravity
  ZuptStats zupt;
};

AtRestRun run_at_rest(ErrorForm form, bool zupt) {
  using F = Filter<kRobotWindow>;
  FilterConfig cfg;
  cfg.error_form = form;
  auto f = std::make_unique<F>(cfg);
  const Mat3 R = so3::Exp(Vec3(0.05, -0.03, 1.2));
  const Vec3 b_g(0.004, -0.003, 0.002), b_a(0.05, -0.04, 0.03);
  ImuState x0;
  x0.R_G_I = R;
  x0.b_g = b_g;
  x0.v_I_in_G = Vec3(0.02, 0.0, 0.0);  // truth: at rest
  Vec<15> sig;
  sig << Vec3::Constant(0.01), Vec3::Constant(0.05), Vec3::Constant(1e-4), Vec3::Constant(0.005), Vec3::Constant(0.1);
  f->initialize(x0, sig.cwiseProduct(sig).asDiagonal());
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  const double sg = cfg.imu_noise.gyro_noise_density * std::sqrt(200.0);
  const double sa = cfg.imu_noise.accel_noise_density * std::sqrt(200.0);
  AtRestRun out;
  for (int k = 0; k <= 1000; ++k) {  // 5 s at 200 Hz
    const double t = k / 200.0;
    ImuSample s;
    s.t_ns = s_to_ns(t);
    s.gyro_rad_s = b_g + sg * Vec3(n(rng), n(rng), n(rng));
    s.accel_m_s2 = R.transpose() * Vec3(0, 0, 9.81) + b_a + sa * Vec3(n(rng), n(rng), n(rng));
    f->add_imu(s);
    if (k > 0 && k % 10 == 0) {
      f->propagate_to(s.t_ns);
      if (zupt) {
        ZuptMeasurement z;
        z.use_gyro = true;
        z.gyro_mean_rad_s = s.gyro_rad_s;
        z.sigma_gyro_rad_s = sg;
        f->zero_velocity_update(z);
      }
      f->add_frame(s.t_ns, nullptr, 0);
      out.max_drift_m = std::max(out.max_drift_m, f->imu().p_I_in_G.norm());
    }
  }
  out.final_speed_m_s = f->imu().v_I_in_G.norm();
  // At rest only the bias along gravity is observable (a horizontal bias looks like a tilt).
  out.final_ba_error = std::abs((f->imu().b_a - b_a).dot(R.transpose() * Vec3::UnitZ()));
  out.zupt = f->zupt_stats();
  EXPECT_EQ(f->stats().update_failures, 0u);
  const auto P = f->covariance();
  EXPECT_LT((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(P.diagonal().minCoeff(), -1e-12);
  return out;
}

TEST_P(ZuptForms, FilterAtRestKeepsStillWithZuptAndDriftsWithout) {
  const AtRestRun with = run_at_rest(GetParam(), true);
  const AtRestRun without = run_at_rest(GetParam(), false);
  EXPECT_EQ(with.zupt.applied, 100u);
  EXPECT_EQ(with.zupt.chi2, 0u);
  EXPECT_EQ(without.zupt.applied, 0u);
  EXPECT_LT(with.final_speed_m_s, 0.003);
  EXPECT_LT(with.max_drift_m, 0.01);
  EXPECT_GT(without.max_drift_m, 0.1);  // 2 cm/s x 5 s + bias: dead reckoning
  EXPECT_GT(without.max_drift_m, 20.0 * with.max_drift_m);
  EXPECT_LT(with.final_ba_error, 0.005);  // 0.03 m/s^2 along gravity at the start
}

INSTANTIATE_TEST_SUITE_P(BothForms, ZuptForms, ::testing::Values(ErrorForm::kRightInvariant, ErrorForm::kStandard));

}  // namespace
}  // namespace plv
