#pragma once
// Point measurement model (paper eqs. 6-7 and the appendix).
//
//   z = pi(p_f_in_C),  p_f_in_C = R_G_C^T (p_f_in_G - p_C_in_G),  pi(x, y, z) = (x/z, y/z)
//
// The residual is r = z_meas - h(x^); its Jacobians H satisfy r ~ H xi + n for the clone error xi
// = [th, p] in the filter's error form and the additive landmark error p_f = p_f^ + f.
// Jacobians are optional outputs (pass nullptr to skip), in the manner of manif.
#include "plv/estimator/so3.hpp"
#include "plv/estimator/state.hpp"

namespace plv {

/// Jacobian of the pinhole projection at a camera-frame point.
inline Mat<2, 3> projection_jacobian(const Vec3& p_in_C) {
  const double iz = 1.0 / p_in_C.z();
  Mat<2, 3> J;
  J << iz, 0.0, -p_in_C.x() * iz * iz, 0.0, iz, -p_in_C.y() * iz * iz;
  return J;
}

/// Residual of one normalised-plane point observation uv of landmark p_f_in_G seen from clone C.
/// H_clone (2x6, columns [th, p]) follows the error form; H_f (2x3) is for the additive landmark
/// error. Returns false when the point is not in front of the camera (depth <= 0).
inline bool point_residual(ErrorForm form, const CameraClone& C, const Vec3& p_f_in_G, const Vec2& uv, Vec2& r,
                           Mat<2, 6>* H_clone = nullptr, Mat<2, 3>* H_f = nullptr) {
  // p_f_in_C = R_G_C^T (p_f - p_C): component k is R_G_C's column k dotted with the offset.
  const Mat3& R = C.R_G_C;
  const Vec3 dp = p_f_in_G - C.p_C_in_G;
  const double z = R.col(2).dot(dp);
  if (!(z > 0.0)) return false;
  const double iz = 1.0 / z;
  const double u = R.col(0).dot(dp) * iz, v = R.col(1).dot(dp) * iz;
  r = Vec2(uv.x() - u, uv.y() - v);
  if (H_clone != nullptr || H_f != nullptr) {
    // JR = projection_jacobian(p_f_in_C) R_G_C^T: its rows are (R col 0 - u R col 2) / z and
    // (R col 1 - v R col 2) / z.
    const Vec3 j0 = iz * (R.col(0) - u * R.col(2));
    const Vec3 j1 = iz * (R.col(1) - v * R.col(2));
    if (H_clone != nullptr) {
      // Invariant: th enters through p_f x th (the clone position moves with the rotation error);
      // standard: only the camera-to-point vector rotates. JR [lever]x has rows (JR_i x lever)^T.
      const Vec3 lever = form == ErrorForm::kRightInvariant ? p_f_in_G : dp;
      H_clone->row(0) << j0.cross(lever).transpose(), -j0.transpose();
      H_clone->row(1) << j1.cross(lever).transpose(), -j1.transpose();
    }
    if (H_f != nullptr) {
      H_f->row(0) = j0.transpose();
      H_f->row(1) = j1.transpose();
    }
  }
  return true;
}

/// For the invariant landmark error of paper eq. 12, p_f = Exp(th_a) p_f^ + J_l(th_a) f, anchored at
/// clone a: the extra Jacobian of this observation's residual with respect to the anchor's th_a.
/// (The landmark Jacobian H_f is unchanged.) Used to check Proposition 1.
inline Mat<2, 3> point_anchor_rotation_jacobian(const CameraClone& C, const Vec3& p_f_in_G) {
  const Mat3 R_C_G = C.R_G_C.transpose();
  const Vec3 p_f_in_C = R_C_G * (p_f_in_G - C.p_C_in_G);
  return -projection_jacobian(p_f_in_C) * R_C_G * so3::hat(p_f_in_G);
}

}  // namespace plv
