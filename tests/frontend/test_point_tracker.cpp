// Point tracker on synthetic frames: a textured image and its exact warp under a camera rotation
// (homography K R K^-1, distortion-free camera). Tracks must follow the homography, keep their ids,
// cover the image evenly, and the tracker must refill to its target count.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "plv/frontend/point_tracker.hpp"
#include "synthetic_image.hpp"

namespace {

using namespace plv::frontend;
using plv::CameraModel;

CameraModel pinhole() {
  CameraModel c;
  c.width = 640;
  c.height = 480;
  c.fx = c.fy = 400.0;
  c.cx = 319.5;
  c.cy = 239.5;
  c.coeffs = {0, 0, 0, 0};
  return c;
}

cv::Mat warp(const cv::Mat& img, const CameraModel& c, const Eigen::Matrix3d& R_cur_prev) {
  Eigen::Matrix3d K;
  K << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1;
  const Eigen::Matrix3d H = K * R_cur_prev * K.inverse();
  cv::Mat Hc(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) Hc.at<double>(r, k) = H(r, k);
  cv::Mat out;
  cv::warpPerspective(img, out, Hc, img.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return out;
}

void run(bool with_prior, double angle_deg) {
  const CameraModel cam = pinhole();
  PointTrackerConfig cfg;
  PointTracker tr(cam, cfg);
  const cv::Mat img0 = test::textured_image(640, 480, 77);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(angle_deg * 3.14159265358979 / 180.0, Eigen::Vector3d(0.2, 1.0, 0.1).normalized())
          .toRotationMatrix();
  const cv::Mat img1 = warp(img0, cam, R);
  static FramePacket p0, p1;
  tr.track(img0, nullptr, &p0);
  ASSERT_EQ(p0.num_points, cfg.max_points);
  // Even spread: every quadrant holds at least 15% of the corners.
  int quad[4] = {0, 0, 0, 0};
  for (int i = 0; i < p0.num_points; ++i)
    ++quad[(p0.points[i].px.x() > 320 ? 1 : 0) + (p0.points[i].px.y() > 240 ? 2 : 0)];
  for (int q : quad) EXPECT_GE(q, 0.15 * p0.num_points);

  tr.track(img1, with_prior ? &R : nullptr, &p1);
  int tracked = 0, checked = 0;
  for (int i = 0; i < p1.num_points; ++i) {
    const PointFeature& q = p1.points[i];
    if (q.age < 2) continue;
    ++tracked;
    const PointFeature* o = nullptr;
    for (int j = 0; j < p0.num_points; ++j)
      if (p0.points[j].track_id == q.track_id) o = &p0.points[j];
    ASSERT_NE(o, nullptr);
    const Eigen::Vector3d pred = R * o->uv.homogeneous();
    const double err_px = cam.fx * (pred.hnormalized() - q.uv).norm();
    ++checked;
    EXPECT_LT(err_px, 0.5) << "track " << q.track_id;
  }
  EXPECT_GE(tracked, 0.8 * cfg.max_points);
  EXPECT_EQ(checked, tracked);
  // Refilled to max_points when fewer than redetect_below survived, otherwise left as tracked (FAST
  // over the image is skipped).
  if (tracked < cfg.redetect_below)
    EXPECT_EQ(p1.num_points, cfg.max_points);
  else
    EXPECT_EQ(p1.num_points, tracked);
  EXPECT_EQ(tr.num_tracked(), tracked);
  EXPECT_EQ(tr.num_new(), p1.num_points - tracked);
}

// 3 degrees is ~21 px here: the prior puts KLT next to the answer. Without it KLT has to find the
// motion through its pyramid; this synthetic texture (blurred noise) has little structure at the
// coarse levels, so the unaided case is tested at 1 degree (~7 px).
TEST(PointTracker, FollowsRotationWithPrior) { run(true, 3.0); }
TEST(PointTracker, FollowsRotationWithoutPrior) { run(false, 1.0); }

TEST(PointTracker, RedetectsOnlyBelowTheThreshold) {
  const CameraModel cam = pinhole();
  const cv::Mat img = test::textured_image(640, 480, 78);
  cv::Mat half = img.clone();  // the left half blacked out: its tracks are lost
  half(cv::Rect(0, 0, 320, 480)).setTo(cv::Scalar(0));
  static FramePacket p0, p1;
  // Survivors below the threshold: new corners.
  PointTrackerConfig cfg;
  PointTracker tr(cam, cfg);
  tr.track(img, nullptr, &p0);
  ASSERT_EQ(p0.num_points, cfg.max_points) << "the first frame always detects";
  tr.track(half, nullptr, &p1);
  ASSERT_LT(tr.num_tracked(), cfg.redetect_below) << "test premise";
  EXPECT_GT(tr.num_new(), 0);
  EXPECT_EQ(p1.num_points, tr.num_tracked() + tr.num_new());
  // Survivors above the threshold: none.
  PointTrackerConfig lazy;
  lazy.redetect_below = 10;
  PointTracker tl(cam, lazy);
  tl.track(img, nullptr, &p0);
  tl.track(half, nullptr, &p1);
  ASSERT_GE(tl.num_tracked(), lazy.redetect_below);
  EXPECT_EQ(tl.num_new(), 0);
  EXPECT_EQ(p1.num_points, tl.num_tracked());
}

}  // namespace
