#pragma once
// Monocular camera model: pinhole projection with radial-tangential (EuRoC / Kalibr "radtan") or
// equidistant (Kalibr "equidistant", Kannala-Brandt fisheye) distortion, and the camera-IMU
// extrinsics T_I_C (EuRoC's T_BS). Pixel coordinates follow OpenCV: (0, 0) is the centre of the
// top-left pixel. "Normalised" coordinates are undistorted x/z, y/z on the plane z = 1.
#include <Eigen/Core>
#include <array>

namespace plv::frontend {

enum class Distortion { kRadialTangential, kEquidistant };

struct CameraModel {
  int width = 0, height = 0;              ///< [px] image size
  double fx = 0, fy = 0, cx = 0, cy = 0;  ///< [px] pinhole intrinsics
  Distortion distortion = Distortion::kRadialTangential;
  std::array<double, 4> coeffs{0, 0, 0, 0};             ///< radtan: k1 k2 p1 p2; equidistant: k1 k2 k3 k4
  Eigen::Matrix3d R_I_C = Eigen::Matrix3d::Identity();  ///< camera to IMU rotation (T_BS)
  Eigen::Vector3d p_C_in_I = Eigen::Vector3d::Zero();   ///< camera origin in the IMU frame

  /// Normalised undistorted -> normalised distorted coordinates (the distortion function).
  Eigen::Vector2d distort(const Eigen::Vector2d& xn) const;
  /// Normalised undistorted -> pixel.
  Eigen::Vector2d pixel_from_normalised(const Eigen::Vector2d& xn) const;
  /// Pixel -> normalised undistorted, inverting the distortion iteratively. Returns false when the
  /// inversion does not converge (far outside the calibrated field of view); *xn is then unchanged.
  bool normalised_from_pixel(const Eigen::Vector2d& px, Eigen::Vector2d* xn) const;
  /// Mean focal length [px], to turn normalised distances into pixels.
  double focal() const { return 0.5 * (fx + fy); }
  /// Whether a pixel lies inside the image with `margin` pixels to spare.
  bool in_image(const Eigen::Vector2d& px, double margin = 0.0) const {
    return px.x() >= margin && px.y() >= margin && px.x() <= width - 1 - margin && px.y() <= height - 1 - margin;
  }
};

}  // namespace plv::frontend
