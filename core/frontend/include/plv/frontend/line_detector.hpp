#pragma once
// Line segments: OpenCV's LSD (imgproc) run on a reduced pyramid level for speed, segments shorter
// than a minimum length dropped, the longest kept up to a cap. Endpoints are reported in full-
// resolution distorted pixels. LSD orients every segment by its level-line angle (the gradient is
// always on the same side of s -> e), so a segment's direction is stable from frame to frame; the
// descriptor and the matcher's angle test rely on that.
#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "plv/frontend/packet.hpp"

namespace plv::frontend {

struct LineDetectorConfig {
  int level = 2;                ///< pyramid level LSD runs on (0 = full resolution, each level halves)
  double lsd_scale = 1.0;       ///< LSD's own internal scale on that level
  int lsd_bins = 256;           ///< LSD's gradient pseudo-ordering bins (OpenCV default 1024; same output here, faster)
  double min_length_px = 30.0;  ///< [full-resolution px] shorter segments are dropped
  int max_lines = 100;          ///< longest segments kept (<= kMaxLines)
  double border_px = 4.0;       ///< segments with an endpoint closer to the image edge are clipped away
};

struct Segment {
  Eigen::Vector2d s = Eigen::Vector2d::Zero(), e = Eigen::Vector2d::Zero();  ///< full-resolution pixels
  double length = 0.0;
};

class LineDetector {
 public:
  LineDetector(int width, int height, const LineDetectorConfig& cfg);
  /// Detect on a CV_8UC1 image; returns the number of segments written to segments().
  int detect(const cv::Mat& gray);
  const Segment* segments() const { return segs_.data(); }
  int num_segments() const { return num_; }
  int num_raw() const { return static_cast<int>(raw_.size()); }  ///< LSD's output before filtering

 private:
  LineDetectorConfig cfg_;
  int width_, height_;
  std::vector<cv::Mat> levels_;
  cv::Ptr<cv::LineSegmentDetector> lsd_;
  std::vector<cv::Vec4f> raw_;
  std::vector<int> order_;
  std::array<Segment, kMaxLines> segs_;
  int num_ = 0;
};

}  // namespace plv::frontend
