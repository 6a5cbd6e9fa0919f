#include "plv/render/camera.hpp"

#include <Eigen/SVD>
#include <cmath>

namespace plv::render {

Vec2 Camera::distort(const Vec2& xn, Mat2* J) const {
  const double x = xn.x(), y = xn.y();
  const double r2 = x * x + y * y;
  const double s = 1.0 + k1 * r2 + k2 * r2 * r2;
  Vec2 xd(s * x + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x), s * y + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y);
  if (J != nullptr) {
    const double ds = k1 + 2.0 * k2 * r2;  // ds/dr2; dr2/dx = 2x, dr2/dy = 2y
    (*J)(0, 0) = s + 2.0 * x * x * ds + 2.0 * p1 * y + 6.0 * p2 * x;
    (*J)(0, 1) = 2.0 * x * y * ds + 2.0 * p1 * x + 2.0 * p2 * y;
    (*J)(1, 0) = 2.0 * x * y * ds + 2.0 * p1 * x + 2.0 * p2 * y;
    (*J)(1, 1) = s + 2.0 * y * y * ds + 6.0 * p1 * y + 2.0 * p2 * x;
  }
  return xd;
}

Vec2 Camera::project_normalised(const Vec2& xn) const {
  const Vec2 xd = distort(xn);
  return Vec2(fx * xd.x() + cx, fy * xd.y() + cy);
}

bool Camera::project(const Vec3& p_in_C, Vec2* px) const {
  if (!(p_in_C.z() > 1e-9)) return false;
  *px = project_normalised(p_in_C.head<2>() / p_in_C.z());
  return true;
}

bool Camera::undistort(const Vec2& px, Vec2* xn, Mat2* J) const {
  const Vec2 xd((px.x() - cx) / fx, (px.y() - cy) / fy);
  Vec2 x = xd;
  Mat2 Jd;
  for (int it = 0; it < 50; ++it) {
    const Vec2 e = distort(x, &Jd) - xd;
    if (!e.allFinite()) return false;
    if (e.norm() < 1e-12) {
      *xn = x;
      if (J != nullptr) *J = Jd.inverse() * Vec2(1.0 / fx, 1.0 / fy).asDiagonal();
      return true;
    }
    const double det = Jd.determinant();
    if (!(std::abs(det) > 1e-9)) return false;
    x -= Jd.inverse() * e;
  }
  return false;
}

Camera euroc_cam0() {
  Camera c;  // the defaults are cam0's intrinsics and distortion
  // T_BS of mav0/cam0/sensor.yaml (row-major 4x4, camera to body = IMU).
  c.R_I_C << 0.0148655429818, -0.999880929698, 0.00414029679422,  //
      0.999557249008, 0.0149672133247, 0.025715529948,            //
      -0.0257744366974, 0.00375618835797, 0.999660727178;
  // The printed matrix is orthonormal to ~1e-12 only; use the nearest rotation (as the front end's
  // sensor.yaml reader does), so R_G_C stays a rotation.
  const Eigen::JacobiSVD<Mat3> svd(c.R_I_C, Eigen::ComputeFullU | Eigen::ComputeFullV);
  c.R_I_C = svd.matrixU() * svd.matrixV().transpose();
  c.p_C_in_I = Vec3(-0.0216401454975, -0.064676986768, 0.00981073058949);
  return c;
}

}  // namespace plv::render
