// Line matching: correct matches under a small shift, and each gate (angle, endpoint distance,
// descriptor distance, ratio / ambiguity) rejecting what it should.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <opencv2/imgproc.hpp>
#include <vector>

#include "plv/frontend/line_matcher.hpp"
#include "synthetic_image.hpp"

namespace {

using namespace plv::frontend;

struct Scene {
  cv::Mat img0, img1;
  std::vector<Segment> s0, s1;
  std::vector<LineDescriptor> d0, d1;
};

Segment make(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  Segment s;
  s.s = a;
  s.e = b;
  s.length = (b - a).norm();
  return s;
}

Scene scene(double dx, double dy) {
  Scene sc;
  sc.img0 = test::textured_image(640, 480, 11);
  const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, dx, 0, 1, dy);
  cv::warpAffine(sc.img0, sc.img1, M, sc.img0.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  // A grid of segments in various directions.
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 5; ++j) {
      const Eigen::Vector2d c(70.0 + 95.0 * i, 60.0 + 85.0 * j);
      const double a = 0.37 * (i * 5 + j);
      const Eigen::Vector2d d(std::cos(a), std::sin(a));
      sc.s0.push_back(make(c - 30 * d, c + 30 * d));
      sc.s1.push_back(make(c - 30 * d + Eigen::Vector2d(dx, dy), c + 30 * d + Eigen::Vector2d(dx, dy)));
    }
  }
  sc.d0.resize(sc.s0.size());
  sc.d1.resize(sc.s1.size());
  for (std::size_t i = 0; i < sc.s0.size(); ++i) {
    compute_line_descriptor(sc.img0, sc.s0[i], &sc.d0[i]);
    compute_line_descriptor(sc.img1, sc.s1[i], &sc.d1[i]);
  }
  return sc;
}

int run(const Scene& sc, const LineMatcherConfig& cfg, std::vector<int>* m) {
  m->assign(sc.s1.size(), -2);
  return match_lines(sc.s0.data(), sc.d0.data(), static_cast<int>(sc.s0.size()), sc.s1.data(), sc.d1.data(),
                     static_cast<int>(sc.s1.size()), cfg, m->data());
}

TEST(LineMatcher, MatchesShiftedSegments) {
  const Scene sc = scene(3.5, -2.0);
  std::vector<int> m;
  const int n = run(sc, LineMatcherConfig{}, &m);
  int valid = 0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (!sc.d0[i].valid || !sc.d1[i].valid) {
      EXPECT_EQ(m[i], -1) << "a segment without a descriptor cannot match";
      continue;
    }
    ++valid;
    EXPECT_EQ(m[i], static_cast<int>(i));
  }
  EXPECT_EQ(n, valid);
  EXPECT_GE(valid, 25);
}

TEST(LineMatcher, AngleGate) {
  Scene sc = scene(0.0, 0.0);
  // Rotate current segment 0 by 15 degrees about its midpoint (beyond the 8 degree gate).
  const Eigen::Vector2d c = 0.5 * (sc.s1[0].s + sc.s1[0].e);
  const Eigen::Rotation2Dd R(15.0 * CV_PI / 180.0);
  sc.s1[0] = make(c + R * (sc.s1[0].s - c), c + R * (sc.s1[0].e - c));
  compute_line_descriptor(sc.img1, sc.s1[0], &sc.d1[0]);
  std::vector<int> m;
  run(sc, LineMatcherConfig{}, &m);
  EXPECT_EQ(m[0], -1);
  EXPECT_EQ(m[1], 1);
  // Reversed direction is 180 degrees off: no match either.
  sc.s1[2] = make(sc.s1[2].e, sc.s1[2].s);
  compute_line_descriptor(sc.img1, sc.s1[2], &sc.d1[2]);
  run(sc, LineMatcherConfig{}, &m);
  EXPECT_EQ(m[2], -1);
}

TEST(LineMatcher, EndpointDistanceGate) {
  Scene sc = scene(0.0, 0.0);
  const Eigen::Vector2d d = (sc.s1[3].e - sc.s1[3].s).normalized();
  const Eigen::Vector2d nrm(-d.y(), d.x());
  LineMatcherConfig cfg;
  // Moved across the line by more than max_perp_px (same descriptor kept, so only the gate decides).
  sc.s1[3] = make(sc.s1[3].s + (cfg.max_perp_px + 5) * nrm, sc.s1[3].e + (cfg.max_perp_px + 5) * nrm);
  std::vector<int> m;
  run(sc, cfg, &m);
  EXPECT_EQ(m[3], -1);
  // Moved along the line so that it no longer overlaps.
  sc = scene(0.0, 0.0);
  sc.s1[4] = make(sc.s1[4].s + 70 * (sc.s1[4].e - sc.s1[4].s).normalized(),
                  sc.s1[4].e + 70 * (sc.s1[4].e - sc.s1[4].s).normalized());
  run(sc, cfg, &m);
  EXPECT_EQ(m[4], -1);
}

TEST(LineMatcher, DescriptorAndAmbiguityGates) {
  Scene sc = scene(1.5, 0.7);
  // Segment 5 on a different pattern (a strong step edge across it): the geometry agrees, the
  // appearance does not.
  cv::Mat other(480, 640, CV_8UC1, cv::Scalar(40));
  const Eigen::Vector2d mid = 0.5 * (sc.s1[5].s + sc.s1[5].e);
  const Eigen::Vector2d dir = (sc.s1[5].e - sc.s1[5].s).normalized();
  for (int y = 0; y < other.rows; ++y)
    for (int x = 0; x < other.cols; ++x)
      if ((Eigen::Vector2d(x, y) - mid).dot(dir) > 0) other.at<unsigned char>(y, x) = 220;
  compute_line_descriptor(other, sc.s1[5], &sc.d1[5]);
  const LineMatcherConfig cfg;
  ASSERT_GT(descriptor_distance(sc.d0[5], sc.d1[5]), cfg.max_descriptor_distance) << "test premise";
  // Two previous copies of segment 6: ambiguous, rejected by the ratio test.
  sc.s0.push_back(sc.s0[6]);
  sc.d0.push_back(sc.d0[6]);
  std::vector<int> m;
  run(sc, cfg, &m);
  EXPECT_EQ(m[5], -1);
  EXPECT_EQ(m[6], -1);
  EXPECT_EQ(m[7], 7);
}

}  // namespace
