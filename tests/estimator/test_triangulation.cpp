// Point triangulation: accuracy from noisy views, and each degenerate case rejected with its reason.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "plv/estimator/triangulation.hpp"

namespace plv {
namespace {

struct Views {
  std::vector<CameraClone> clones;
  std::vector<TriangulationView> views;
  void make(const Vec3& p_f, const std::vector<Vec3>& centres, double noise, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n(0.0, noise);
    clones.clear();
    for (const Vec3& c : centres) {
      CameraClone cl;
      cl.p_C_in_G = c;
      // Look at the point, with some roll.
      const Vec3 z = (p_f - c).normalized();
      const Vec3 x = z.cross(Vec3(0.1, 1, 0.2)).normalized();
      cl.R_G_C.col(0) = x;
      cl.R_G_C.col(1) = z.cross(x);
      cl.R_G_C.col(2) = z;
      clones.push_back(cl);
    }
    views.clear();
    for (const CameraClone& cl : clones) {
      const Vec3 pc = cl.R_G_C.transpose() * (p_f - cl.p_C_in_G);
      views.push_back(TriangulationView{&cl, pc.head<2>() / pc.z() + Vec2(n(rng), n(rng))});
    }
  }
};

TEST(Triangulation, RecoversThePointFromNoisyViews) {
  const Vec3 p_f(2.0, 1.0, 8.0);
  std::vector<Vec3> centres;
  for (int i = 0; i < 8; ++i) centres.push_back(Vec3(0.15 * i, 0.02 * i * i, 0.05 * i));
  Views v;
  v.make(p_f, centres, 1.0 / 458.0, 1);
  Vec3 p;
  ASSERT_EQ(triangulate_point(v.views.data(), 8, TriangulationOptions{}, p), TriangulationStatus::kOk);
  EXPECT_LT((p - p_f).norm(), 0.3);  // ~1 m baseline at 8 m depth with 1 px noise
  v.make(p_f, centres, 0.0, 1);
  ASSERT_EQ(triangulate_point(v.views.data(), 8, TriangulationOptions{}, p), TriangulationStatus::kOk);
  EXPECT_LT((p - p_f).norm(), 1e-8);
}

TEST(Triangulation, RejectsDegenerateGeometryWithAReason) {
  const Vec3 p_f(0.0, 0.0, 10.0);
  Views v;
  Vec3 p;
  TriangulationOptions opt;
  // One view.
  v.make(p_f, {Vec3::Zero()}, 0.0, 1);
  EXPECT_EQ(triangulate_point(v.views.data(), 1, opt, p), TriangulationStatus::kTooFewViews);
  // No baseline: all views from the same place.
  v.make(p_f, {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()}, 0.0, 1);
  EXPECT_EQ(triangulate_point(v.views.data(), 3, opt, p), TriangulationStatus::kLowParallax);
  // Motion along the ray: zero parallax.
  v.make(p_f, {Vec3(0, 0, 0), Vec3(0, 0, 1), Vec3(0, 0, 2)}, 0.0, 1);
  EXPECT_EQ(triangulate_point(v.views.data(), 3, opt, p), TriangulationStatus::kLowParallax);
  // Inconsistent rays: a wrong observation gives a large residual.
  v.make(p_f, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(3, 0, 0)}, 0.0, 1);
  v.views[3].uv += Vec2(0.05, -0.04);
  EXPECT_EQ(triangulate_point(v.views.data(), 4, opt, p), TriangulationStatus::kLargeResidual);
  // Too far.
  opt.max_depth_m = 5.0;
  v.make(p_f, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)}, 0.0, 1);
  EXPECT_EQ(triangulate_point(v.views.data(), 3, opt, p), TriangulationStatus::kOutOfRange);
  // Behind the cameras: rays that meet behind them.
  opt = TriangulationOptions{};
  v.make(p_f, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)}, 0.0, 1);
  for (auto& c : v.clones) c.R_G_C = c.R_G_C * so3::Exp(Vec3(kPi, 0, 0));  // flip: the point is behind
  for (auto& w : v.views) w.uv = -w.uv;
  EXPECT_EQ(triangulate_point(v.views.data(), 3, opt, p), TriangulationStatus::kBehindCamera);
}

}  // namespace
}  // namespace plv
