#pragma once
// The project's one monocular camera model (plv::camera, Eigen only): pinhole projection with
// radial-tangential (EuRoC / Kalibr "radtan", OpenCV's k1 k2 p1 p2) or equidistant (Kalibr
// "equidistant", Kannala-Brandt fisheye) distortion, and the camera-IMU extrinsics T_I_C (EuRoC's
// T_BS). The front end (core/frontend), the image-level simulator (core/render) and the VIO engine's
// calibration (core/vio) share it. Pixel coordinates follow OpenCV: (0, 0) is the centre of the top-left
// pixel. "Normalised" coordinates are undistorted x/z, y/z on the plane z = 1.
//
// Radial-tangential:
//   r2 = x^2 + y^2,  s = 1 + k1 r2 + k2 r2^2
//   x_d = s x + 2 p1 x y + p2 (r2 + 2 x^2),   y_d = s y + p1 (r2 + 2 y^2) + 2 p2 x y
//   u = fx x_d + cx,  v = fy y_d + cy
//
// Two families of methods evaluate it. They agree to rounding (~1e-16 relative, tests/render/
// test_against_frontend.cpp) but not to the bit, and each caller's outputs are kept bit-identical, so
// both stay:
//   - distort / pixel_from_normalised / normalised_from_pixel: the front end's (every measurement the
//     estimator gets goes through them); both distortion models; s in Horner form; Gauss-Newton
//     inversion with branch and convergence checks.
//   - distort_radtan / pixel_from_normalised_radtan / pixel_from_point / normalised_from_pixel_newton:
//     the renderer's (its per-pixel rays and their Jacobians); radial-tangential only (the other
//     distortion is refused by normalised_from_pixel_newton); s expanded as written above; compiled
//     without floating-point contraction (core/camera/CMakeLists.txt), as the renderer is.
#include <Eigen/Core>
#include <array>

namespace plv {

enum class Distortion { kRadialTangential, kEquidistant };

struct CameraModel {
  int width = 0, height = 0;              ///< [px] image size
  double fx = 0, fy = 0, cx = 0, cy = 0;  ///< [px] pinhole intrinsics
  Distortion distortion = Distortion::kRadialTangential;
  std::array<double, 4> coeffs{0, 0, 0, 0};             ///< radtan: k1 k2 p1 p2; equidistant: k1 k2 k3 k4
  Eigen::Matrix3d R_I_C = Eigen::Matrix3d::Identity();  ///< camera to IMU rotation (T_BS)
  Eigen::Vector3d p_C_in_I = Eigen::Vector3d::Zero();   ///< camera origin in the IMU frame

  // ---- the front end's evaluation ----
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

  // ---- the renderer's evaluation (radial-tangential) ----
  /// Normalised undistorted -> normalised distorted; J (optional) = d distorted / d undistorted.
  Eigen::Vector2d distort_radtan(const Eigen::Vector2d& xn, Eigen::Matrix2d* J = nullptr) const;
  /// Normalised undistorted -> pixel, through distort_radtan.
  Eigen::Vector2d pixel_from_normalised_radtan(const Eigen::Vector2d& xn) const;
  /// Camera-frame point -> pixel (through distort_radtan); false if the point is not in front (z <= 1e-9).
  bool pixel_from_point(const Eigen::Vector3d& p_in_C, Eigen::Vector2d* px) const;
  /// Pixel -> normalised undistorted by Newton iterations on distort_radtan; false if they do not
  /// converge to 1e-12 (outside the calibrated field of view) or the model is not radial-tangential.
  /// J (optional) = d xn / d px.
  bool normalised_from_pixel_newton(const Eigen::Vector2d& px, Eigen::Vector2d* xn, Eigen::Matrix2d* J = nullptr) const;
};

}  // namespace plv
