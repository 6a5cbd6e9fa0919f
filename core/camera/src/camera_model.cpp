#include "plv/camera/camera_model.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace plv {
namespace {

// Equidistant: theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8).
double theta_d_of(const std::array<double, 4>& k, double th) {
  const double t2 = th * th;
  return th * (1.0 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))));
}
double dtheta_d_of(const std::array<double, 4>& k, double th) {
  const double t2 = th * th;
  return 1.0 + t2 * (3.0 * k[0] + t2 * (5.0 * k[1] + t2 * (7.0 * k[2] + t2 * 9.0 * k[3])));
}

// Radial-tangential distortion and its 2x2 Jacobian.
Eigen::Vector2d radtan(const std::array<double, 4>& c, const Eigen::Vector2d& x, Eigen::Matrix2d* J) {
  const double k1 = c[0], k2 = c[1], p1 = c[2], p2 = c[3];
  const double u = x.x(), v = x.y();
  const double r2 = u * u + v * v;
  const double rad = 1.0 + r2 * (k1 + r2 * k2);
  const Eigen::Vector2d d(u * rad + 2.0 * p1 * u * v + p2 * (r2 + 2.0 * u * u),
                          v * rad + p1 * (r2 + 2.0 * v * v) + 2.0 * p2 * u * v);
  if (J) {
    const double drad = k1 + 2.0 * k2 * r2;  // d rad / d r2
    (*J)(0, 0) = rad + 2.0 * u * u * drad + 2.0 * p1 * v + 6.0 * p2 * u;
    (*J)(0, 1) = 2.0 * u * v * drad + 2.0 * p1 * u + 2.0 * p2 * v;
    (*J)(1, 0) = 2.0 * u * v * drad + 2.0 * p1 * u + 2.0 * p2 * v;
    (*J)(1, 1) = rad + 2.0 * v * v * drad + 6.0 * p1 * v + 2.0 * p2 * u;
  }
  return d;
}

}  // namespace

Eigen::Vector2d CameraModel::distort(const Eigen::Vector2d& xn) const {
  if (distortion == Distortion::kRadialTangential) return radtan(coeffs, xn, nullptr);
  const double r = xn.norm();
  if (r < 1e-12) return xn;
  const double th = std::atan(r);
  return xn * (theta_d_of(coeffs, th) / r);
}

Eigen::Vector2d CameraModel::pixel_from_normalised(const Eigen::Vector2d& xn) const {
  const Eigen::Vector2d d = distort(xn);
  return {fx * d.x() + cx, fy * d.y() + cy};
}

bool CameraModel::normalised_from_pixel(const Eigen::Vector2d& px, Eigen::Vector2d* xn) const {
  const Eigen::Vector2d xd((px.x() - cx) / fx, (px.y() - cy) / fy);
  if (!xd.allFinite()) return false;
  if (distortion == Distortion::kEquidistant) {
    const double td = xd.norm();
    if (td < 1e-12) {
      *xn = xd;
      return true;
    }
    double th = td;  // Newton on theta_d(theta) = td
    for (int it = 0; it < 20; ++it) {
      const double f = theta_d_of(coeffs, th) - td;
      const double df = dtheta_d_of(coeffs, th);
      if (std::abs(df) < 1e-9) return false;
      const double step = f / df;
      th -= step;
      if (std::abs(step) < 1e-12) break;
    }
    if (!(th >= 0.0 && th < 1.5607)) return false;  // beyond ~89.4 degrees
    if (std::abs(theta_d_of(coeffs, th) - td) > 1e-9) return false;
    *xn = xd * (std::tan(th) / td);
    return true;
  }
  // Radial-tangential: Gauss-Newton on distort(x) = xd, started at xd.
  Eigen::Vector2d x = xd;
  Eigen::Matrix2d J;
  for (int it = 0; it < 30; ++it) {
    const Eigen::Vector2d r = radtan(coeffs, x, &J) - xd;
    if (r.squaredNorm() < 1e-24) break;
    const double det = J.determinant();
    if (std::abs(det) < 1e-9) return false;
    x -= J.inverse() * r;
    if (!x.allFinite() || x.squaredNorm() > 1e4) return false;
  }
  if ((radtan(coeffs, x, nullptr) - xd).norm() > 1e-9) return false;
  // A solution where the distortion folds the plane over (det J <= 0) is the wrong branch.
  radtan(coeffs, x, &J);
  if (J.determinant() <= 0.0) return false;
  *xn = x;
  return true;
}

}  // namespace plv
