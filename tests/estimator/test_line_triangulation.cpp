// Line triangulation and refinement: accuracy, the VP term's help, and each degenerate case.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "plv/estimator/line_triangulation.hpp"

namespace plv {
namespace {

struct Scene {
  std::vector<CameraClone> clones;
  std::vector<LineView> views;
  void make(const Vec3& a, const Vec3& b, const std::vector<Vec3>& centres, double noise, unsigned seed,
            bool with_vp = false, double vp_noise = 0.0) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> nd(0.0, 1.0);
    clones.clear();
    for (const Vec3& c : centres) {
      CameraClone cl;
      cl.p_C_in_G = c;
      cl.R_G_C = so3::Exp(Vec3(0.02 * c.x(), -0.03 * c.y(), 0.01));
      clones.push_back(cl);
    }
    views.clear();
    const Vec3 dir = (b - a).normalized();
    for (const CameraClone& cl : clones) {
      auto proj = [&](const Vec3& x) {
        const Vec3 pc = cl.R_G_C.transpose() * (x - cl.p_C_in_G);
        return Vec2(pc.head<2>() / pc.z());
      };
      LineView v;
      v.clone = &cl;
      v.uv_s = proj(a) + noise * Vec2(nd(rng), nd(rng));
      v.uv_e = proj(b) + noise * Vec2(nd(rng), nd(rng));
      if (with_vp) {
        Vec3 dc = cl.R_G_C.transpose() * dir;
        if (dc.z() < 0) dc = -dc;
        v.has_vp = true;
        v.vp = dc.head<2>() / dc.z() + vp_noise * Vec2(nd(rng), nd(rng));
      }
      views.push_back(v);
    }
  }
};

double direction_error(const OrthonormalLine& o, const Vec3& a, const Vec3& b) {
  const Vec3 d = to_plucker(o).d.normalized();
  return std::acos(std::min(1.0, std::abs(d.dot((b - a).normalized()))));
}

double distance_to_line(const OrthonormalLine& o, const Vec3& x) {
  const PluckerLine L = to_plucker(o);
  return (x.cross(L.d) - L.n).norm() / L.d.norm();
}

std::vector<Vec3> sideways(int n) {
  std::vector<Vec3> c;
  for (int i = 0; i < n; ++i) c.push_back(Vec3(0.2 * i, 0.05 * i, 0.02 * i));
  return c;
}

const Vec3 kA(-1.0, -0.6, 6.0), kB(0.2, 1.5, 6.5);

TEST(LineTriangulation, RecoversTheLine) {
  Scene s;
  s.make(kA, kB, sideways(6), 0.0, 1);
  OrthonormalLine o;
  ASSERT_EQ(triangulate_line(s.views.data(), 6, LineTriangulationOptions{}, o), LineTriangulationStatus::kOk);
  EXPECT_LT(distance_to_line(o, kA), 1e-8);
  EXPECT_LT(distance_to_line(o, kB), 1e-8);
  s.make(kA, kB, sideways(6), 1.0 / 458.0, 2);
  ASSERT_EQ(triangulate_line(s.views.data(), 6, LineTriangulationOptions{}, o), LineTriangulationStatus::kOk);
  EXPECT_LT(distance_to_line(o, kA), 0.15);
  EXPECT_LT(direction_error(o, kA, kB), 0.15);  // 1 m baseline, 6 m away: depth of the direction is weak
}

TEST(LineTriangulation, VanishingPointsImproveTheDirection) {
  // Over 20 noisy trials, the refined direction with accurate VPs (eq. 24) beats lines alone (eq. 23).
  // A refinement may end in a rejected (reported) state; most trials must succeed both ways, and the
  // comparison is over those.
  double err_lines = 0.0, err_vp = 0.0;
  int both_ok = 0;
  for (unsigned t = 0; t < 20; ++t) {
    Scene s;
    s.make(kA, kB, sideways(5), 2.0 / 458.0, 10 + t, true, 0.2 / 458.0);
    LineTriangulationOptions opt;
    opt.max_rms_residual = 1.0;
    std::vector<LineView> no_vp = s.views;
    for (auto& v : no_vp) v.has_vp = false;
    OrthonormalLine o1, o2;
    const bool ok1 = triangulate_line(no_vp.data(), 5, opt, o1) == LineTriangulationStatus::kOk;
    for (auto& v : s.views) v.vp_weight = 100.0;  // (sigma_line / sigma_vp)^2 = (2 / 0.2)^2
    const bool ok2 = triangulate_line(s.views.data(), 5, opt, o2) == LineTriangulationStatus::kOk;
    if (!ok1 || !ok2) continue;
    ++both_ok;
    err_lines += direction_error(o1, kA, kB);
    err_vp += direction_error(o2, kA, kB);
  }
  EXPECT_GE(both_ok, 16);
  EXPECT_LT(err_vp, 0.5 * err_lines);
}

TEST(LineTriangulation, RejectsDegenerateCasesWithAReason) {
  Scene s;
  OrthonormalLine o;
  const LineTriangulationOptions opt;
  s.make(kA, kB, sideways(1), 0.0, 1);
  EXPECT_EQ(triangulate_line(s.views.data(), 1, opt, o), LineTriangulationStatus::kTooFewViews);
  // No baseline.
  s.make(kA, kB, {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()}, 0.0, 1);
  EXPECT_EQ(triangulate_line(s.views.data(), 3, opt, o), LineTriangulationStatus::kSmallParallax);
  // Motion along the line's direction: every plane contains the line and the motion.
  const Vec3 dir = (kB - kA).normalized();
  s.make(kA, kB, {Vec3::Zero(), 0.3 * dir, 0.6 * dir, 0.9 * dir}, 0.0, 1);
  EXPECT_EQ(triangulate_line(s.views.data(), 4, opt, o), LineTriangulationStatus::kSmallParallax);
  // A line through a camera centre.
  s.make(Vec3(0.4, 0.05, 0.02) + Vec3(0.1, 0.1, 3.0), Vec3(0.4, 0.05, 0.02) + Vec3(0.2, 0.2, 6.0), sideways(3), 0.0, 1);
  s.views[2].uv_s += Vec2(1e-3, 0);  // the centre's own view is a point; give it a tiny extent
  EXPECT_EQ(triangulate_line_linear(s.views.data(), 3, opt, *std::make_unique<PluckerLine>()),
            LineTriangulationStatus::kThroughCameraCentre);
}

}  // namespace
}  // namespace plv
