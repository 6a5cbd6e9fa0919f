#pragma once
// The sensor boundary's messages -> the estimator's types: FramePacket -> the observation types
// (plv/estimator/point_tracks.hpp, line_tracks.hpp), and the drivers' IMU sample
// (plv::platform::ImuSample) -> the estimator's (plv::ImuSample). The dependency goes this way only: the
// estimator never includes the front end or the platform.
#include "plv/estimator/imu.hpp"
#include "plv/estimator/line_tracks.hpp"
#include "plv/estimator/point_tracks.hpp"
#include "plv/frontend/packet.hpp"
#include "plv/platform/sensor_source.hpp"

namespace plv::frontend {

/// The one conversion of an IMU sample from the boundary type (drivers -> rings -> engine) to the
/// estimator's: the same stamp and values (exact copies), as Eigen vectors; the sequence is dropped.
plv::ImuSample to_estimator(const plv::platform::ImuSample& s);

/// Writes up to `capacity` point observations; returns how many.
int to_point_observations(const FramePacket& pkt, PointObservation* out, int capacity);

/// Writes up to `capacity` line observations; returns how many. A line's VP is passed as
/// vp_uv = (d1/d3, d2/d3) with vp_sigma = sigma_rad (1 + |vp_uv|^2), and only when the VP's image is
/// within `max_vp_uv` of the centre (the estimator's plausibility bound; VPs nearly parallel to the
/// image plane have no usable normalised image).
int to_line_observations(const FramePacket& pkt, LineObservation* out, int capacity, double max_vp_uv = 20.0);

}  // namespace plv::frontend
