#include "plv/frontend/line_descriptor.hpp"

#include <algorithm>
#include <cmath>

namespace plv::frontend {
namespace {

constexpr int kRows = kLbdBands * kLbdBandWidth;  // rows across the segment
constexpr int kHalf = kRows / 2;

// Global Gaussian weight across the region, sigma = (m w - 1) / 2 as in LBD.
struct Weights {
  std::array<float, kRows> w{};
  Weights() {
    const double sigma = 0.5 * (kRows - 1);
    for (int r = 0; r < kRows; ++r) {
      const double o = r - kHalf;
      w[r] = static_cast<float>(std::exp(-o * o / (2.0 * sigma * sigma)));
    }
  }
};
const Weights kWeights;

void normalize_clamp(float* v, int n, float clamp) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += static_cast<double>(v[i]) * static_cast<double>(v[i]);
  const float inv = s > 0.0 ? static_cast<float>(1.0 / std::sqrt(s)) : 0.0f;
  for (int i = 0; i < n; ++i) v[i] = std::min(v[i] * inv, clamp);
}

}  // namespace

void compute_line_descriptor(const cv::Mat& gray, const Segment& seg, LineDescriptor* out, int max_samples) {
  CV_Assert(gray.type() == CV_8UC1);
  out->valid = false;
  out->v.fill(0.0f);
  const Eigen::Vector2d de = seg.e - seg.s;
  const double len = de.norm();
  if (len < 2.0) return;
  const Eigen::Vector2d d = de / len;
  const Eigen::Vector2d n(-d.y(), d.x());
  const int ns = std::clamp(static_cast<int>(len), 2, std::max(2, max_samples));
  // Sums over samples of the per-band 4-vectors and of their squares.
  std::array<double, 4 * kLbdBands> sum{}, sum2{};
  int used = 0;
  const float dx = static_cast<float>(d.x()), dy = static_cast<float>(d.y());
  const float nx = static_cast<float>(n.x()), ny = static_cast<float>(n.y());
  const std::size_t step = gray.step[0];
  const unsigned char* data = gray.data;
  const auto in_x = [&](int x) { return x >= 1 && x < gray.cols - 1; };
  const auto in_y = [&](int y) { return y >= 1 && y < gray.rows - 1; };
  for (int k = 0; k < ns; ++k) {
    const double t = (k + 0.5) / ns * len;
    const double cx = seg.s.x() + t * d.x(), cy = seg.s.y() + t * d.y();
    // The sample's rows lie on a line across the segment, so they are all inside the image when the
    // two outermost are (rounding is monotonic along it).
    if (!in_x(cvRound(cx - kHalf * n.x())) || !in_x(cvRound(cx + kHalf * n.x())) ||
        !in_y(cvRound(cy - kHalf * n.y())) || !in_y(cvRound(cy + kHalf * n.y())))
      continue;
    std::array<float, 4 * kLbdBands> bd{};
    for (int r = 0; r < kRows; ++r) {
      const double o = r - kHalf;
      const unsigned char* p =
          data + static_cast<std::size_t>(cvRound(cy + o * n.y())) * step + cvRound(cx + o * n.x());
      const float gx = static_cast<float>(p[1]) - static_cast<float>(p[-1]);
      const float gy = static_cast<float>(p[step]) - static_cast<float>(*(p - step));
      const float w = kWeights.w[r];
      const float gd = w * (gx * dx + gy * dy);
      const float gn = w * (gx * nx + gy * ny);
      float* bb = &bd[4 * (r / kLbdBandWidth)];
      bb[0] += std::max(gd, 0.0f);
      bb[1] += std::max(-gd, 0.0f);
      bb[2] += std::max(gn, 0.0f);
      bb[3] += std::max(-gn, 0.0f);
    }
    for (int i = 0; i < 4 * kLbdBands; ++i) {
      const double v = static_cast<double>(bd[i]);
      sum[i] += v;
      sum2[i] += v * v;
    }
    ++used;
  }
  if (used < std::max(2, ns / 2)) return;
  float* mean = out->v.data();
  float* stdv = out->v.data() + 4 * kLbdBands;
  for (int i = 0; i < 4 * kLbdBands; ++i) {
    const double m = sum[i] / used;
    mean[i] = static_cast<float>(m);
    stdv[i] = static_cast<float>(std::sqrt(std::max(0.0, sum2[i] / used - m * m)));
  }
  // No gradient at all (a flat region): nothing to describe.
  double energy = 0.0;
  for (int i = 0; i < 4 * kLbdBands; ++i) energy += static_cast<double>(mean[i]);
  if (energy < 1e-3) return;
  normalize_clamp(mean, 4 * kLbdBands, 0.4f);
  normalize_clamp(stdv, 4 * kLbdBands, 0.4f);
  normalize_clamp(out->v.data(), kLbdDim, 1.0f);  // unit norm again
  out->valid = true;
}

float descriptor_distance(const LineDescriptor& a, const LineDescriptor& b) {
  if (!a.valid || !b.valid) return 2.0f;
  float s = 0.0f;
  for (int i = 0; i < kLbdDim; ++i) {
    const float t = a.v[i] - b.v[i];
    s += t * t;
  }
  return std::sqrt(s);
}

}  // namespace plv::frontend
