#pragma once
// Line segments: line-support regions (our LevelLineDetector, LSD's region growing; OpenCV's LSD as a
// comparison option) on a reduced pyramid level for speed; collinear pieces of
// one edge that LSD split (a gap, a crossing edge, a noisy stretch) merged back into one segment;
// segments shorter than a minimum length dropped, the longest kept up to a cap, in decreasing length.
// Endpoints are reported in full-resolution distorted pixels. LSD orients every segment by its level-line angle (the
// gradient is always on the same side of s -> e), so a segment's direction is stable from frame to frame; the
// descriptor and the matcher's angle test rely on that.
#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "plv/frontend/level_line_detector.hpp"
#include "plv/frontend/packet.hpp"

namespace plv::frontend {

struct LineDetectorConfig {
  int level = 2;                ///< pyramid level LSD runs on (0 = full resolution, each level halves)
  bool opencv_lsd = false;      ///< OpenCV's LSD instead of our level-line region detector (comparison)
  double lsd_scale = 1.0;       ///< OpenCV's LSD only (opencv_lsd): its own internal scale on that level
  double lsd_quant = 3.0;       ///< LSD's gradient quantisation bound (OpenCV default 2): fewer weak edges, 10 % faster
  int lsd_bins = 256;           ///< LSD's gradient pseudo-ordering bins (OpenCV default 1024; same output here, faster)
  double min_length_px = 30.0;  ///< [full-resolution px] shorter segments are dropped (after merging)
  int max_lines = kMaxLines;    ///< longest segments kept (<= kMaxLines)
  double border_px = 4.0;       ///< segments with an endpoint closer to the image edge are dropped
  // Merging collinear pieces (full-resolution px): same direction within merge_angle_deg, the shorter
  // piece's endpoints within merge_perp_px of the longer one's line, and a gap along it of at most
  // merge_gap_px. merge_gap_px < 0 disables merging.
  double merge_angle_deg = 2.0;
  double merge_perp_px = 2.0;
  double merge_gap_px = 12.0;
  double merge_min_piece_px = 8.0;  ///< shorter pieces take no part (noise)
};

struct Segment {
  Eigen::Vector2d s = Eigen::Vector2d::Zero(), e = Eigen::Vector2d::Zero();  ///< full-resolution pixels
  double length = 0.0;
};

/// Merges collinear pieces in place (see LineDetectorConfig's merge_* fields): sorts segs[0..n) by
/// decreasing length; every piece absorbed into a longer one gets length 0. Returns the number
/// absorbed. No heap.
int merge_collinear_segments(Segment* segs, int n, const LineDetectorConfig& cfg);

class LineDetector {
 public:
  LineDetector(int width, int height, const LineDetectorConfig& cfg);
  /// Detect on a CV_8UC1 image; returns the number of segments written to segments(). `level_img`
  /// (nullable): the image already reduced to cfg.level (e.g. the KLT pyramid's level), which saves
  /// the pyrDowns; it must have the size pyrDown gives.
  int detect(const cv::Mat& gray, const cv::Mat* level_img = nullptr);
  const Segment* segments() const { return segs_.data(); }
  int num_segments() const { return num_; }
  int num_raw() const { return static_cast<int>(raw_.size()); }  ///< LSD's output before filtering
  int num_merged() const { return num_merged_; }                 ///< pieces absorbed by merging
  const LineDetectorConfig& config() const { return cfg_; }

 private:
  LineDetectorConfig cfg_;
  int width_, height_;
  std::vector<cv::Mat> levels_;
  cv::Ptr<cv::LineSegmentDetector> lsd_;
  LevelLineDetector regions_;
  std::vector<cv::Vec4f> raw_;
  std::vector<Segment> pieces_;
  std::vector<int> order_;
  int num_merged_ = 0;
  std::array<Segment, kMaxLines> segs_;
  int num_ = 0;
};

}  // namespace plv::frontend
