#pragma once
// Zero-velocity pseudo-measurement (ZUPT) for a platform at rest (docs/estimator.md, "Zero-velocity
// update").
//
//   velocity:  z_v = 0 (at rest),                 h_v(x) = v_I_in_G,  r_v = -v^
//   gyro:      z_w = w_mean (mean gyro reading),  h_w(x) = b_g,       r_w = w_mean - b_g^
//              (no rotation: the gyro reads its bias; Earth rate, 7e-5 rad/s, is below the noise)
//
// Jacobians with respect to the 15-dim IMU error [th, v, p, b_g, b_a] (r ~ H xi + n):
//   invariant: v = Exp(th) v^ + J_l(th) xv ~ v^ - [v^]x th + xv   =>  H_v = [-[v^]x, I, 0, 0, 0]
//   standard:  v = v^ + dv                                        =>  H_v = [0, I, 0, 0, 0]
//   both:      b_g = b_g^ + d_bg                                  =>  H_w = [0, 0, 0, I, 0]
// Jacobians are optional outputs (nullptr skips them), as in the other models.
#include "plv/estimator/so3.hpp"
#include "plv/estimator/state.hpp"

namespace plv {

/// One zero-velocity measurement. Sigmas are standard deviations per axis.
struct ZuptMeasurement {
  double sigma_velocity_m_s = 0.01;  ///< at rest the true velocity is below this (vibration: mm/s)
  bool use_gyro = false;             ///< add the "gyro reads its bias" rows
  Vec3 gyro_mean_rad_s = Vec3::Zero();
  double sigma_gyro_rad_s = 1e-3;  ///< of the mean reading (white noise / sqrt(samples), or the spread)
};

/// Velocity rows: r = 0 - v^ with H (3x15) for the IMU error in the given form.
inline void zupt_velocity_residual(ErrorForm form, const ImuState& x, Vec3& r, Mat<3, 15>* H = nullptr) {
  r = -x.v_I_in_G;
  if (H == nullptr) return;
  H->setZero();
  H->block<3, 3>(0, idx::kVel).setIdentity();
  if (form == ErrorForm::kRightInvariant) H->block<3, 3>(0, idx::kTh) = -so3::hat(x.v_I_in_G);
}

/// Gyro rows: r = w_mean - b_g^ with H (3x15), the same in both error forms (biases are additive).
inline void zupt_gyro_residual(const ImuState& x, const Vec3& gyro_mean_rad_s, Vec3& r, Mat<3, 15>* H = nullptr) {
  r = gyro_mean_rad_s - x.b_g;
  if (H == nullptr) return;
  H->setZero();
  H->block<3, 3>(0, idx::kBg).setIdentity();
}

}  // namespace plv
