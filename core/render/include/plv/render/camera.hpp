#pragma once
// The rendered camera: pinhole with radial-tangential distortion (Kalibr "radtan", OpenCV's k1 k2 p1 p2),
// the model of EuRoC's cam0 (mav0/cam0/sensor.yaml). Pixel coordinates follow OpenCV: (0, 0) is the
// centre of the top-left pixel. "Normalised" coordinates are undistorted x/z, y/z on the plane z = 1.
//   r2 = x^2 + y^2,  s = 1 + k1 r2 + k2 r2^2
//   x_d = s x + 2 p1 x y + p2 (r2 + 2 x^2),   y_d = s y + p1 (r2 + 2 y^2) + 2 p2 x y
//   u = fx x_d + cx,  v = fy y_d + cy
#include "plv/estimator/types.hpp"

namespace plv::render {

struct Camera {
  int width = 752, height = 480;                ///< [px]
  double fx = 458.654, fy = 457.296;            ///< [px] (EuRoC cam0)
  double cx = 367.215, cy = 248.375;            ///< [px]
  double k1 = -0.28340811, k2 = 0.07395907;     ///< radial
  double p1 = 0.00019359, p2 = 1.76187114e-05;  ///< tangential
  double rate_hz = 20.0;                        ///< frame rate
  Mat3 R_I_C = Mat3::Identity();                ///< camera to IMU rotation (EuRoC T_BS)
  Vec3 p_C_in_I = Vec3::Zero();                 ///< camera origin in the IMU frame (EuRoC T_BS)

  /// Normalised undistorted -> normalised distorted; J (optional) = d distorted / d undistorted.
  Vec2 distort(const Vec2& xn, Mat2* J = nullptr) const;
  /// Normalised undistorted -> pixel.
  Vec2 project_normalised(const Vec2& xn) const;
  /// Camera-frame point -> pixel; false if the point is not in front (z <= 1e-9).
  bool project(const Vec3& p_in_C, Vec2* px) const;
  /// Pixel -> normalised undistorted by Newton iterations on the distortion; false if they do not
  /// converge to 1e-12 (outside the calibrated field of view). J (optional) = d xn / d px.
  bool undistort(const Vec2& px, Vec2* xn, Mat2* J = nullptr) const;
};

/// EuRoC MAV cam0: the intrinsics, distortion and T_BS of mav0/cam0/sensor.yaml (facts of the dataset).
Camera euroc_cam0();

}  // namespace plv::render
