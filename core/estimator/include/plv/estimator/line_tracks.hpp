#pragma once
// Line observations and line tracks (same store as points).
#include "plv/estimator/point_tracks.hpp"

namespace plv {

/// A tracked line segment in the current frame: undistorted endpoints on the normalised plane and,
/// for a structural line, its vanishing point (the normalised image of its direction).
struct LineObservation {
  std::uint64_t track_id = 0;
  Vec2 uv_s = Vec2::Zero();
  Vec2 uv_e = Vec2::Zero();
  bool has_vp = false;
  Vec2 vp_uv = Vec2::Zero();
};

/// What a line track keeps per clone slot.
struct LineMeasurement {
  Vec2 uv_s = Vec2::Zero();
  Vec2 uv_e = Vec2::Zero();
  bool has_vp = false;
  Vec2 vp_uv = Vec2::Zero();
};

template <int N>
using LineTrack = Track<LineMeasurement, N>;

template <int N, int MaxTracks>
using LineTrackStore = TrackStore<LineTrack<N>, MaxTracks>;

}  // namespace plv
