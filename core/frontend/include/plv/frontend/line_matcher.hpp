#pragma once
// Frame-to-frame line matching: for each current segment, the previous segments that pass the
// geometric gates (direction within max_angle_deg, both endpoints within max_perp_px of the previous
// segment's line, overlapping along it) compete by descriptor distance; a match needs distance below
// max_descriptor_distance, a ratio test against the second best, and to be mutual.
#include "plv/frontend/line_descriptor.hpp"
#include "plv/frontend/line_detector.hpp"

namespace plv::frontend {

struct LineMatcherConfig {
  double max_angle_deg = 8.0;            ///< directed angle between the segments
  double max_perp_px = 10.0;             ///< endpoint distance to the other segment's line (after the prediction)
  double min_overlap = 0.2;              ///< overlap along the line / shorter length
  float max_descriptor_distance = 0.6f;  ///< L2 (descriptors have unit norm)
  float ratio = 0.9f;                    ///< best / second-best distance
};

/// Most previous segments (live tracks, including ones missed in recent frames) one call compares.
inline constexpr int kMaxMatchPrev = 2 * kMaxLines;

/// The geometric gates alone: `prev` (predicted into the current frame) could be the same line as `cur`.
bool line_gates_pass(const Segment& prev, const Segment& cur, const LineMatcherConfig& cfg);

/// prev: previous-frame segments, already moved by any motion prediction; match[i] receives the
/// index of the previous segment matched to cur[i], or -1. Returns the number of matches.
/// n_prev <= kMaxMatchPrev, n_cur <= kMaxLines (more are ignored). prev_skip / cur_skip (nullable):
/// entries marked true take no part (their match stays as it was for cur). No heap.
int match_lines(const Segment* prev, const LineDescriptor* prev_desc, int n_prev, const Segment* cur,
                const LineDescriptor* cur_desc, int n_cur, const LineMatcherConfig& cfg, int* match,
                const bool* prev_skip = nullptr, const bool* cur_skip = nullptr);

}  // namespace plv::frontend
