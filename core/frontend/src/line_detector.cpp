#include "plv/frontend/line_detector.hpp"

#include <algorithm>
#include <cmath>
#include "plv/estimator/types.hpp"

namespace plv::frontend {
namespace {
int level_size(int n, int level) {
  for (int l = 1; l <= std::clamp(level, 0, 3); ++l) n = (n + 1) / 2;
  return n;
}
}  // namespace

LineDetector::LineDetector(int width, int height, const LineDetectorConfig& cfg)
    : cfg_(cfg),
      width_(width),
      height_(height),
      regions_(level_size(width, cfg.level), level_size(height, cfg.level),
               LevelLineConfig{cfg.lsd_quant, 22.5, cfg.lsd_bins}) {
  cfg_.level = std::clamp(cfg_.level, 0, 3);
  cfg_.max_lines = std::clamp(cfg_.max_lines, 1, kMaxLines);
  levels_.resize(static_cast<std::size_t>(cfg_.level) + 1);
  int w = width, h = height;
  for (int l = 1; l <= cfg_.level; ++l) {
    w = (w + 1) / 2;
    h = (h + 1) / 2;
    levels_[l].create(h, w, CV_8UC1);
  }
  // No refinement (the costly part of LSD); sigma_scale, ang_th, log_eps, density_th are OpenCV's
  // defaults.
  if (cfg_.opencv_lsd)
    lsd_ = cv::createLineSegmentDetector(cv::LSD_REFINE_NONE, cfg_.lsd_scale, 0.6, cfg_.lsd_quant, 22.5, 0.0, 0.7,
                                         cfg_.lsd_bins);
  raw_.reserve(4096);
  pieces_.reserve(4096);
  order_.reserve(4096);
}

// Pieces in decreasing length; each piece absorbs the shorter ones that continue it (same
// direction, on its line, within the gap of its current extent), repeated until nothing more joins,
// so that a chain of pieces merges whichever order they come in. The merged segment lies on the
// longest piece's line (the best-determined direction), spanning all absorbed pieces' projections.
int merge_collinear_segments(Segment* segs, int n, const LineDetectorConfig& cfg) {
  if (cfg.merge_gap_px < 0.0 || n < 2) return 0;
  std::sort(segs, segs + n, [](const Segment& a, const Segment& b) { return a.length > b.length; });
  const double cos_max = std::cos(cfg.merge_angle_deg * kPi / 180.0);
  int merged = 0;
  for (int a = 0; a < n; ++a) {
    Segment& pa = segs[a];
    if (pa.length <= 0.0) continue;
    const Eigen::Vector2d d = (pa.e - pa.s) / pa.length;
    const Eigen::Vector2d nrm(-d.y(), d.x());
    const Eigen::Vector2d o = pa.s;
    double lo = 0.0, hi = pa.length;
    bool grew = true;
    while (grew) {
      grew = false;
      for (int b = a + 1; b < n; ++b) {
        Segment& pb = segs[b];
        if (pb.length <= 0.0) continue;
        if (d.dot(pb.e - pb.s) < cos_max * pb.length) continue;  // directed: LSD orients by the gradient
        const Eigen::Vector2d vs = pb.s - o, ve = pb.e - o;
        if (std::abs(nrm.dot(vs)) > cfg.merge_perp_px || std::abs(nrm.dot(ve)) > cfg.merge_perp_px) continue;
        const double t0 = d.dot(vs), t1 = d.dot(ve);
        if (std::max(t0 - hi, lo - t1) > cfg.merge_gap_px) continue;
        lo = std::min(lo, t0);
        hi = std::max(hi, t1);
        pb.length = 0.0;
        ++merged;
        grew = true;
      }
    }
    pa.s = o + lo * d;
    pa.e = o + hi * d;
    pa.length = hi - lo;
  }
  return merged;
}

int LineDetector::detect(const cv::Mat& gray, const cv::Mat* level_img) {
  CV_Assert(gray.type() == CV_8UC1 && gray.cols == width_ && gray.rows == height_);
  const cv::Mat* in = &gray;
  if (level_img != nullptr && cfg_.level > 0) {
    CV_Assert(level_img->type() == CV_8UC1 && level_img->size() == levels_[cfg_.level].size());
    in = level_img;
  } else {
    for (int l = 1; l <= cfg_.level; ++l) {
      cv::pyrDown(*in, levels_[l], levels_[l].size());
      in = &levels_[l];
    }
  }
  if (cfg_.opencv_lsd) {
    lsd_->detect(*in, raw_);
  } else {
    raw_.clear();
    const int n = regions_.detect(*in);
    const LevelLineSegment* r = regions_.segments();
    for (int i = 0; i < n && raw_.size() < raw_.capacity(); ++i) raw_.emplace_back(r[i].sx, r[i].sy, r[i].ex, r[i].ey);
  }
  // Level-L pixel i is full-resolution pixel 2^L i (pyrDown keeps pixel centres at 2i).
  const double k = std::ldexp(1.0, cfg_.level);
  pieces_.clear();
  const double min_piece = cfg_.merge_gap_px < 0.0 ? cfg_.min_length_px : cfg_.merge_min_piece_px;
  for (const cv::Vec4f& r : raw_) {
    Segment p;
    p.s = k * Eigen::Vector2d(static_cast<double>(r[0]), static_cast<double>(r[1]));
    p.e = k * Eigen::Vector2d(static_cast<double>(r[2]), static_cast<double>(r[3]));
    p.length = (p.e - p.s).norm();
    if (p.length >= min_piece && p.length > 0.0 && pieces_.size() < pieces_.capacity()) pieces_.push_back(p);
  }
  num_merged_ = merge_collinear_segments(pieces_.data(), static_cast<int>(pieces_.size()), cfg_);
  order_.clear();
  for (int i = 0; i < static_cast<int>(pieces_.size()); ++i)
    if (pieces_[i].length > 0.0 && pieces_[i].length >= cfg_.min_length_px) order_.push_back(i);
  // (std::sort: std::stable_sort would allocate a buffer.)
  std::sort(order_.begin(), order_.end(), [this](int a, int b) {
    return pieces_[a].length > pieces_[b].length || (pieces_[a].length == pieces_[b].length && a < b);
  });
  num_ = 0;
  const double b = cfg_.border_px;
  const auto inside = [&](const Eigen::Vector2d& p) {
    return p.x() >= b && p.y() >= b && p.x() <= width_ - 1 - b && p.y() <= height_ - 1 - b;
  };
  for (int i : order_) {
    if (num_ >= cfg_.max_lines) break;
    const Segment& p = pieces_[i];
    if (!inside(p.s) || !inside(p.e)) continue;
    segs_[num_++] = p;
  }
  return num_;
}

}  // namespace plv::frontend
