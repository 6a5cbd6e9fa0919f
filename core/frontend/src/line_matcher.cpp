#include "plv/frontend/line_matcher.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include "plv/estimator/types.hpp"

namespace plv::frontend {
namespace {

struct Geo {
  Eigen::Vector2d s, d, n;  // start, unit direction, left normal
  double len;
};

Geo geo(const Segment& g) {
  Geo o;
  o.s = g.s;
  const Eigen::Vector2d de = g.e - g.s;
  o.len = de.norm();
  o.d = o.len > 0 ? Eigen::Vector2d(de / o.len) : Eigen::Vector2d(1, 0);
  o.n = Eigen::Vector2d(-o.d.y(), o.d.x());
  return o;
}

bool gates(const Geo& p, const Geo& c, double cos_max, const LineMatcherConfig& cfg) {
  if (p.d.dot(c.d) < cos_max) return false;  // directed: LSD orients by the gradient
  const Eigen::Vector2d ce = c.s + c.len * c.d;
  if (std::abs(p.n.dot(c.s - p.s)) > cfg.max_perp_px || std::abs(p.n.dot(ce - p.s)) > cfg.max_perp_px) return false;
  // Overlap of c's projection onto p's line with p itself.
  const double a = p.d.dot(c.s - p.s), b = p.d.dot(ce - p.s);
  const double lo = std::max(0.0, std::min(a, b)), hi = std::min(p.len, std::max(a, b));
  const double shorter = std::min(p.len, std::abs(b - a));
  return shorter > 0.0 && (hi - lo) >= cfg.min_overlap * shorter;
}

}  // namespace

bool line_gates_pass(const Segment& prev, const Segment& cur, const LineMatcherConfig& cfg) {
  const double cos_max = std::cos(cfg.max_angle_deg * kPi / 180.0);
  return gates(geo(prev), geo(cur), cos_max, cfg);
}

int match_lines(const Segment* prev, const LineDescriptor* prev_desc, int n_prev, const Segment* cur,
                const LineDescriptor* cur_desc, int n_cur, const LineMatcherConfig& cfg, int* match,
                const bool* prev_skip, const bool* cur_skip) {
  n_prev = std::min(n_prev, kMaxMatchPrev);
  n_cur = std::min(n_cur, kMaxLines);
  const double cos_max = std::cos(cfg.max_angle_deg * kPi / 180.0);
  // Best current candidate for every previous segment (for the mutual check).
  std::array<int, kMaxMatchPrev> best_cur_of_prev;
  std::array<float, kMaxMatchPrev> best_cur_dist;
  best_cur_of_prev.fill(-1);
  best_cur_dist.fill(3.0f);
  std::array<int, kMaxLines> best_prev;
  best_prev.fill(-1);
  std::array<Geo, kMaxMatchPrev> gp;
  std::array<Geo, kMaxLines> gc;
  for (int j = 0; j < n_prev; ++j) gp[j] = geo(prev[j]);
  for (int i = 0; i < n_cur; ++i) gc[i] = geo(cur[i]);
  for (int i = 0; i < n_cur; ++i) {
    if (cur_skip != nullptr && cur_skip[i]) continue;
    match[i] = -1;
    float d1 = 3.0f, d2 = 3.0f;
    int j1 = -1;
    for (int j = 0; j < n_prev; ++j) {
      if (prev_skip != nullptr && prev_skip[j]) continue;
      if (!gates(gp[j], gc[i], cos_max, cfg)) continue;
      const float d = descriptor_distance(prev_desc[j], cur_desc[i]);
      if (d < best_cur_dist[j]) {
        best_cur_dist[j] = d;
        best_cur_of_prev[j] = i;
      }
      if (d < d1) {
        d2 = d1;
        d1 = d;
        j1 = j;
      } else if (d < d2) {
        d2 = d;
      }
    }
    if (j1 >= 0 && d1 <= cfg.max_descriptor_distance && d1 < cfg.ratio * d2) best_prev[i] = j1;
  }
  int n = 0;
  for (int i = 0; i < n_cur; ++i) {
    if (cur_skip != nullptr && cur_skip[i]) continue;
    const int j = best_prev[i];
    if (j >= 0 && best_cur_of_prev[j] == i) {
      match[i] = j;
      ++n;
    }
  }
  return n;
}

}  // namespace plv::frontend
