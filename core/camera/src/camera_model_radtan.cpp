// The renderer's evaluation of the radial-tangential model (plv/camera/camera_model.hpp): the expanded
// polynomial with its Jacobian and the Newton inversion. Compiled without floating-point contraction
// (CMakeLists.txt), as the renderer is, so rendered images stay bit-identical on x86-64 and aarch64.
#include "plv/camera/camera_model.hpp"

#include <Eigen/LU>
#include <cmath>

namespace plv {

Eigen::Vector2d CameraModel::distort_radtan(const Eigen::Vector2d& xn, Eigen::Matrix2d* J) const {
  const double k1 = coeffs[0], k2 = coeffs[1], p1 = coeffs[2], p2 = coeffs[3];
  const double x = xn.x(), y = xn.y();
  const double r2 = x * x + y * y;
  const double s = 1.0 + k1 * r2 + k2 * r2 * r2;
  Eigen::Vector2d xd(s * x + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
                     s * y + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y);
  if (J != nullptr) {
    const double ds = k1 + 2.0 * k2 * r2;  // ds/dr2; dr2/dx = 2x, dr2/dy = 2y
    (*J)(0, 0) = s + 2.0 * x * x * ds + 2.0 * p1 * y + 6.0 * p2 * x;
    (*J)(0, 1) = 2.0 * x * y * ds + 2.0 * p1 * x + 2.0 * p2 * y;
    (*J)(1, 0) = 2.0 * x * y * ds + 2.0 * p1 * x + 2.0 * p2 * y;
    (*J)(1, 1) = s + 2.0 * y * y * ds + 6.0 * p1 * y + 2.0 * p2 * x;
  }
  return xd;
}

Eigen::Vector2d CameraModel::pixel_from_normalised_radtan(const Eigen::Vector2d& xn) const {
  const Eigen::Vector2d xd = distort_radtan(xn);
  return Eigen::Vector2d(fx * xd.x() + cx, fy * xd.y() + cy);
}

bool CameraModel::pixel_from_point(const Eigen::Vector3d& p_in_C, Eigen::Vector2d* px) const {
  if (!(p_in_C.z() > 1e-9)) return false;
  *px = pixel_from_normalised_radtan(p_in_C.head<2>() / p_in_C.z());
  return true;
}

bool CameraModel::normalised_from_pixel_newton(const Eigen::Vector2d& px, Eigen::Vector2d* xn,
                                               Eigen::Matrix2d* J) const {
  if (distortion != Distortion::kRadialTangential) return false;
  const Eigen::Vector2d xd((px.x() - cx) / fx, (px.y() - cy) / fy);
  Eigen::Vector2d x = xd;
  Eigen::Matrix2d Jd;
  for (int it = 0; it < 50; ++it) {
    const Eigen::Vector2d e = distort_radtan(x, &Jd) - xd;
    if (!e.allFinite()) return false;
    if (e.norm() < 1e-12) {
      *xn = x;
      if (J != nullptr) *J = Jd.inverse() * Eigen::Vector2d(1.0 / fx, 1.0 / fy).asDiagonal();
      return true;
    }
    const double det = Jd.determinant();
    if (!(std::abs(det) > 1e-9)) return false;
    x -= Jd.inverse() * e;
  }
  return false;
}

}  // namespace plv
