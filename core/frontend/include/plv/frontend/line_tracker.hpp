#pragma once
// Line tracks over frames. Every live track keeps its last observed segment (moved into each new
// frame by the rotation prior, endpoints through the camera model), its last descriptor, its id and
// how many frames it has been observed in. Per frame:
//   1. match the current segments to all live tracks (gates + descriptor, ratio test, mutual best);
//   2. match what is left over once more without the ratio test, with a looser descriptor bound but
//      tighter geometric gates (two tracks on one physical line, or one line split differently, make
//      the ratio test fail; a neighbouring parallel edge must not take over the track);
//   3. output the matched segments, then the longest unmatched ones up to max_lines, which start
//      new tracks; a live track that the new one duplicates (same gates) is retired;
//   4. a track missed in a frame lives on for max_misses frames (LSD drops a line now and then
//      under blur or low contrast), then is removed.
// Capacities are compile-time (kMaxLineTracks); no heap after construction.
#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "plv/camera/camera_model.hpp"
#include "plv/frontend/line_descriptor.hpp"
#include "plv/frontend/line_matcher.hpp"

namespace plv::frontend {

inline constexpr int kMaxLineTracks = kMaxMatchPrev;  ///< live tracks, observed or recently missed

struct LineTrackerConfig {
  LineMatcherConfig matcher;
  float rematch_descriptor_distance = 0.75f;  ///< step 2's bound (no ratio test there) ...
  double rematch_perp_px = 6.0;               ///< ... and its tighter gates on endpoint distance ...
  double rematch_angle_deg = 4.0;             ///< ... and angle
  int max_misses = 3;                         ///< frames a track may go unobserved before removal
  int max_lines = 100;                        ///< output lines per frame (<= kMaxLines)
};

/// One output line of a frame: which current segment, its track id and observation count.
struct TrackedLine {
  int index = -1;  ///< into the current segments passed to update()
  std::uint64_t id = 0;
  int age = 1;  ///< frames the track has been observed in, including this one
  int gap = 0;  ///< frames missed since its previous observation (0: seen in the previous frame)
};

class LineTracker {
 public:
  LineTracker(const CameraModel& cam, const LineTrackerConfig& cfg);

  /// cur/desc: this frame's segments (full-resolution distorted pixels, longest first as the
  /// detector gives them) and descriptors, n <= kMaxLines. R_cur_prev (nullable): rotation from the
  /// previous camera frame into this one. Returns the number of outputs (see out()).
  int update(const Segment* cur, const LineDescriptor* desc, int n, const Eigen::Matrix3d* R_cur_prev);

  const TrackedLine* out() const { return out_.data(); }
  int num_out() const { return num_out_; }
  int num_live() const { return num_tracks_; }
  int num_rematched() const { return num_rematched_; }  ///< matched in step 2 in the last frame
  int num_revived() const { return num_revived_; }      ///< matched after a miss in the last frame

 private:
  Eigen::Vector2d rotate_pixel(const Eigen::Vector2d& px, const Eigen::Matrix3d& R) const;

  CameraModel cam_;
  LineTrackerConfig cfg_;
  // Live tracks (parallel arrays): last observation moved into the latest frame by the priors, its
  // descriptor, id, observations and consecutive misses.
  int num_tracks_ = 0;
  std::array<Segment, kMaxLineTracks> seg_;
  std::array<LineDescriptor, kMaxLineTracks> desc_;
  std::array<std::uint64_t, kMaxLineTracks> id_{};
  std::array<int, kMaxLineTracks> age_{}, misses_{};
  std::uint64_t next_id_ = 1;
  // Scratch.
  std::array<int, kMaxLines> match_{}, new_index_{};
  std::array<bool, kMaxLines> cur_done_{};
  std::array<bool, kMaxLineTracks> track_used_{};
  std::array<TrackedLine, kMaxLines> out_;
  int num_out_ = 0, num_rematched_ = 0, num_revived_ = 0;
};

}  // namespace plv::frontend
