#include "plv/frontend/evaluation.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include "plv/estimator/types.hpp"

namespace plv::frontend::eval {

void relative_pose(const CamPose& c1, const CamPose& c2, Eigen::Matrix3d* R21, Eigen::Vector3d* t21) {
  *R21 = c2.R_G_C.transpose() * c1.R_G_C;
  *t21 = c2.R_G_C.transpose() * (c1.p_C_in_G - c2.p_C_in_G);
}

double epipolar_distance_px(const Eigen::Vector2d& x1, const Eigen::Vector2d& x2, const Eigen::Matrix3d& R21,
                            const Eigen::Vector3d& t21, double f) {
  const Eigen::Vector3d l = t21.cross(R21 * x1.homogeneous());  // E x1 with E = [t]x R
  const double nrm = l.head<2>().norm();
  if (nrm < 1e-15) return 0.0;
  return f * std::abs(l.dot(x2.homogeneous())) / nrm;
}

double rotation_residual_px(const Eigen::Vector2d& x1, const Eigen::Vector2d& x2, const Eigen::Matrix3d& R21,
                            double f) {
  const Eigen::Vector3d r = R21 * x1.homogeneous();
  return f * (r.hnormalized() - x2).norm();
}

bool line_transfer_residual_px(const Eigen::Vector2d& a_s, const Eigen::Vector2d& a_e, const CamPose& ca,
                               const Eigen::Vector2d& b_s, const Eigen::Vector2d& b_e, const CamPose& cb,
                               const Eigen::Vector2d& c_s, const Eigen::Vector2d& c_e, const CamPose& cc, double f,
                               double min_plane_angle_deg, double* residual_px) {
  const Eigen::Vector3d na = (ca.R_G_C * a_s.homogeneous().cross(a_e.homogeneous())).normalized();
  const Eigen::Vector3d nc = (cc.R_G_C * c_s.homogeneous().cross(c_e.homogeneous())).normalized();
  const Eigen::Vector3d d = na.cross(nc);
  const double sin_min = std::sin(min_plane_angle_deg * kPi / 180.0);
  if (d.norm() < sin_min) return false;
  const double ha = na.dot(ca.p_C_in_G), hc = nc.dot(cc.p_C_in_G);
  const Eigen::Vector3d X0 = (ha * nc.cross(d) + hc * d.cross(na)) / d.squaredNorm();
  const Eigen::Vector3d nb = cb.R_G_C.transpose() * (X0 - cb.p_C_in_G).cross(d);  // plane of b, in C_b
  const double nrm = nb.head<2>().norm();
  if (nrm < 1e-15) return false;
  const double rs = std::abs(nb.dot(b_s.homogeneous())) / nrm;
  const double re = std::abs(nb.dot(b_e.homogeneous())) / nrm;
  *residual_px = f * std::max(rs, re);
  return true;
}

double line_rotation_residual_px(const Eigen::Vector2d& s1, const Eigen::Vector2d& e1, const Eigen::Vector2d& s2,
                                 const Eigen::Vector2d& e2, const Eigen::Matrix3d& R21, double f) {
  const Eigen::Vector3d n = R21 * s1.homogeneous().cross(e1.homogeneous());
  const double nrm = n.head<2>().norm();
  if (nrm < 1e-15) return 0.0;
  return f * std::max(std::abs(n.dot(s2.homogeneous())), std::abs(n.dot(e2.homogeneous()))) / nrm;
}

double axis_angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = std::min(1.0, std::abs(a.normalized().dot(b.normalized())));
  return std::acos(c) * 180.0 / kPi;
}

}  // namespace plv::frontend::eval
