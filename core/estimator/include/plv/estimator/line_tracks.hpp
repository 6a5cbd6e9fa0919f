#pragma once
// Line observations and line tracks (same store as points).
#include <cmath>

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
  /// Standard deviation of vp_uv on the normalised plane; 0 = FilterConfig::vp_sigma_norm. A VP
  /// far from the image centre is uncertain in proportion: an angular error s maps to about
  /// s (1 + |vp_uv|^2) on the plane.
  double vp_sigma = 0.0;
};

/// What a line track keeps per clone slot.
struct LineMeasurement {
  Vec2 uv_s = Vec2::Zero();
  Vec2 uv_e = Vec2::Zero();
  bool has_vp = false;
  Vec2 vp_uv = Vec2::Zero();
  double vp_sigma = 0.0;
};

/// Endpoints finite, inside |u|,|v| <= 20 on the normalised plane (about 87 degrees off axis), not
/// coincident; a VP, when given, finite with a non-negative sigma.
inline bool is_valid(const LineObservation& o) {
  const bool vp_ok = !o.has_vp || (o.vp_uv.allFinite() && std::isfinite(o.vp_sigma) && o.vp_sigma >= 0.0);
  return vp_ok && is_plausible_image_point(o.uv_s) && is_plausible_image_point(o.uv_e) &&
         (o.uv_e - o.uv_s).squaredNorm() >= 1e-12;
}

inline LineMeasurement to_measurement(const LineObservation& o) {
  return LineMeasurement{o.uv_s, o.uv_e, o.has_vp, o.vp_uv, o.vp_sigma};
}

template <int N>
using LineTrack = Track<LineMeasurement, N>;

template <int N, int MaxTracks>
using LineTrackStore = TrackStore<LineTrack<N>, MaxTracks>;

}  // namespace plv
