// Point measurement model: analytic Jacobians against central differences for both error forms,
// and Proposition 1 (additive vs invariant landmark error give the same projected Jacobian).
#include <gtest/gtest.h>

#include <Eigen/LU>

#include "common/jacobian_check.hpp"
#include "plv/estimator/point_model.hpp"

namespace plv {
namespace {

CameraClone make_clone(const Vec3& phi, const Vec3& p) {
  CameraClone c;
  c.R_G_C = so3::Exp(phi);
  c.p_C_in_G = p;
  return c;
}

class PointModelForms : public ::testing::TestWithParam<ErrorForm> {};

TEST_P(PointModelForms, CloneAndLandmarkJacobiansMatchFiniteDifferences) {
  const ErrorForm form = GetParam();
  const CameraClone C = make_clone(Vec3(0.2, -0.1, 0.4), Vec3(1.0, 2.0, -0.5));
  const Vec3 p_f = C.p_C_in_G + C.R_G_C * Vec3(0.3, -0.2, 4.0);
  const Vec2 uv(0.07, -0.05);
  Vec2 r;
  Mat<2, 6> Hc;
  Mat<2, 3> Hf;
  ASSERT_TRUE(point_residual(form, C, p_f, uv, r, &Hc, &Hf));
  // r(x^) - r(x) ~ -H d  =>  h(x (+) d) - h(x) ~ H d, i.e. -(r(x (+) d) - r(x)).
  test::expect_jacobian_near(
      Hc,
      [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
        CameraClone Cp = C;
        retract_rt(form, d.head<3>(), d.tail<3>(), Cp.R_G_C, Cp.p_C_in_G);
        Vec2 rp = Vec2::Zero();
        point_residual(form, Cp, p_f, uv, rp);
        return -rp;
      },
      1e-6, "H_clone");
  test::expect_jacobian_near(
      Hf,
      [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
        Vec2 rp = Vec2::Zero();
        point_residual(form, C, p_f + Vec3(d), uv, rp);
        return -rp;
      },
      1e-6, "H_f");
}

TEST_P(PointModelForms, RejectsPointsBehindTheCamera) {
  const CameraClone C = make_clone(Vec3::Zero(), Vec3::Zero());
  Vec2 r;
  EXPECT_FALSE(point_residual(GetParam(), C, Vec3(0, 0, -1), Vec2::Zero(), r));
  EXPECT_FALSE(point_residual(GetParam(), C, Vec3(1, 0, 0), Vec2::Zero(), r));
}

INSTANTIATE_TEST_SUITE_P(BothForms, PointModelForms,
                         ::testing::Values(ErrorForm::kRightInvariant, ErrorForm::kStandard));

TEST(PointModel, AnchorJacobianMatchesFiniteDifferences) {
  // Invariant landmark error anchored at clone A: p_f = Exp(th_A) p_f^ + J_l(th_A) f.
  const CameraClone A = make_clone(Vec3(0.1, 0.2, -0.3), Vec3(0.5, -1.0, 0.2));
  const CameraClone B = make_clone(Vec3(-0.2, 0.1, 0.1), Vec3(1.5, -0.5, 0.0));
  const Vec3 p_f = B.p_C_in_G + B.R_G_C * Vec3(-0.4, 0.3, 5.0);
  const Vec2 uv(0.01, 0.02);
  test::expect_jacobian_near(
      point_anchor_rotation_jacobian(B, p_f),
      [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
        const Vec3 pf = so3::Exp(d) * p_f;
        Vec2 rp = Vec2::Zero();
        point_residual(ErrorForm::kRightInvariant, B, pf, uv, rp);
        return -rp;
      },
      1e-6, "H_anchor");
  (void)A;
}

// Proposition 1: with the landmark seen by n clones, A^T H_x = A^T H'_x where A spans the left null
// space of H_f, H_x is the Jacobian for the additive landmark error and H'_x the one for the
// invariant landmark error anchored at the first clone (paper appendix).
TEST(PointModel, Proposition1ProjectedJacobiansAreEqual) {
  const int n = 6;
  std::vector<CameraClone> clones;
  for (int i = 0; i < n; ++i) {
    clones.push_back(make_clone(Vec3(0.05 * i, -0.1 + 0.03 * i, 0.2 * i), Vec3(0.3 * i, 0.1 * i * i, -0.05 * i)));
  }
  const Vec3 p_f(1.0, 2.0, 6.0);
  Eigen::MatrixXd Hx = Eigen::MatrixXd::Zero(2 * n, 6 * n);
  Eigen::MatrixXd Hx_inv = Eigen::MatrixXd::Zero(2 * n, 6 * n);
  Eigen::MatrixXd Hf(2 * n, 3);
  for (int i = 0; i < n; ++i) {
    Vec2 r;
    Mat<2, 6> Hc;
    Mat<2, 3> Hfi;
    const Vec3 pc = clones[i].R_G_C.transpose() * (p_f - clones[i].p_C_in_G);
    const Vec2 uv = pc.head<2>() / pc.z();
    ASSERT_TRUE(point_residual(ErrorForm::kRightInvariant, clones[i], p_f, uv, r, &Hc, &Hfi));
    Hx.block<2, 6>(2 * i, 6 * i) = Hc;
    Hx_inv.block<2, 6>(2 * i, 6 * i) = Hc;
    Hx_inv.block<2, 3>(2 * i, 0) += point_anchor_rotation_jacobian(clones[i], p_f);
    Hf.block<2, 3>(2 * i, 0) = Hfi;
  }
  // The anchor's own rotation block vanishes: H'_11 = [0, -R^T] (paper appendix).
  EXPECT_LT((Hx_inv.block<2, 3>(0, 0).norm()), 1e-12);
  // The projector onto the left null space of Hf, P = I - Hf (Hf^T Hf)^-1 Hf^T = A A^T for any
  // orthonormal basis A of it (no QR needed: A^T X = 0 exactly when P X = 0).
  const Mat3 G = Hf.transpose() * Hf;
  const Eigen::MatrixXd P = Eigen::MatrixXd::Identity(2 * n, 2 * n) - Hf * G.inverse() * Hf.transpose();
  EXPECT_LT((P * Hf).norm(), 1e-10);
  EXPECT_NEAR(P.trace(), 2 * n - 3, 1e-9);                     // rank 2n - 3: Hf has full column rank
  EXPECT_GT((Hx - Hx_inv).norm(), 1e-3);                       // the Jacobians themselves differ
  EXPECT_LT((P * Hx - P * Hx_inv).norm(), 1e-10 * Hx.norm());  // ... not once projected
}

}  // namespace
}  // namespace plv
