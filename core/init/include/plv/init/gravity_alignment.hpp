#pragma once
// The one gravity alignment of the initializers (docs/init.md): the attitude that maps the direction of
// gravity measured in the IMU frame onto its direction in G. Static initialization aligns the mean
// specific force (up) with +z; dynamic initialization aligns the gravity it estimated in I0 with
// gravity_in_G, then fixes the yaw itself (the heading of its most horizontal body axis).
#include "plv/estimator/types.hpp"

namespace plv::init {

/// The smallest rotation R with R dir_in_I = dir_in_G (both unit vectors), e.g. R_G_I from the measured
/// specific-force direction. Rodrigues with axis a x b: R = I + [v]x + [v]x^2 / (1 + c), v = a x b,
/// c = a . b (what Eigen's Quaternion::FromTwoVectors computes, without its SVD: ~25 s of compile time
/// per build); for a = -b every axis orthogonal to a gives a half turn R = 2 u u^T - I, one is chosen.
/// About the gravity direction it turns as little as possible: the yaw is what that gives, the caller
/// decides whether to keep it. Not re-orthonormalized (so3::normalized is the caller's).
Mat3 gravity_alignment(const Vec3& dir_in_I, const Vec3& dir_in_G);

}  // namespace plv::init
