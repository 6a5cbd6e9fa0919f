#include "plv/sim/camera.hpp"

#include <algorithm>
#include <cmath>
#include "plv/estimator/types.hpp"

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
  constexpr double kDeg = kDegToRad;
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

namespace {

/// Liang-Barsky: restrict [t0, t1] to where p + t q satisfies lo <= coordinate <= hi.
bool clip_interval(double p, double q, double lo, double hi, double& t0, double& t1) {
  if (std::abs(q) < 1e-15) return p >= lo && p <= hi;
  double ta = (lo - p) / q, tb = (hi - p) / q;
  if (ta > tb) std::swap(ta, tb);
  t0 = std::max(t0, ta);
  t1 = std::min(t1, tb);
  return t0 <= t1;
}

}  // namespace

std::optional<SegmentImage> project_segment_if_visible(const CameraConfig& cam, const Mat3& R_G_C, const Vec3& p_C_in_G,
                                                       const Vec3& a_in_G, const Vec3& b_in_G, double min_length_px) {
  const Vec3 A = R_G_C.transpose() * (a_in_G - p_C_in_G);
  const Vec3 D = R_G_C.transpose() * (b_in_G - a_in_G);  // P(t) = A + t D, t in [0, 1]
  double t0 = 0.0, t1 = 1.0;
  // Depth: A.z + t D.z >= min_depth (the far side is unbounded).
  if (!clip_interval(A.z(), D.z(), cam.min_depth_m, 1e300, t0, t1)) return std::nullopt;
  // Range: |A + t D|^2 <= R^2, a quadratic in t.
  const double qa = D.squaredNorm(), qb = 2.0 * A.dot(D), qc = A.squaredNorm() - cam.max_range_m * cam.max_range_m;
  const double disc = qb * qb - 4.0 * qa * qc;
  if (!(qa > 0.0) || disc < 0.0) return std::nullopt;
  const double sq = std::sqrt(disc);
  t0 = std::max(t0, (-qb - sq) / (2.0 * qa));
  t1 = std::min(t1, (-qb + sq) / (2.0 * qa));
  if (!(t0 < t1)) return std::nullopt;
  // The image of the depth-clipped segment is the segment between the endpoints' images.
  const auto pixel = [&](double t) {
    const Vec3 P = A + t * D;
    return Vec2(cam.fx * P.x() / P.z() + cam.cx, cam.fy * P.y() / P.z() + cam.cy);
  };
  const Vec2 s = pixel(t0), e = pixel(t1);
  const Vec2 q = e - s;
  double u0 = 0.0, u1 = 1.0;
  if (!clip_interval(s.x(), q.x(), 0.0, static_cast<double>(cam.width - 1), u0, u1)) return std::nullopt;
  if (!clip_interval(s.y(), q.y(), 0.0, static_cast<double>(cam.height - 1), u0, u1)) return std::nullopt;
  const Vec2 ps = s + u0 * q, pe = s + u1 * q;
  if (!((pe - ps).norm() >= min_length_px)) return std::nullopt;
  SegmentImage out;
  out.uv_s = Vec2((ps.x() - cam.cx) / cam.fx, (ps.y() - cam.cy) / cam.fy);
  out.uv_e = Vec2((pe.x() - cam.cx) / cam.fx, (pe.y() - cam.cy) / cam.fy);
  return out;
}

}  // namespace plv::sim
