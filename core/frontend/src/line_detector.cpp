#include "plv/frontend/line_detector.hpp"

#include <algorithm>
#include <cmath>

namespace plv::frontend {

LineDetector::LineDetector(int width, int height, const LineDetectorConfig& cfg)
    : cfg_(cfg), width_(width), height_(height) {
  cfg_.level = std::clamp(cfg_.level, 0, 3);
  cfg_.max_lines = std::clamp(cfg_.max_lines, 1, kMaxLines);
  levels_.resize(static_cast<std::size_t>(cfg_.level) + 1);
  int w = width, h = height;
  for (int l = 1; l <= cfg_.level; ++l) {
    w = (w + 1) / 2;
    h = (h + 1) / 2;
    levels_[l].create(h, w, CV_8UC1);
  }
  // No refinement (the costly part of LSD); sigma_scale, quant, ang_th, log_eps, density_th are
  // OpenCV's defaults.
  lsd_ = cv::createLineSegmentDetector(cv::LSD_REFINE_NONE, cfg_.lsd_scale, 0.6, 2.0, 22.5, 0.0, 0.7, cfg_.lsd_bins);
  raw_.reserve(4096);
  order_.reserve(4096);
}

int LineDetector::detect(const cv::Mat& gray) {
  CV_Assert(gray.type() == CV_8UC1 && gray.cols == width_ && gray.rows == height_);
  const cv::Mat* in = &gray;
  for (int l = 1; l <= cfg_.level; ++l) {
    cv::pyrDown(*in, levels_[l], levels_[l].size());
    in = &levels_[l];
  }
  lsd_->detect(*in, raw_);
  const double k = std::ldexp(1.0, cfg_.level);  // level-L pixel i is full-resolution pixel 2^L i
  order_.clear();
  for (int i = 0; i < static_cast<int>(raw_.size()); ++i) {
    const cv::Vec4f& r = raw_[i];
    const double len = k * std::hypot(static_cast<double>(r[2] - r[0]), static_cast<double>(r[3] - r[1]));
    if (len >= cfg_.min_length_px) order_.push_back(i);
  }
  const auto len_of = [this](int i) {
    const cv::Vec4f& r = raw_[i];
    return std::hypot(r[2] - r[0], r[3] - r[1]);
  };
  std::sort(order_.begin(), order_.end(), [&](int a, int b) { return len_of(a) > len_of(b); });
  num_ = 0;
  const double b = cfg_.border_px;
  for (int i : order_) {
    if (num_ >= cfg_.max_lines) break;
    const cv::Vec4f& r = raw_[i];
    Segment sg;
    sg.s = k * Eigen::Vector2d(static_cast<double>(r[0]), static_cast<double>(r[1]));
    sg.e = k * Eigen::Vector2d(static_cast<double>(r[2]), static_cast<double>(r[3]));
    const auto inside = [&](const Eigen::Vector2d& p) {
      return p.x() >= b && p.y() >= b && p.x() <= width_ - 1 - b && p.y() <= height_ - 1 - b;
    };
    if (!inside(sg.s) || !inside(sg.e)) continue;
    sg.length = (sg.e - sg.s).norm();
    segs_[num_++] = sg;
  }
  return num_;
}

}  // namespace plv::frontend
