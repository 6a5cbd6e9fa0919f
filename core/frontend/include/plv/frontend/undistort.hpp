#pragma once
// Undistortion of tracked points and of line-segment endpoints into normalised coordinates.
// Segments are detected on the distorted image and only their endpoints are undistorted: a straight
// 3D line images as a slightly curved segment, and the detector splits strongly curved ones, so the
// chord between the undistorted endpoints is the segment's line on the normalised plane.
#include <Eigen/Core>

#include "plv/camera/camera_model.hpp"

namespace plv::frontend {

/// Undistort n pixels (x, y interleaved floats, as cv::Point2f) into xn[0..n). ok[i] says whether the
/// inversion converged; failed entries of xn are left at zero.
void undistort_points(const CameraModel& cam, const float* px_xy, int n, Eigen::Vector2d* xn, bool* ok);

/// Undistort a segment's two endpoints. Returns false if either endpoint fails or they coincide.
bool undistort_segment(const CameraModel& cam, const Eigen::Vector2d& px_s, const Eigen::Vector2d& px_e,
                       Eigen::Vector2d* uv_s, Eigen::Vector2d* uv_e);

}  // namespace plv::frontend
