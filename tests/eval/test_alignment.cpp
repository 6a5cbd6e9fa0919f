// Alignment against known transforms: SE3 recovers any rigid transform, 4-DoF recovers yaw and
// translation and cannot absorb roll/pitch; degenerate inputs are refused.
#include <gtest/gtest.h>

#include <random>

#include "plv/estimator/so3.hpp"
#include "plv/eval/alignment.hpp"

namespace plv::eval {
namespace {

std::vector<Vec3> random_points(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i) {
    const double x = u(rng), y = u(rng), z = 0.3 * u(rng);
    p.emplace_back(x, y, z);
  }
  return p;
}

std::vector<Vec3> transformed(const std::vector<Vec3>& p, const Mat3& R, const Vec3& t) {
  std::vector<Vec3> q;
  for (const Vec3& x : p) q.push_back(R * x + t);
  return q;
}

TEST(Alignment, Se3RecoversAKnownRigidTransform) {
  const auto est = random_points(50, 1);
  for (unsigned k = 0; k < 10; ++k) {
    std::mt19937_64 rng(100 + k);
    std::normal_distribution<double> n(0.0, 1.0);
    const Vec3 w(n(rng), n(rng), n(rng));
    const Mat3 R = so3::Exp(w);
    const Vec3 t(10 * n(rng), 10 * n(rng), n(rng));
    const Alignment a = align_se3(est, transformed(est, R, t));
    ASSERT_TRUE(a.ok);
    EXPECT_LT((a.R - R).norm(), 1e-9);
    EXPECT_LT((a.t - t).norm(), 1e-8);
    EXPECT_NEAR(a.R.determinant(), 1.0, 1e-12) << "a rotation, never a reflection";
  }
}

TEST(Alignment, Se3WithNoiseIsTheLeastSquaresFit) {
  const auto est = random_points(400, 2);
  const Mat3 R = so3::Exp(Vec3(0.1, -0.2, 1.3));
  const Vec3 t(1, 2, 3);
  auto gt = transformed(est, R, t);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 0.01);
  for (Vec3& g : gt) g += Vec3(n(rng), n(rng), n(rng));
  const Alignment a = align_se3(est, gt);
  ASSERT_TRUE(a.ok);
  EXPECT_LT(so3::Log(a.R * R.transpose()).norm(), 2e-3);
  EXPECT_LT((a.t - t).norm(), 5e-3);
  // A perturbed alignment fits worse: the optimum is a minimum.
  const auto cost = [&](const Mat3& Rx, const Vec3& tx) {
    double c = 0;
    for (std::size_t i = 0; i < est.size(); ++i) c += (gt[i] - (Rx * est[i] + tx)).squaredNorm();
    return c;
  };
  const double c0 = cost(a.R, a.t);
  EXPECT_LT(c0, cost(so3::Exp(Vec3(1e-3, 0, 0)) * a.R, a.t));
  EXPECT_LT(c0, cost(a.R, a.t + Vec3(0, 0, 1e-3)));
}

TEST(Alignment, PositionYawRecoversYawAndTranslationOnly) {
  const auto est = random_points(60, 4);
  const Mat3 Rz = so3::Exp(Vec3(0, 0, 2.5));
  const Vec3 t(-3, 4, 0.5);
  const Alignment a = align_position_yaw(est, transformed(est, Rz, t));
  ASSERT_TRUE(a.ok);
  EXPECT_LT((a.R - Rz).norm(), 1e-9);
  EXPECT_LT((a.t - t).norm(), 1e-8);
  // With a roll in the transform, 4-DoF cannot fit exactly, SE3 can.
  const Mat3 R = so3::Exp(Vec3(0.2, 0, 0)) * Rz;
  const auto gt = transformed(est, R, t);
  const Alignment b = align_position_yaw(est, gt);
  ASSERT_TRUE(b.ok);
  EXPECT_NEAR(b.R(2, 2), 1.0, 1e-12) << "a rotation about z only";
  double res = 0;
  for (std::size_t i = 0; i < est.size(); ++i) res += (gt[i] - (b.R * est[i] + b.t)).squaredNorm();
  EXPECT_GT(res, 1e-2);
  EXPECT_TRUE(align_se3(est, gt).ok);
}

TEST(Alignment, DegenerateInputIsRefused) {
  EXPECT_FALSE(align_se3({}, {}).ok);
  EXPECT_FALSE(align_se3({Vec3(0, 0, 0), Vec3(1, 0, 0)}, {Vec3(0, 0, 0), Vec3(1, 0, 0)}).ok);
  const std::vector<Vec3> line = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(3, 0, 0)};
  EXPECT_FALSE(align_se3(line, line).ok) << "collinear: rotation about the line is free";
  EXPECT_FALSE(align_position_yaw({Vec3(1, 1, 1)}, {Vec3(1, 1, 1)}).ok);
  EXPECT_FALSE(align_se3(random_points(5, 1), random_points(4, 1)).ok) << "size mismatch";
}

}  // namespace
}  // namespace plv::eval
