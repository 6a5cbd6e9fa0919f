#pragma once
// FramePacket -> the estimator's observation types (plv/estimator/point_tracks.hpp, line_tracks.hpp).
// The dependency goes this way only: the estimator never includes the front end.
#include "plv/estimator/line_tracks.hpp"
#include "plv/estimator/point_tracks.hpp"
#include "plv/frontend/packet.hpp"

namespace plv::frontend {

/// Writes up to `capacity` point observations; returns how many.
int to_point_observations(const FramePacket& pkt, PointObservation* out, int capacity);

/// Writes up to `capacity` line observations; returns how many. A line's VP is passed as
/// vp_uv = (d1/d3, d2/d3) with vp_sigma = sigma_rad (1 + |vp_uv|^2), and only when the VP's image is
/// within `max_vp_uv` of the centre (the estimator's plausibility bound; VPs nearly parallel to the
/// image plane have no usable normalised image).
int to_line_observations(const FramePacket& pkt, LineObservation* out, int capacity, double max_vp_uv = 20.0);

}  // namespace plv::frontend
