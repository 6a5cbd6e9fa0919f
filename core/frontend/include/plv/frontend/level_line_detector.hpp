#pragma once
// Line-support regions of the level-line field (the region growing of LSD, von Gioi et al. 2012,
// without its a-contrario validation, as OpenCV's LSD with LSD_REFINE_NONE), written for one fixed
// small image: integer 2x2 gradients, pixels above the gradient bound pseudo-ordered by magnitude with
// a counting sort, regions grown on unit level-line vectors (an angle test as a dot product, no atan2
// per pixel), each region's segment from the magnitude-weighted principal axis. All buffers are sized
// at construction; detect() allocates nothing.
#include <opencv2/core.hpp>
#include <vector>

namespace plv::frontend {

struct LevelLineConfig {
  double quant = 3.0;           ///< bound on the gradient quantisation error (LSD's `quant`)
  double angle_tol_deg = 22.5;  ///< level-line angle tolerance within a region (LSD's `ang_th`)
  int bins = 256;               ///< gradient magnitude bins of the seed order (LSD's `n_bins`)
};

/// One segment in the image's pixel coordinates (pixel centres at integers). s -> e is oriented along
/// the level line (the darker side on the same side for every segment), as LSD orients its segments.
struct LevelLineSegment {
  float sx, sy, ex, ey;
};

class LevelLineDetector {
 public:
  /// Images up to max_width x max_height (CV_8UC1) can be processed.
  LevelLineDetector(int max_width, int max_height, const LevelLineConfig& cfg = {});
  /// Detects on img (CV_8UC1, any step, within the capacity); returns the number of segments.
  int detect(const cv::Mat& img);
  const LevelLineSegment* segments() const { return segs_.data(); }
  int num_segments() const { return num_; }
  /// Minimal region size (pixels) for an image of w x h: the smallest region that could be meaningful
  /// under LSD's a-contrario model (-log10(N_tests) / log10(p)).
  static int min_region_size(int w, int h, double angle_tol_deg);

 private:
  void gradients(const cv::Mat& img);
  void order_seeds();
  int grow(int seed);
  bool region_segment(int n, float sx, float sy, LevelLineSegment* out) const;

  LevelLineConfig cfg_;
  int cap_w_, cap_h_;
  int w_ = 0, h_ = 0, stride_ = 2;  ///< stride_ = w_ + 2: maps are indexed with a one-pixel border
  double rho2x4_;                   ///< (2 rho)^2: the bound on gx^2 + gy^2 (the 2x2 gradient is twice the derivative)
  float cos_tol_;                   ///< cos(angle tolerance)
  std::vector<float> ux_, uy_, mag_;  ///< unit level-line vector and gradient magnitude per pixel
  std::vector<unsigned char> state_;  ///< 0 undefined, 1 free, 2 used
  std::vector<int> order_;            ///< defined pixels, decreasing magnitude bin
  std::vector<int> bin_start_;
  std::vector<int> region_;                 ///< map indices of the region being grown ...
  std::vector<float> region_x_, region_y_;  ///< ... and its pixels' image coordinates
  std::vector<LevelLineSegment> segs_;
  int num_defined_ = 0;
  int num_ = 0;
  float max_mag_ = 0.0F;
  float sx_ = 0.0F, sy_ = 0.0F;  ///< the last grown region's sum of level-line vectors
};

}  // namespace plv::frontend
