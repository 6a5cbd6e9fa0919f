// FramePacket -> estimator observations: coordinates, VP image and sigma, and the cases without a VP.
#include <gtest/gtest.h>

#include "plv/frontend/estimator_adapter.hpp"

namespace {

using namespace plv::frontend;

TEST(EstimatorAdapter, PointsAndLinesWithVps) {
  static FramePacket p;
  p.clear(123);
  p.num_points = 2;
  p.points[0].track_id = 7;
  p.points[0].uv = {0.1, -0.2};
  p.points[1].track_id = 9;
  p.points[1].uv = {-0.3, 0.4};
  p.num_vps = 2;
  p.vps[0].dir_C = Eigen::Vector3d(0.1, 0.2, 1.0).normalized();
  p.vps[0].sigma_rad = 0.01;
  p.vps[1].dir_C = Eigen::Vector3d(1.0, 0.0, 0.0);  // parallel to the image plane
  p.vps[1].sigma_rad = 0.01;
  p.num_lines = 3;
  for (int i = 0; i < 3; ++i) {
    p.lines[i].track_id = 100 + static_cast<std::uint64_t>(i);
    p.lines[i].uv_s = {0.0, 0.1 * i};
    p.lines[i].uv_e = {0.2, 0.1 * i + 0.05};
  }
  p.lines[0].vp = 0;
  p.lines[1].vp = 1;
  p.lines[2].vp = -1;

  plv::PointObservation po[4];
  ASSERT_EQ(to_point_observations(p, po, 4), 2);
  EXPECT_EQ(po[1].track_id, 9u);
  EXPECT_EQ(po[1].uv, Eigen::Vector2d(-0.3, 0.4));
  EXPECT_EQ(to_point_observations(p, po, 1), 1);  // capacity respected

  plv::LineObservation lo[3];
  ASSERT_EQ(to_line_observations(p, lo, 3), 3);
  EXPECT_EQ(lo[0].track_id, 100u);
  ASSERT_TRUE(lo[0].has_vp);
  EXPECT_NEAR(lo[0].vp_uv.x(), 0.1, 1e-12);
  EXPECT_NEAR(lo[0].vp_uv.y(), 0.2, 1e-12);
  EXPECT_NEAR(lo[0].vp_sigma, 0.01 * (1.0 + 0.05), 1e-12);
  EXPECT_FALSE(lo[1].has_vp);  // no finite image of the VP
  EXPECT_FALSE(lo[2].has_vp);
  for (const auto& o : lo) EXPECT_TRUE(plv::is_valid(o));
  EXPECT_EQ(lo[2].uv_e, p.lines[2].uv_e);
}

TEST(EstimatorAdapter, FarVpIsDropped) {
  static FramePacket p;
  p.clear(0);
  p.num_vps = 1;
  p.vps[0].dir_C = Eigen::Vector3d(30.0, 0.0, 1.0).normalized();
  p.num_lines = 1;
  p.lines[0].uv_s = {0, 0};
  p.lines[0].uv_e = {0.1, 0};
  p.lines[0].vp = 0;
  plv::LineObservation lo[1];
  to_line_observations(p, lo, 1);
  EXPECT_FALSE(lo[0].has_vp);
  to_line_observations(p, lo, 1, 50.0);
  EXPECT_TRUE(lo[0].has_vp);
  EXPECT_NEAR(lo[0].vp_uv.x(), 30.0, 1e-9);
}

}  // namespace
