#pragma once
// Pinhole camera of the simulator: EuRoC cam0-like intrinsics (focal 458 px, 752 x 480 image), no
// distortion, so observations are produced directly as undistorted normalised coordinates (x/z, y/z).
#include <optional>

#include "plv/estimator/state.hpp"
#include "plv/estimator/types.hpp"

namespace plv::sim {

/// Camera-to-IMU mount T_I_C built from a forward-looking base (camera z = IMU x, camera x = -IMU y,
/// camera y = -IMU z) turned by yaw about IMU z (positive = to the left), then tilted by pitch about
/// the IMU y axis (positive = looking down), then rolled by roll about the optical axis.
Extrinsics make_camera_mount(double yaw_rad, double pitch_rad, double roll_rad, const Vec3& p_C_in_I);

/// The default mount (docs/simulation.md): looking forward, turned 15 deg into the turn (to the left of
/// the counter-clockwise motion), 5 deg down, rolled 2 deg; lens 10 cm ahead, 5 cm right, 8 cm above
/// the IMU. (An outward-looking camera sees only 0-13 of the 200 points: the outer wall is 1 m away.)
Extrinsics default_camera_mount();

struct CameraConfig {
  double fx = 458.0;  ///< [px] EuRoC cam0: fu 458.654, fv 457.296
  double fy = 458.0;
  double cx = 376.0;  ///< [px] image centre
  double cy = 240.0;
  int width = 752;  ///< [px] EuRoC cam0 resolution 752 x 480
  int height = 480;
  double max_range_m = 20.0;    ///< paper: landmarks within 20 m
  double min_depth_m = 0.2;     ///< "in front of the camera": depth along the optical axis at least this
  double pixel_sigma_px = 1.0;  ///< paper: 1 px feature noise
  Extrinsics T_I_C = default_camera_mount();

  /// Noise standard deviation on the normalised image plane (pixel sigma / focal length).
  double sigma_norm() const { return pixel_sigma_px / fx; }
};

/// Camera pose in G from the IMU pose and the mount.
void camera_pose(const Extrinsics& T_I_C, const Mat3& R_G_I, const Vec3& p_I_in_G, Mat3& R_G_C, Vec3& p_C_in_G);

/// Noise-free normalised coordinates of p_f_in_G if the point is visible: depth >= min_depth, range
/// <= max_range, and the pixel (fx x/z + cx, fy y/z + cy) inside [0, width) x [0, height).
std::optional<Vec2> project_if_visible(const CameraConfig& cam, const Mat3& R_G_C, const Vec3& p_C_in_G,
                                       const Vec3& p_f_in_G);

/// Visible part of the segment a_in_G..b_in_G: clipped to depth >= min_depth, to the range ball of
/// max_range and to the image rectangle (a projected segment is a segment); noise-free normalised
/// endpoints, or nothing if the visible part is shorter than min_length_px pixels.
struct SegmentImage {
  Vec2 uv_s = Vec2::Zero();
  Vec2 uv_e = Vec2::Zero();
};
std::optional<SegmentImage> project_segment_if_visible(const CameraConfig& cam, const Mat3& R_G_C, const Vec3& p_C_in_G,
                                                       const Vec3& a_in_G, const Vec3& b_in_G, double min_length_px);

}  // namespace plv::sim
