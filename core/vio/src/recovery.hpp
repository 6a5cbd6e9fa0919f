#pragma once
// Recovery after a reset (docs/init.md, "Recovery"): the re-initialized state is moved into the frame of
// the trajectory before the reset, so the output remains one trajectory. Position and yaw carry over
// from the last pose marked ok; tilt, velocity and biases are the new initializer's.
#include <cmath>

#include "plv/estimator/config.hpp"
#include "plv/estimator/so3.hpp"
#include "plv/estimator/state.hpp"

namespace plv::vio {

/// The body axis whose heading defines yaw for R: the most horizontal one (smallest |z| of its column),
/// as the dynamic initializer's yaw gauge (EuRoC's IMU x points up).
inline int yaw_axis_of(const Mat3& R_G_I) {
  int j = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(R_G_I(2, k)) < std::abs(R_G_I(2, j))) j = k;
  }
  return j;
}

inline double heading_of(const Mat3& R_G_I, int axis) { return std::atan2(R_G_I(1, axis), R_G_I(0, axis)); }

/// Rotates x0 (a fresh start with its own yaw gauge and p = 0) about G's z so that its heading equals
/// R_anchor's and translates it to p_anchor; P0 (15x15, [th, v, p, b_g, b_a] in `form`) is mapped by the
/// same transformation to first order: th, v, p rotate (th is a global perturbation in both forms); the
/// invariant position error gains [p]x R_z th (its translation dependence).
inline void carry_over(const Mat3& R_anchor, const Vec3& p_anchor, ErrorForm form, ImuState* x0, Mat<15, 15>* P0) {
  const int j = yaw_axis_of(x0->R_G_I);
  const double dpsi = heading_of(R_anchor, j) - heading_of(x0->R_G_I, j);
  const Mat3 Rz = so3::Exp(Vec3(0, 0, dpsi));
  x0->R_G_I = so3::normalized(Rz * x0->R_G_I);
  x0->v_I_in_G = Rz * x0->v_I_in_G;
  const Vec3 t = p_anchor - Rz * x0->p_I_in_G;
  x0->p_I_in_G = Rz * x0->p_I_in_G + t;
  Mat<15, 15> J = Mat<15, 15>::Identity();
  J.block<3, 3>(0, 0) = Rz;
  J.block<3, 3>(3, 3) = Rz;
  J.block<3, 3>(6, 6) = Rz;
  if (form == ErrorForm::kRightInvariant) J.block<3, 3>(6, 0) = so3::hat(t) * Rz;
  *P0 = J * (*P0) * J.transpose();
  *P0 = 0.5 * (*P0 + P0->transpose());
}

}  // namespace plv::vio
