#include <gtest/gtest.h>

#include "common/jacobian_check.hpp"
#include "plv/estimator/so3.hpp"

namespace plv {
namespace {

TEST(So3, ExpLogRoundTrip) {
  for (const Vec3& phi : {Vec3(0.1, -0.2, 0.3), Vec3(1e-9, 0, 0), Vec3(0, 3.0, 0.1), Vec3(0, 0, 3.1415)}) {
    const Mat3 R = so3::Exp(phi);
    EXPECT_NEAR((R * R.transpose() - Mat3::Identity()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_NEAR((so3::Exp(so3::Log(R)) - R).norm(), 0.0, 1e-9) << phi.transpose();
  }
}

TEST(So3, LeftJacobianDefinition) {
  // Exp(phi + d) ~ Exp(J_l(phi) d) Exp(phi)
  for (const Vec3& phi : {Vec3(0.3, -0.5, 0.8), Vec3(1e-7, 2e-7, 0), Vec3(2.0, 0.1, -1.0)}) {
    const Mat3 R0 = so3::Exp(phi);
    test::expect_jacobian_near(
        so3::Jl(phi),
        [&](const Eigen::VectorXd& d) -> Eigen::VectorXd { return so3::Log(so3::Exp(phi + Vec3(d)) * R0.transpose()); },
        1e-7, "J_l");
    EXPECT_NEAR((so3::Jl(phi) * so3::Jl_inv(phi) - Mat3::Identity()).norm(), 0.0, 1e-10);
  }
}

TEST(So3, Gamma2IsDoubleIntegralOfExp) {
  const Vec3 phi(0.4, -0.7, 1.1);
  // Midpoint rule in both variables, fine grid.
  Mat3 acc = Mat3::Zero();
  const int n = 400;
  for (int i = 0; i < n; ++i) {
    const double s = (i + 0.5) / n;
    // inner integral int_0^s Exp(u phi) du = s J_l(s phi)
    acc += s * so3::Jl(s * phi) / n;
  }
  EXPECT_NEAR((acc - so3::Gamma2(phi)).norm(), 0.0, 1e-5);
  EXPECT_NEAR((so3::Gamma2(Vec3(1e-5, 0, 0)) - 0.5 * Mat3::Identity()).norm(), 0.0, 1e-5);
}

}  // namespace
}  // namespace plv
