// The LBD-like descriptor: invariance to affine intensity changes and to translation, distinctiveness
// (nearest-neighbour identification among many segments), and the invalid cases.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <vector>

#include "plv/frontend/line_descriptor.hpp"
#include "synthetic_image.hpp"

namespace {

using plv::frontend::compute_line_descriptor;
using plv::frontend::descriptor_distance;
using plv::frontend::LineDescriptor;
using plv::frontend::Segment;

Segment seg(double x0, double y0, double x1, double y1) {
  Segment s;
  s.s = {x0, y0};
  s.e = {x1, y1};
  s.length = (s.e - s.s).norm();
  return s;
}

std::vector<Segment> random_segments(int n, int w, int h, std::uint64_t seed) {
  cv::RNG rng(seed);
  std::vector<Segment> v;
  while (static_cast<int>(v.size()) < n) {
    const double x0 = rng.uniform(30.0, w - 30.0), y0 = rng.uniform(30.0, h - 30.0);
    const double a = rng.uniform(0.0, 2.0 * CV_PI), len = rng.uniform(30.0, 120.0);
    const double x1 = x0 + len * std::cos(a), y1 = y0 + len * std::sin(a);
    if (x1 < 30 || y1 < 30 || x1 > w - 30 || y1 > h - 30) continue;
    v.push_back(seg(x0, y0, x1, y1));
  }
  return v;
}

TEST(LineDescriptor, UnitNormAndAffineIntensityInvariance) {
  const cv::Mat img = plv::frontend::test::textured_image(640, 480, 1);
  cv::Mat dim;
  img.convertTo(dim, CV_8UC1, 0.7, 30.0);
  int described = 0;
  for (const Segment& s : random_segments(30, 640, 480, 2)) {
    LineDescriptor a, b;
    compute_line_descriptor(img, s, &a);
    compute_line_descriptor(dim, s, &b);
    ASSERT_EQ(a.valid, b.valid);
    if (!a.valid) continue;  // inside a flat polygon: no gradient to describe
    ++described;
    double n2 = 0;
    for (float v : a.v) n2 += static_cast<double>(v) * static_cast<double>(v);
    EXPECT_NEAR(n2, 1.0, 1e-5);
    EXPECT_LT(descriptor_distance(a, b), 0.08f) << "segment " << s.s.transpose() << " -> " << s.e.transpose();
  }
  EXPECT_GE(described, 20);
}

TEST(LineDescriptor, IdentifiesSegmentsAfterTranslation) {
  const cv::Mat img = plv::frontend::test::textured_image(640, 480, 3);
  cv::Mat moved;
  const double dx = 4.6, dy = -2.3;
  const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, dx, 0, 1, dy);
  cv::warpAffine(img, moved, M, img.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  const std::vector<Segment> segs = random_segments(60, 640, 480, 4);
  std::vector<LineDescriptor> a(segs.size()), b(segs.size());
  for (std::size_t i = 0; i < segs.size(); ++i) {
    compute_line_descriptor(img, segs[i], &a[i]);
    Segment t = segs[i];
    t.s += Eigen::Vector2d(dx, dy);
    t.e += Eigen::Vector2d(dx, dy);
    compute_line_descriptor(moved, t, &b[i]);
  }
  int correct = 0;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    std::size_t best = 0;
    for (std::size_t j = 1; j < segs.size(); ++j)
      if (descriptor_distance(a[i], b[j]) < descriptor_distance(a[i], b[best])) best = j;
    correct += best == i;
  }
  EXPECT_GE(correct, 57) << "of 60";
  // The same segment reversed describes the other side of it: clearly different.
  LineDescriptor r;
  compute_line_descriptor(img, seg(segs[0].e.x(), segs[0].e.y(), segs[0].s.x(), segs[0].s.y()), &r);
  EXPECT_GT(descriptor_distance(a[0], r), 0.2f);
}

TEST(LineDescriptor, InvalidOutsideTheImageTooShortOrFlat) {
  const cv::Mat img = plv::frontend::test::textured_image(320, 240, 5);
  LineDescriptor d;
  compute_line_descriptor(img, seg(-50, -50, -10, -10), &d);
  EXPECT_FALSE(d.valid);
  compute_line_descriptor(img, seg(100, 100, 101, 100), &d);
  EXPECT_FALSE(d.valid);
  const cv::Mat flat(240, 320, CV_8UC1, cv::Scalar(90));
  compute_line_descriptor(flat, seg(100, 100, 160, 120), &d);
  EXPECT_FALSE(d.valid);
  LineDescriptor ok;
  compute_line_descriptor(img, seg(100, 100, 160, 120), &ok);
  ASSERT_TRUE(ok.valid);
  EXPECT_EQ(descriptor_distance(ok, d), 2.0f);
  EXPECT_EQ(descriptor_distance(ok, ok), 0.0f);
}

}  // namespace
