#include "plv/frontend/line_tracker.hpp"

#include <Eigen/Geometry>
#include <algorithm>

namespace plv::frontend {

LineTracker::LineTracker(const CameraModel& cam, const LineTrackerConfig& cfg) : cam_(cam), cfg_(cfg) {
  cfg_.max_lines = std::clamp(cfg_.max_lines, 1, kMaxLines);
  cfg_.max_misses = std::max(0, cfg_.max_misses);
}

Eigen::Vector2d LineTracker::rotate_pixel(const Eigen::Vector2d& px, const Eigen::Matrix3d& R) const {
  Eigen::Vector2d xn;
  if (!cam_.normalised_from_pixel(px, &xn)) return px;
  const Eigen::Vector3d r = R * xn.homogeneous();
  if (r.z() < 1e-6) return px;
  return cam_.pixel_from_normalised(r.hnormalized());
}

int LineTracker::update(const Segment* cur, const LineDescriptor* desc, int n, const Eigen::Matrix3d* R_cur_prev) {
  n = std::clamp(n, 0, kMaxLines);
  // 0. Every live track moved into this frame.
  if (R_cur_prev != nullptr) {
    for (int t = 0; t < num_tracks_; ++t) {
      Segment& g = seg_[t];
      g.s = rotate_pixel(g.s, *R_cur_prev);
      g.e = rotate_pixel(g.e, *R_cur_prev);
      g.length = (g.e - g.s).norm();
    }
  }
  // 1. Matching with the ratio test.
  match_lines(seg_.data(), desc_.data(), num_tracks_, cur, desc, n, cfg_.matcher, match_.data());
  // 2. The leftovers once more: no ratio test, a looser descriptor bound, tighter gates.
  std::fill(track_used_.begin(), track_used_.begin() + num_tracks_, false);
  int n_first = 0;
  for (int i = 0; i < n; ++i) {
    cur_done_[i] = match_[i] >= 0;
    if (cur_done_[i]) {
      track_used_[match_[i]] = true;
      ++n_first;
    }
  }
  num_rematched_ = 0;
  if (n_first < n && n_first < num_tracks_) {
    LineMatcherConfig loose = cfg_.matcher;
    loose.ratio = 1.0f;
    loose.max_descriptor_distance = cfg_.rematch_descriptor_distance;
    loose.max_perp_px = std::min(loose.max_perp_px, cfg_.rematch_perp_px);
    loose.max_angle_deg = std::min(loose.max_angle_deg, cfg_.rematch_angle_deg);
    num_rematched_ = match_lines(seg_.data(), desc_.data(), num_tracks_, cur, desc, n, loose, match_.data(),
                                 track_used_.data(), cur_done_.data());
  }
  // 3. Outputs: matched segments first (longest first), their tracks updated in place; then the
  //    unmatched ones up to the cap, which become new tracks.
  num_out_ = 0;
  num_revived_ = 0;
  int num_new = 0;
  std::fill(track_used_.begin(), track_used_.begin() + num_tracks_, false);
  for (int i = 0; i < n && num_out_ < cfg_.max_lines; ++i) {
    const int t = match_[i];
    if (t < 0) continue;
    TrackedLine& o = out_[num_out_++];
    o.index = i;
    o.id = id_[t];
    o.age = ++age_[t];
    o.gap = misses_[t];
    num_revived_ += misses_[t] > 0;
    seg_[t] = cur[i];
    desc_[t] = desc[i];
    misses_[t] = 0;
    track_used_[t] = true;
  }
  const int n_matched_out = num_out_;
  for (int i = 0; i < n && num_out_ < cfg_.max_lines; ++i) {
    if (match_[i] >= 0) continue;
    new_index_[num_new++] = i;
    TrackedLine& o = out_[num_out_++];
    o.index = i;
    o.id = next_id_++;
    o.age = 1;
    o.gap = 0;
  }
  // 4. Tracks not observed: one more miss; removed beyond max_misses or when a new track
  //    duplicates them. Compaction keeps the order.
  int m = 0;
  for (int t = 0; t < num_tracks_; ++t) {
    bool keep = track_used_[t];
    if (!keep && misses_[t] + 1 <= cfg_.max_misses) {
      keep = true;
      for (int k = 0; k < num_new && keep; ++k) keep = !line_gates_pass(seg_[t], cur[new_index_[k]], cfg_.matcher);
      ++misses_[t];
    }
    if (!keep) continue;
    if (m != t) {
      seg_[m] = seg_[t];
      desc_[m] = desc_[t];
      id_[m] = id_[t];
      age_[m] = age_[t];
      misses_[m] = misses_[t];
    }
    ++m;
  }
  // Room for the new tracks: observed + new <= kMaxLines <= kMaxLineTracks, so dropping missed
  // tracks (the oldest misses first: they are the least likely to come back) always makes enough.
  for (int miss = cfg_.max_misses; miss >= 1 && m + num_new > kMaxLineTracks; --miss) {
    int w = 0;
    for (int t = 0; t < m; ++t) {
      if (misses_[t] == miss && m - (t - w) + num_new > kMaxLineTracks) continue;  // dropped
      if (w != t) {
        seg_[w] = seg_[t];
        desc_[w] = desc_[t];
        id_[w] = id_[t];
        age_[w] = age_[t];
        misses_[w] = misses_[t];
      }
      ++w;
    }
    m = w;
  }
  for (int k = 0; k < num_new; ++k) {
    const int i = new_index_[k];
    seg_[m] = cur[i];
    desc_[m] = desc[i];
    id_[m] = out_[n_matched_out + k].id;
    age_[m] = 1;
    misses_[m] = 0;
    ++m;
  }
  num_tracks_ = m;
  return num_out_;
}

}  // namespace plv::frontend
