#include "plv/sim/camera.hpp"

#include <cmath>

namespace plv::sim {

Extrinsics make_camera_mount(double yaw_rad, double pitch_rad, double roll_rad, const Vec3& p_C_in_I) {
  Mat3 base;  // columns: camera x, y, z axes expressed in I
  base.col(0) = Vec3(0.0, -1.0, 0.0);
  base.col(1) = Vec3(0.0, 0.0, -1.0);
  base.col(2) = Vec3(1.0, 0.0, 0.0);
  const Mat3 yaw = so3::Exp(Vec3(0.0, 0.0, yaw_rad));
  const Mat3 pitch = so3::Exp(Vec3(0.0, pitch_rad, 0.0));
  const Mat3 roll = so3::Exp(Vec3(0.0, 0.0, roll_rad));  // about the camera's own z (optical) axis
  Extrinsics T;
  T.R_I_C = so3::normalized(yaw * pitch * base * roll);
  T.p_C_in_I = p_C_in_I;
  return T;
}

Extrinsics default_camera_mount() {
  constexpr double kDeg = 3.141592653589793238463 / 180.0;
  return make_camera_mount(15.0 * kDeg, 5.0 * kDeg, 2.0 * kDeg, Vec3(0.10, -0.05, 0.08));
}

void camera_pose(const Extrinsics& T_I_C, const Mat3& R_G_I, const Vec3& p_I_in_G, Mat3& R_G_C, Vec3& p_C_in_G) {
  R_G_C = R_G_I * T_I_C.R_I_C;
  p_C_in_G = p_I_in_G + R_G_I * T_I_C.p_C_in_I;
}

std::optional<Vec2> project_if_visible(const CameraConfig& cam, const Mat3& R_G_C, const Vec3& p_C_in_G,
                                       const Vec3& p_f_in_G) {
  const Vec3 d_G = p_f_in_G - p_C_in_G;
  if (d_G.norm() > cam.max_range_m) return std::nullopt;
  const Vec3 p_f_in_C = R_G_C.transpose() * d_G;
  if (!(p_f_in_C.z() >= cam.min_depth_m)) return std::nullopt;
  const Vec2 uv(p_f_in_C.x() / p_f_in_C.z(), p_f_in_C.y() / p_f_in_C.z());
  const double u = cam.fx * uv.x() + cam.cx;
  const double v = cam.fy * uv.y() + cam.cy;
  if (!(u >= 0.0 && u < static_cast<double>(cam.width) && v >= 0.0 && v < static_cast<double>(cam.height))) {
    return std::nullopt;
  }
  return uv;
}

}  // namespace plv::sim
