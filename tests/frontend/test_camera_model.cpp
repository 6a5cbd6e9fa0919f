// Camera models: distortion against OpenCV's own implementations (cv::projectPoints for
// radial-tangential, cv::fisheye for equidistant) and the iterative inversion round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <opencv2/calib3d.hpp>
#include <vector>

#include "plv/camera/camera_model.hpp"
#include "plv/camera/euroc_cam0.hpp"
#include "plv/frontend/undistort.hpp"

namespace {

using plv::CameraModel;
using plv::Distortion;
using plv::euroc_cam0;  // the renderer's camera (intrinsics and distortion of EuRoC cam0)

// TUM-VI-like fisheye (Kalibr equidistant), 512x512.
CameraModel fisheye_cam() {
  CameraModel c;
  c.width = 512;
  c.height = 512;
  c.fx = 190.978;
  c.fy = 190.973;
  c.cx = 254.932;
  c.cy = 256.897;
  c.distortion = Distortion::kEquidistant;
  c.coeffs = {0.0034823894, 0.0007150348, -0.0020532361, 0.0002029367};
  return c;
}

std::vector<Eigen::Vector2d> grid(double lim, int n) {
  std::vector<Eigen::Vector2d> g;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) g.emplace_back(-lim + 2 * lim * i / (n - 1), -lim + 2 * lim * j / (n - 1));
  return g;
}

TEST(CameraModel, RadTanMatchesOpenCvProjectPoints) {
  const CameraModel c = euroc_cam0();
  std::vector<cv::Point3d> obj;
  for (const auto& x : grid(0.8, 15)) obj.emplace_back(x.x(), x.y(), 1.0);
  const cv::Matx33d K(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  const cv::Vec4d D(c.coeffs[0], c.coeffs[1], c.coeffs[2], c.coeffs[3]);
  std::vector<cv::Point2d> px;
  cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, px);
  for (std::size_t i = 0; i < obj.size(); ++i) {
    const Eigen::Vector2d p = c.pixel_from_normalised(Eigen::Vector2d(obj[i].x, obj[i].y));
    EXPECT_NEAR(p.x(), px[i].x, 1e-9);
    EXPECT_NEAR(p.y(), px[i].y, 1e-9);
  }
}

TEST(CameraModel, EquidistantMatchesOpenCvFisheye) {
  const CameraModel c = fisheye_cam();
  std::vector<cv::Point3d> obj;
  for (const auto& x : grid(2.5, 15)) obj.emplace_back(x.x(), x.y(), 1.0);  // up to ~74 degrees off axis
  const cv::Matx33d K(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  const cv::Vec4d D(c.coeffs[0], c.coeffs[1], c.coeffs[2], c.coeffs[3]);
  std::vector<cv::Point2d> px;
  cv::fisheye::projectPoints(obj, px, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D);
  for (std::size_t i = 0; i < obj.size(); ++i) {
    const Eigen::Vector2d p = c.pixel_from_normalised(Eigen::Vector2d(obj[i].x, obj[i].y));
    EXPECT_NEAR(p.x(), px[i].x, 1e-6);
    EXPECT_NEAR(p.y(), px[i].y, 1e-6);
  }
}

// Every pixel of the image (on a grid) inverts and projects back to itself; for the fisheye, every
// pixel within max_theta of the axis (normalised coordinates exist only below 90 degrees).
void expect_round_trip(const CameraModel& c, double max_theta = 10.0) {
  int n = 0;
  for (int y = 0; y < c.height; y += 12) {
    for (int x = 0; x < c.width; x += 12) {
      const Eigen::Vector2d px(x, y);
      if (Eigen::Vector2d((x - c.cx) / c.fx, (y - c.cy) / c.fy).norm() > max_theta) continue;
      Eigen::Vector2d xn;
      ASSERT_TRUE(c.normalised_from_pixel(px, &xn)) << "pixel " << x << "," << y;
      EXPECT_LT((c.pixel_from_normalised(xn) - px).norm(), 1e-6) << "pixel " << x << "," << y;
      ++n;
    }
  }
  EXPECT_GT(n, 1000);
}

TEST(CameraModel, RadTanRoundTripOverTheImage) { expect_round_trip(euroc_cam0()); }
TEST(CameraModel, EquidistantRoundTripOverTheImage) { expect_round_trip(fisheye_cam(), 1.5); }

TEST(CameraModel, EquidistantBeyondNinetyDegreesFails) {
  const CameraModel c = fisheye_cam();
  Eigen::Vector2d xn;
  EXPECT_FALSE(c.normalised_from_pixel(Eigen::Vector2d(c.cx + 1.7 * c.fx, c.cy), &xn));
}

TEST(CameraModel, RadTanAgreesWithOpenCvUndistortPoints) {
  const CameraModel c = euroc_cam0();
  const cv::Matx33d K(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  const cv::Vec4d D(c.coeffs[0], c.coeffs[1], c.coeffs[2], c.coeffs[3]);
  std::vector<cv::Point2f> px;
  for (int y = 10; y < c.height; y += 40)
    for (int x = 10; x < c.width; x += 40) px.emplace_back(static_cast<float>(x), static_cast<float>(y));
  std::vector<cv::Point2f> ref;
  // OpenCV's default is only 5 fixed-point iterations; ask for convergence.
  cv::undistortPoints(px, ref, K, D, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  std::vector<Eigen::Vector2d> xn(px.size());
  std::unique_ptr<bool[]> ok(new bool[px.size()]);
  plv::frontend::undistort_points(c, &px[0].x, static_cast<int>(px.size()), xn.data(), ok.get());
  for (std::size_t i = 0; i < px.size(); ++i) {
    ASSERT_TRUE(ok[i]);
    EXPECT_NEAR(xn[i].x(), static_cast<double>(ref[i].x), 2e-5) << i;
    EXPECT_NEAR(xn[i].y(), static_cast<double>(ref[i].y), 2e-5) << i;
  }
}

TEST(CameraModel, InversionFailsCleanlyFarOutside) {
  const CameraModel c = euroc_cam0();
  Eigen::Vector2d xn(7, 7);
  // Far outside the calibrated field the radial polynomial folds over; no solution on the right branch.
  const bool ok = c.normalised_from_pixel(Eigen::Vector2d(1e5, 1e5), &xn);
  if (ok) {
    EXPECT_LT((c.pixel_from_normalised(xn) - Eigen::Vector2d(1e5, 1e5)).norm(), 1e-6);
  } else {
    EXPECT_EQ(xn, Eigen::Vector2d(7, 7));  // untouched on failure
  }
  EXPECT_FALSE(c.normalised_from_pixel(Eigen::Vector2d(std::nan(""), 0.0), &xn));
}

TEST(Undistort, SegmentEndpoints) {
  const CameraModel c = euroc_cam0();
  const Eigen::Vector2d a(0.3, -0.2), b(-0.4, 0.25);
  Eigen::Vector2d ua, ub;
  ASSERT_TRUE(plv::frontend::undistort_segment(c, c.pixel_from_normalised(a), c.pixel_from_normalised(b), &ua, &ub));
  EXPECT_LT((ua - a).norm(), 1e-9);
  EXPECT_LT((ub - b).norm(), 1e-9);
  const Eigen::Vector2d p = c.pixel_from_normalised(a);
  EXPECT_FALSE(plv::frontend::undistort_segment(c, p, p, &ua, &ub));  // degenerate
}

}  // namespace
