// Line geometry, line and VP measurement models: analytic Jacobians against central differences for
// both clone error forms and both line error forms (eq. 31), and Proposition 2.
#include <gtest/gtest.h>

#include "common/jacobian_check.hpp"
#include "common/ref_math.hpp"  // householder_q, compiled once in plv_test_math
#include "plv/estimator/line_model.hpp"
#include "plv/estimator/vp_model.hpp"

namespace plv {
namespace {

CameraClone clone_at(const Vec3& phi, const Vec3& p) {
  CameraClone c;
  c.R_G_C = so3::Exp(phi);
  c.p_C_in_G = p;
  return c;
}

// A line 5 m in front of the first camera.
const Vec3 kA(1.0, -0.5, 5.0), kB(-0.5, 1.2, 6.5);

Vec2 project(const CameraClone& C, const Vec3& x) {
  const Vec3 pc = C.R_G_C.transpose() * (x - C.p_C_in_G);
  return pc.head<2>() / pc.z();
}

TEST(LineGeometry, PluckerOrthonormalRoundTripAndTransform) {
  const PluckerLine L = line_from_points(kA, kB);
  const OrthonormalLine o = to_orthonormal(L);
  EXPECT_NEAR((o.U.transpose() * o.U - Mat3::Identity()).norm(), 0.0, 1e-12);
  const PluckerLine L2 = to_plucker(o);
  const double s = L.d.norm() / L2.d.norm();
  EXPECT_LT((L2.n * s - L.n).norm(), 1e-12);
  EXPECT_LT((L2.d * s - L.d).norm(), 1e-12);
  // Distance from the origin is |n|/|d| = cot(phi)... of the closest point.
  EXPECT_NEAR(line_closest_point(L).norm(), L.n.norm() / L.d.norm(), 1e-12);
  // The camera-frame line equals the line through the camera-frame points.
  const CameraClone C = clone_at(Vec3(0.1, -0.2, 0.3), Vec3(0.4, 0.1, -0.3));
  const PluckerLine Lc = line_to_camera(L, C.R_G_C, C.p_C_in_G);
  const PluckerLine Lp =
      line_from_points(C.R_G_C.transpose() * (kA - C.p_C_in_G), C.R_G_C.transpose() * (kB - C.p_C_in_G));
  EXPECT_LT((Lc.n - Lp.n).norm(), 1e-12);
  EXPECT_LT((Lc.d - Lp.d).norm(), 1e-12);
}

struct Forms {
  ErrorForm clone;
  LineErrorForm line;
};

class LineModelForms : public ::testing::TestWithParam<Forms> {};

TEST_P(LineModelForms, LineJacobiansMatchFiniteDifferences) {
  // Named copies: a lambda may not capture a structured binding before C++20.
  const ErrorForm cf = GetParam().clone;
  const LineErrorForm lf = GetParam().line;
  const CameraClone C = clone_at(Vec3(0.1, -0.2, 0.3), Vec3(0.4, 0.1, -0.3));
  const OrthonormalLine o = to_orthonormal(line_from_points(kA, kB));
  // Endpoints near (not on) the projected line.
  const Vec2 us = project(C, kA) + Vec2(0.002, -0.001), ue = project(C, kB) + Vec2(-0.001, 0.003);
  Vec2 r;
  Mat<2, 6> Hc;
  Mat<2, 4> Hl;
  ASSERT_TRUE(line_residual(cf, lf, C, o, us, ue, r, &Hc, &Hl));
  test::expect_jacobian_near(
      Hc,
      [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
        CameraClone Cp = C;
        retract_rt(cf, d.head<3>(), d.tail<3>(), Cp.R_G_C, Cp.p_C_in_G);
        Vec2 rp = Vec2::Zero();
        line_residual(cf, lf, Cp, o, us, ue, rp);
        return -rp;
      },
      1e-6, "line H_clone");
  test::expect_jacobian_near(
      Hl,
      [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
        Vec2 rp = Vec2::Zero();
        line_residual(cf, lf, C, retract_line(lf, o, Vec4(d)), us, ue, rp);
        return -rp;
      },
      1e-6, "line H_line");
}

TEST_P(LineModelForms, VanishingPointJacobiansMatchFiniteDifferences) {
  // Named copies: a lambda may not capture a structured binding before C++20.
  const ErrorForm cf = GetParam().clone;
  const LineErrorForm lf = GetParam().line;
  const CameraClone C = clone_at(Vec3(0.1, -0.2, 0.3), Vec3(0.4, 0.1, -0.3));
  const OrthonormalLine o = to_orthonormal(line_from_points(kA, kB));
  const Vec2 pv(0.3, -0.8);
  Vec2 r;
  Mat<2, 6> Hc;
  Mat<2, 4> Hl;
  ASSERT_TRUE(vp_residual(lf, C, o, pv, r, &Hc, &Hl));
  test::expect_jacobian_near(
      Hc,
      [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
        CameraClone Cp = C;
        retract_rt(cf, d.head<3>(), d.tail<3>(), Cp.R_G_C, Cp.p_C_in_G);
        Vec2 rp = Vec2::Zero();
        vp_residual(lf, Cp, o, pv, rp);
        return -rp;
      },
      1e-6, "vp H_clone");
  test::expect_jacobian_near(
      Hl,
      [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
        Vec2 rp = Vec2::Zero();
        vp_residual(lf, C, retract_line(lf, o, Vec4(d)), pv, rp);
        return -rp;
      },
      1e-6, "vp H_line");
}

INSTANTIATE_TEST_SUITE_P(AllForms, LineModelForms,
                         ::testing::Values(Forms{ErrorForm::kRightInvariant, LineErrorForm::kGlobal},
                                           Forms{ErrorForm::kRightInvariant, LineErrorForm::kLocal},
                                           Forms{ErrorForm::kStandard, LineErrorForm::kGlobal},
                                           Forms{ErrorForm::kStandard, LineErrorForm::kLocal}));

// Proposition 2: the line measurement model is the same for the globally- and the locally-defined
// line error: H_line differs, but its left null space (and so A^T H_x, A^T r) does not.
TEST(LineModel, Proposition2GlobalAndLocalLineErrorsAreEquivalent) {
  const int n = 6;
  const OrthonormalLine o = to_orthonormal(line_from_points(kA, kB));
  Eigen::MatrixXd Hx(2 * n, 6 * n), Hg(2 * n, 4), Hl(2 * n, 4);
  Hx.setZero();
  for (int i = 0; i < n; ++i) {
    const CameraClone C = clone_at(Vec3(0.02 * i, -0.03 * i, 0.01 * i), Vec3(0.2 * i, 0.05 * i, 0.1 * i));
    const Vec2 us = project(C, kA) + Vec2(0.001 * i, 0.0), ue = project(C, kB);
    Vec2 r;
    Mat<2, 6> Hc;
    Mat<2, 4> H1, H2;
    ASSERT_TRUE(line_residual(ErrorForm::kRightInvariant, LineErrorForm::kGlobal, C, o, us, ue, r, &Hc, &H1));
    ASSERT_TRUE(line_residual(ErrorForm::kRightInvariant, LineErrorForm::kLocal, C, o, us, ue, r, nullptr, &H2));
    Hx.block<2, 6>(2 * i, 6 * i) = Hc;
    Hg.block<2, 4>(2 * i, 0) = H1;
    Hl.block<2, 4>(2 * i, 0) = H2;
  }
  EXPECT_GT((Hg - Hl).norm(), 1e-3);
  // H_local = H_global T for an invertible 4x4 T: the column spaces, hence the left null spaces, agree.
  const Eigen::MatrixXd Ag = test::householder_q(Hg).rightCols(2 * n - 4);
  EXPECT_LT((Ag.transpose() * Hl).norm(), 1e-9 * Hl.norm());
  const Eigen::MatrixXd Al = test::householder_q(Hl).rightCols(2 * n - 4);
  // Same projector => same projected Jacobian up to an orthogonal change of basis of the rows.
  EXPECT_LT((Ag * Ag.transpose() - Al * Al.transpose()).norm(), 1e-9);
  EXPECT_LT(((Ag * Ag.transpose()) * Hx - (Al * Al.transpose()) * Hx).norm(), 1e-9 * Hx.norm());
}

TEST(LineModel, DegenerateImageLineIsRejected) {
  // A line through the camera centre projects to a point.
  const CameraClone C = clone_at(Vec3::Zero(), Vec3::Zero());
  const OrthonormalLine o = to_orthonormal(line_from_points(Vec3(0, 0, 1), Vec3(0, 0, 5)));
  Vec2 r;
  EXPECT_FALSE(line_residual(ErrorForm::kRightInvariant, LineErrorForm::kGlobal, C, o, Vec2(0, 0), Vec2(0.1, 0), r));
}

}  // namespace
}  // namespace plv
