// Line landmarks, segment clipping and the line / VP observations of the simulator (issue 3).
#include <gtest/gtest.h>

#include <cmath>

#include "plv/sim/scenario.hpp"

namespace plv::sim {
namespace {

TEST(SimLines, LandmarksLieOnTheSquareWallWithManhattanDirections) {
  const LineLandmarkConfig cfg;
  const auto lines = make_line_landmarks(cfg, 3);
  ASSERT_EQ(lines.size(), 140u);
  int per_axis[4] = {0, 0, 0, 0};
  for (const LineLandmark& l : lines) {
    for (const Vec3& p : {l.a_in_G, l.b_in_G}) {
      const double m = std::max(std::abs(p.x()), std::abs(p.y()));
      EXPECT_NEAR(m, 7.0, 1e-9) << "on the square of side 14 m";
      EXPECT_GE(p.z(), cfg.z_min_m - 1e-9);
      EXPECT_LE(p.z(), cfg.z_max_m + 1e-9);
    }
    const Vec3 d = (l.b_in_G - l.a_in_G).normalized();
    // Both endpoints on the same side.
    EXPECT_TRUE(std::abs(l.a_in_G.x() - l.b_in_G.x()) < 1e-9 || std::abs(l.a_in_G.y() - l.b_in_G.y()) < 1e-9);
    if (l.manhattan_axis >= 0) {
      EXPECT_NEAR(std::abs(d(l.manhattan_axis)), 1.0, 1e-12);
    } else {
      EXPECT_LT(std::abs(d.z()), 0.99);
      EXPECT_GT(std::abs(d.z()), 0.3);
    }
    EXPECT_GE((l.b_in_G - l.a_in_G).norm(), cfg.min_length_m - 1e-12);
    EXPECT_LE((l.b_in_G - l.a_in_G).norm(), cfg.max_length_m + 1e-12);
    ++per_axis[l.manhattan_axis + 1];
  }
  EXPECT_EQ(per_axis[0], 20) << "every 7th of 35 per side is oblique";
  EXPECT_GT(per_axis[3], 50) << "vertical";
  EXPECT_GT(per_axis[1] + per_axis[2], 50) << "horizontal";
  const auto again = make_line_landmarks(cfg, 3);
  const auto other = make_line_landmarks(cfg, 4);
  EXPECT_EQ(again.front().a_in_G, lines.front().a_in_G);
  EXPECT_NE(other.front().a_in_G, lines.front().a_in_G);
}

struct Cam {
  CameraConfig cam;
  Mat3 R_G_C = Mat3::Identity();  // looking along +z of G
  Vec3 p_C_in_G = Vec3::Zero();
  Vec2 pixel(const Vec2& uv) const { return Vec2(cam.fx * uv.x() + cam.cx, cam.fy * uv.y() + cam.cy); }
};

TEST(SimLines, SegmentsAreClippedToTheImageAndTheNearPlane) {
  const Cam c;
  // Fully inside: unchanged.
  auto s = project_segment_if_visible(c.cam, c.R_G_C, c.p_C_in_G, Vec3(-0.5, 0.1, 5), Vec3(0.5, 0.2, 5), 10.0);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->uv_s.x(), -0.1, 1e-12);
  EXPECT_NEAR(s->uv_e.y(), 0.04, 1e-12);
  // Across the right border: the end is on the border and on the projected line.
  s = project_segment_if_visible(c.cam, c.R_G_C, c.p_C_in_G, Vec3(0.0, 0.5, 5), Vec3(20.0, 0.5, 5), 10.0);
  ASSERT_TRUE(s);
  EXPECT_NEAR(c.pixel(s->uv_e).x(), c.cam.width - 1, 1e-9);
  EXPECT_NEAR(s->uv_e.y(), 0.1, 1e-12);
  // From behind the camera to the front: clipped at the near plane (depth 0.2 m, inside the image).
  s = project_segment_if_visible(c.cam, c.R_G_C, c.p_C_in_G, Vec3(0.1, 0.1, -3), Vec3(0.1, 0.1, 6), 10.0);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->uv_s.x(), 0.1 / c.cam.min_depth_m, 1e-9);
  EXPECT_NEAR(s->uv_e.x(), 0.1 / 6, 1e-12);
  // Behind, outside the image, beyond the range, or too short: nothing.
  EXPECT_FALSE(project_segment_if_visible(c.cam, c.R_G_C, c.p_C_in_G, Vec3(0, 0, -1), Vec3(1, 0, -2), 1.0));
  EXPECT_FALSE(project_segment_if_visible(c.cam, c.R_G_C, c.p_C_in_G, Vec3(30, 0, 5), Vec3(30, 1, 5), 1.0));
  EXPECT_FALSE(project_segment_if_visible(c.cam, c.R_G_C, c.p_C_in_G, Vec3(0, 0, 25), Vec3(1, 0, 25), 1.0));
  EXPECT_FALSE(project_segment_if_visible(c.cam, c.R_G_C, c.p_C_in_G, Vec3(0, 0, 5), Vec3(0.05, 0, 5), 10.0));
  // Across the range sphere: the far end is cut at 20 m.
  s = project_segment_if_visible(c.cam, c.R_G_C, c.p_C_in_G, Vec3(0, 0.1, 10), Vec3(0, 0.1, 30), 1.0);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->uv_e.y(), 0.1 / std::sqrt(400.0 - 0.01), 1e-9);
}

TEST(SimLines, VanishingPointsAreTheImagesOfTheManhattanAxes) {
  SimConfig cfg;
  const Mat3 R_G_C = so3::Exp(Vec3(0.3, -0.4, 0.2));
  const Vec3 p_C_in_G(0.5, -0.2, 1.0);
  LineLandmark l;
  l.manhattan_axis = 0;
  const Vec3 d_G = Vec3::UnitX();
  const Vec3 mid = p_C_in_G + R_G_C * Vec3(0.2, 0.1, 4.0);
  l.a_in_G = mid - 0.5 * d_G;
  l.b_in_G = mid + 0.5 * d_G;
  const auto o = observe_line(cfg, R_G_C, p_C_in_G, l, 9);
  ASSERT_TRUE(o);
  EXPECT_EQ(o->track_id, 9u);
  const Vec3 d_C = R_G_C.transpose() * d_G;
  ASSERT_TRUE(o->has_vp);
  EXPECT_NEAR((o->vp_uv - d_C.head<2>() / d_C.z()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(o->vp_sigma, cfg.vp_sigma_rad * (1.0 + o->vp_uv.squaredNorm()), 1e-15);
  // The VP is collinear with the segment's image (the image of the line passes through its VP).
  const Vec3 ls = Vec3(o->uv_s.x(), o->uv_s.y(), 1.0).cross(Vec3(o->uv_e.x(), o->uv_e.y(), 1.0));
  EXPECT_NEAR(ls.dot(Vec3(o->vp_uv.x(), o->vp_uv.y(), 1.0)) / ls.head<2>().norm(), 0.0, 1e-9);
  l.manhattan_axis = -1;
  EXPECT_FALSE(observe_line(cfg, R_G_C, p_C_in_G, l, 9)->has_vp) << "oblique lines have no VP";
}

TEST(SimLines, RunsObserveLinesWithTheStatedNoise) {
  SimConfig cfg;
  cfg.trajectory.loops = 1;
  const SimDataset d = simulate_run(cfg, 1, 0);
  SimConfig clean = cfg;
  clean.pixel_noise = false;
  const SimDataset t = simulate_run(clean, 1, 0);
  ASSERT_EQ(d.line_observations.size(), t.line_observations.size());
  const double n_obs = static_cast<double>(d.line_observations.size());
  const double per_frame = n_obs / static_cast<double>(d.frames.size());
  EXPECT_GT(per_frame, 20.0);
  double sq_line = 0.0, sq_vp = 0.0;
  int n_vp = 0;
  for (std::size_t i = 0; i < d.line_observations.size(); ++i) {
    const LineObservation& a = d.line_observations[i];
    const LineObservation& b = t.line_observations[i];
    ASSERT_EQ(a.track_id, b.track_id);
    // Distance of the noisy endpoints from the true segment's line: N(0, sigma^2) each.
    Vec3 l = Vec3(b.uv_s.x(), b.uv_s.y(), 1).cross(Vec3(b.uv_e.x(), b.uv_e.y(), 1));
    l /= l.head<2>().norm();
    for (const Vec2& p : {a.uv_s, a.uv_e}) sq_line += std::pow(l.dot(Vec3(p.x(), p.y(), 1)), 2);
    ASSERT_EQ(a.has_vp, b.has_vp);
    if (a.has_vp) {
      sq_vp += ((a.vp_uv - b.vp_uv) / a.vp_sigma).squaredNorm();
      ++n_vp;
    }
  }
  const double sigma = cfg.camera.sigma_norm();
  EXPECT_NEAR(std::sqrt(sq_line / (2.0 * n_obs)) / sigma, 1.0, 0.03);
  ASSERT_GT(n_vp, 1000);
  EXPECT_NEAR(sq_vp / (2.0 * n_vp), 1.0, 0.05) << "VP noise has the sigma given with it";
}

}  // namespace
}  // namespace plv::sim
