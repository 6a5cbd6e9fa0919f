#pragma once
// Point tracks: FAST corners spread evenly over the image (a minimum-distance mask around existing
// tracks plus one candidate per grid cell, strongest first), pyramidal Lucas-Kanade from frame to
// frame (optionally started at the gyro-predicted position), and RANSAC to reject outliers: with the
// gyro rotation prior, two-point RANSAC on the translation direction (our own code, no heap);
// without it, cv::findFundamentalMat (RANSAC) on the undistorted coordinates. Buffers are sized at construction; see
// docs/frontend.md for what OpenCV itself allocates inside the calls.
#include <opencv2/core.hpp>
#include <vector>

#include "plv/camera/camera_model.hpp"
#include "plv/frontend/packet.hpp"

namespace plv::frontend {

struct PointTrackerConfig {
  int max_points = 150;        ///< tracks kept per frame (<= kMaxPoints)
  int redetect_below = 135;    ///< new corners (FAST over the image) only when fewer tracks survive
                               ///< than this; then topped up to max_points
  int min_distance_px = 15;    ///< no new corner closer than this to any track
  int cell_px = 24;            ///< grid cell: at most one new candidate per cell
  int fast_threshold = 15;     ///< FAST intensity threshold ...
  int fast_threshold_low = 6;  ///< ... and the retry threshold when too few corners are found
  int border_px = 10;          ///< corners and tracks stay this far inside the image
  int klt_window = 11;         ///< [px] LK window (15 tracks the same here at twice the cost)
  int klt_levels = 2;          ///< pyramid levels above the base image
  int klt_iterations = 15;
  double klt_epsilon = 0.03;
  double ransac_threshold_px = 1.0;  ///< epipolar distance on the undistorted image [px at the mean focal]
  double ransac_confidence = 0.99;
  int ransac_iterations = 200;
};

class PointTracker {
 public:
  PointTracker(const CameraModel& cam, const PointTrackerConfig& cfg);

  /// Track into a new frame (CV_8UC1 of the camera's resolution) and top up with new corners; writes
  /// the points into out->points / num_points. R_cur_prev (nullable) rotates previous-camera vectors
  /// into the current camera frame, e.g. from integrated gyro rates; it seeds KLT.
  void track(const cv::Mat& gray, const Eigen::Matrix3d* R_cur_prev, FramePacket* out);

  /// Counts from the last frame: tracks that came from the previous frame, that KLT lost, that
  /// RANSAC rejected, and newly detected.
  int num_tracked() const { return num_tracked_; }
  int num_lost_klt() const { return num_lost_klt_; }
  int num_rejected_ransac() const { return num_rejected_; }
  int num_new() const { return num_new_; }
  /// The last tracked frame's pyramid image at `level` (1..klt_levels; the size pyrDown gives), or
  /// nullptr; the line detector reuses it instead of reducing the image again.
  const cv::Mat* pyramid_level(int level) const;
  void reset();

 private:
  void detect_new(const cv::Mat& gray);
  bool ransac_translation(const Eigen::Matrix3d& R_cur_prev, int m);

  CameraModel cam_;
  PointTrackerConfig cfg_;
  std::vector<cv::Mat> prev_pyr_, cur_pyr_;
  // Active tracks (parallel arrays, capacity kMaxPoints).
  std::vector<cv::Point2f> pts_;
  std::vector<Eigen::Vector2d> uv_;
  std::vector<std::uint64_t> ids_;
  std::vector<int> ages_;
  // Scratch.
  std::vector<cv::Point2f> next_pts_, und_prev_, und_cur_;
  std::vector<unsigned char> status_, inlier_;
  std::vector<float> err_;
  std::vector<cv::KeyPoint> keypoints_;
  std::vector<int> cell_best_;
  std::vector<int> candidates_;
  cv::Mat mask_;
  std::uint64_t next_id_ = 1;
  std::uint64_t rng_ = 0x853c49e6748fea9bULL;
  bool has_prev_ = false;
  int num_tracked_ = 0, num_lost_klt_ = 0, num_rejected_ = 0, num_new_ = 0;
};

}  // namespace plv::frontend
