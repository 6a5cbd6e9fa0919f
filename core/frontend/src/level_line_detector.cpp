#include "plv/frontend/level_line_detector.hpp"

#include <algorithm>
#include <cmath>
#include "plv/estimator/types.hpp"

namespace plv::frontend {
namespace {
constexpr unsigned char kUndefined = 0, kFree = 1, kUsed = 2;
}  // namespace

LevelLineDetector::LevelLineDetector(int max_width, int max_height, const LevelLineConfig& cfg)
    : cfg_(cfg), cap_w_(std::max(max_width, 2)), cap_h_(std::max(max_height, 2)) {
  cfg_.angle_tol_deg = std::clamp(cfg_.angle_tol_deg, 1.0, 89.0);
  cfg_.bins = std::clamp(cfg_.bins, 2, 1 << 16);
  cfg_.quant = std::max(cfg_.quant, 0.0);
  const double tol = cfg_.angle_tol_deg * kPi / 180.0;
  const double rho = cfg_.quant / std::sin(tol);  // LSD's gradient bound on the derivative's norm
  rho2x4_ = 4.0 * rho * rho;
  cos_tol_ = static_cast<float>(std::cos(tol));
  // Per-pixel maps carry a one-pixel undefined border, so region growing needs no bounds checks.
  const std::size_t n = static_cast<std::size_t>(cap_w_ + 2) * static_cast<std::size_t>(cap_h_ + 2);
  ux_.resize(n);
  uy_.resize(n);
  mag_.resize(n);
  state_.resize(n);
  order_.resize(n);
  region_.resize(n);
  region_x_.resize(n);
  region_y_.resize(n);
  bin_start_.resize(static_cast<std::size_t>(cfg_.bins) + 1);
  segs_.resize(n / 2 + 1);  // every region has at least two pixels
}

int LevelLineDetector::min_region_size(int w, int h, double angle_tol_deg) {
  const double log_nt =
      2.5 * (std::log10(static_cast<double>(w)) + std::log10(static_cast<double>(h))) + std::log10(11.0);
  return std::max(2, static_cast<int>(-log_nt / std::log10(angle_tol_deg / 180.0)));
}

// 2x2 gradient at the centre of pixels (x, y), (x+1, y), (x, y+1), (x+1, y+1); the last row and column
// stay undefined. The level-line direction is the gradient turned by +90 deg: (-gy, gx) / |g|.
void LevelLineDetector::gradients(const cv::Mat& img) {
  std::fill(state_.begin(), state_.begin() + static_cast<std::ptrdiff_t>(stride_) * (h_ + 2), kUndefined);
  float max_mag = 0.0F;
  for (int y = 0; y + 1 < h_; ++y) {
    const unsigned char* r0 = img.ptr<unsigned char>(y);
    const unsigned char* r1 = img.ptr<unsigned char>(y + 1);
    const int row = (y + 1) * stride_ + 1;
    for (int x = 0; x + 1 < w_; ++x) {
      const int da = r1[x + 1] - r0[x];
      const int bc = r0[x + 1] - r1[x];
      const int gx = da + bc, gy = da - bc;
      const int n2 = gx * gx + gy * gy;
      if (static_cast<double>(n2) <= rho2x4_) continue;
      const float len = std::sqrt(static_cast<float>(n2));
      const int i = row + x;
      ux_[i] = static_cast<float>(-gy) / len;
      uy_[i] = static_cast<float>(gx) / len;
      mag_[i] = 0.5F * len;
      state_[i] = kFree;
      max_mag = std::max(max_mag, mag_[i]);
    }
  }
  max_mag_ = max_mag;
}

// Counting sort of the defined pixels by magnitude bin, strongest bin first, raster order within a bin.
void LevelLineDetector::order_seeds() {
  const int nb = cfg_.bins;
  const float coef = max_mag_ > 0.0F ? static_cast<float>(nb - 1) / max_mag_ : 0.0F;
  std::fill(bin_start_.begin(), bin_start_.end(), 0);
  const int n = stride_ * (h_ + 2);
  const auto bin_of = [&](int i) { return std::min(nb - 1, static_cast<int>(mag_[i] * coef)); };
  for (int i = 0; i < n; ++i)
    if (state_[i] == kFree) ++bin_start_[nb - 1 - bin_of(i)];
  int acc = 0;
  for (int b = 0; b < nb; ++b) {
    const int c = bin_start_[b];
    bin_start_[b] = acc;
    acc += c;
  }
  num_defined_ = acc;
  for (int i = 0; i < n; ++i)
    if (state_[i] == kFree) order_[bin_start_[nb - 1 - bin_of(i)]++] = i;
}

// Region growing from a seed: 8-neighbours whose level-line direction is within the tolerance of the
// region's mean direction (the running sum of unit vectors, updated after every added pixel, as in
// LSD). Returns the number of pixels, in region_[0..n).
int LevelLineDetector::grow(int seed) {
  int n = 0;
  region_[n] = seed;
  const int seed_row = seed / stride_;
  region_x_[n] = static_cast<float>(seed - seed_row * stride_ - 1);
  region_y_[n] = static_cast<float>(seed_row - 1);
  ++n;
  state_[seed] = kUsed;
  float sx = ux_[seed], sy = uy_[seed];
  float bound = cos_tol_ * std::sqrt(sx * sx + sy * sy);
  for (int k = 0; k < n; ++k) {
    const int p = region_[k];
    const float px = region_x_[k], py = region_y_[k];
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int q = p + dy * stride_ + dx;
        if (state_[q] != kFree || ux_[q] * sx + uy_[q] * sy < bound) continue;
        state_[q] = kUsed;
        region_[n] = q;
        region_x_[n] = px + static_cast<float>(dx);
        region_y_[n] = py + static_cast<float>(dy);
        ++n;
        sx += ux_[q];
        sy += uy_[q];
        bound = cos_tol_ * std::sqrt(sx * sx + sy * sy);
      }
    }
  }
  sx_ = sx;
  sy_ = sy;
  return n;
}

// The segment of a region: the magnitude-weighted centroid, the principal axis of the weighted
// second moments, oriented along the region's mean level-line direction (sx, sy), spanning the
// pixels' projections; +0.5 moves from the 2x2 gradient's corner index to its centre.
bool LevelLineDetector::region_segment(int n, float sx, float sy, LevelLineSegment* out) const {
  double sw = 0.0, mx = 0.0, my = 0.0;
  for (int k = 0; k < n; ++k) {
    const double wgt = static_cast<double>(mag_[region_[k]]);
    mx += wgt * static_cast<double>(region_x_[k]);
    my += wgt * static_cast<double>(region_y_[k]);
    sw += wgt;
  }
  if (sw <= 0.0) return false;
  mx /= sw;
  my /= sw;
  double cxx = 0.0, cyy = 0.0, cxy = 0.0;
  for (int k = 0; k < n; ++k) {
    const double wgt = static_cast<double>(mag_[region_[k]]);
    const double dx = static_cast<double>(region_x_[k]) - mx, dy = static_cast<double>(region_y_[k]) - my;
    cxx += wgt * dx * dx;
    cyy += wgt * dy * dy;
    cxy += wgt * dx * dy;
  }
  if (cxx + cyy <= 0.0) return false;
  const double theta = 0.5 * std::atan2(2.0 * cxy, cxx - cyy);
  double dx = std::cos(theta), dy = std::sin(theta);
  if (dx * static_cast<double>(sx) + dy * static_cast<double>(sy) < 0.0) {
    dx = -dx;
    dy = -dy;
  }
  double lo = 0.0, hi = 0.0;
  for (int k = 0; k < n; ++k) {
    const double l = (static_cast<double>(region_x_[k]) - mx) * dx + (static_cast<double>(region_y_[k]) - my) * dy;
    lo = std::min(lo, l);
    hi = std::max(hi, l);
  }
  out->sx = static_cast<float>(mx + lo * dx + 0.5);
  out->sy = static_cast<float>(my + lo * dy + 0.5);
  out->ex = static_cast<float>(mx + hi * dx + 0.5);
  out->ey = static_cast<float>(my + hi * dy + 0.5);
  return true;
}

int LevelLineDetector::detect(const cv::Mat& img) {
  CV_Assert(img.type() == CV_8UC1 && img.cols >= 2 && img.rows >= 2 && img.cols <= cap_w_ && img.rows <= cap_h_);
  w_ = img.cols;
  h_ = img.rows;
  stride_ = w_ + 2;
  gradients(img);
  order_seeds();
  const int min_size = min_region_size(w_, h_, cfg_.angle_tol_deg);
  const int cap = static_cast<int>(segs_.size());
  num_ = 0;
  for (int k = 0; k < num_defined_ && num_ < cap; ++k) {
    const int seed = order_[k];
    if (state_[seed] != kFree) continue;
    const int n = grow(seed);
    if (n < min_size) continue;  // its pixels stay used, as in LSD
    if (region_segment(n, sx_, sy_, &segs_[num_])) ++num_;
  }
  return num_;
}

}  // namespace plv::frontend
