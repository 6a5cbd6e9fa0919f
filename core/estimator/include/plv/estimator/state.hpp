#pragma once
// Filter state: IMU state, camera clones, error-state layout and the two error representations.
// See docs/conventions.md and docs/estimator.md (paper eqs. 1-3 and 5).
#include <cstdint>

#include "plv/estimator/so3.hpp"
#include "plv/estimator/types.hpp"

namespace plv {

/// How the filter represents uncertainty.
///  kRightInvariant (paper eq. 5): R = Exp(xi_th) R^, v = Exp(xi_th) v^ + J_l(xi_th) xi_v,
///                                 p = Exp(xi_th) p^ + J_l(xi_th) xi_p, biases additive; clones alike.
///  kStandard (MSCKF):            R = Exp(d_th) R^, v = v^ + d_v, p = p^ + d_p, biases additive.
enum class ErrorForm : std::uint8_t { kRightInvariant, kStandard };

inline const char* to_string(ErrorForm f) { return f == ErrorForm::kRightInvariant ? "right-invariant" : "standard"; }

/// IMU state X_I (paper eq. 2). Frame I is the IMU, G the gravity-aligned global frame.
struct ImuState {
  TimeNs t_ns = 0;
  Mat3 R_G_I = Mat3::Identity();
  Vec3 v_I_in_G = Vec3::Zero();
  Vec3 p_I_in_G = Vec3::Zero();
  Vec3 b_g = Vec3::Zero();  ///< gyroscope bias [rad/s]
  Vec3 b_a = Vec3::Zero();  ///< accelerometer bias [m/s^2]
};

/// A camera clone X_C (paper eq. 3).
struct CameraClone {
  TimeNs t_ns = 0;
  Mat3 R_G_C = Mat3::Identity();
  Vec3 p_C_in_G = Vec3::Zero();
};

/// Rigid extrinsics T_I_C: maps camera-frame coordinates into the IMU frame.
struct Extrinsics {
  Mat3 R_I_C = Mat3::Identity();
  Vec3 p_C_in_I = Vec3::Zero();
};

/// Error-state layout. IMU block [th, v, p, b_g, b_a]; clone slot s at 15 + 6 s: [th, p].
namespace idx {
inline constexpr int kTh = 0;
inline constexpr int kVel = 3;
inline constexpr int kPos = 6;
inline constexpr int kBg = 9;
inline constexpr int kBa = 12;
inline constexpr int kImuDim = 15;
inline constexpr int kCloneDim = 6;
inline constexpr int clone(int slot) { return kImuDim + kCloneDim * slot; }
}  // namespace idx

/// Retraction for a rotation + translation pair under the given error form:
/// R <- Exp(dth) R; p <- Exp(dth) p + J_l(dth) dp (invariant) or p + dp (standard).
inline void retract_rt(ErrorForm form, const Vec3& dth, const Vec3& dp, Mat3& R, Vec3& p) {
  const Mat3 dR = so3::Exp(dth);
  R = so3::normalized(dR * R);
  if (form == ErrorForm::kRightInvariant) {
    p = dR * p + so3::Jl(dth) * dp;
  } else {
    p += dp;
  }
}

/// Apply a 15-dim IMU error-state correction.
inline void retract_imu(ErrorForm form, const Vec<15>& dx, ImuState& x) {
  const Vec3 dth = dx.segment<3>(idx::kTh);
  if (form == ErrorForm::kRightInvariant) {
    const Mat3 dR = so3::Exp(dth);
    const Mat3 J = so3::Jl(dth);
    x.v_I_in_G = dR * x.v_I_in_G + J * dx.segment<3>(idx::kVel);
    x.p_I_in_G = dR * x.p_I_in_G + J * dx.segment<3>(idx::kPos);
    x.R_G_I = so3::normalized(dR * x.R_G_I);
  } else {
    x.R_G_I = so3::normalized(so3::Exp(dth) * x.R_G_I);
    x.v_I_in_G += dx.segment<3>(idx::kVel);
    x.p_I_in_G += dx.segment<3>(idx::kPos);
  }
  x.b_g += dx.segment<3>(idx::kBg);
  x.b_a += dx.segment<3>(idx::kBa);
}

/// The error (th, p) that takes the estimate (R_est, p_est) to the truth (R_true, p_true) under
/// the given error form: the exact inverse of retract_rt. Used for NEES.
inline Vec6 pose_error(ErrorForm form, const Mat3& R_true, const Vec3& p_true, const Mat3& R_est, const Vec3& p_est) {
  Vec6 e;
  const Vec3 dth = so3::Log(R_true * R_est.transpose());
  e.head<3>() = dth;
  if (form == ErrorForm::kRightInvariant) {
    e.tail<3>() = so3::Jl_inv(dth) * (p_true - so3::Exp(dth) * p_est);
  } else {
    e.tail<3>() = p_true - p_est;
  }
  return e;
}

/// The full 15-dim IMU error (truth relative to estimate), the inverse of retract_imu.
inline Vec<15> imu_error(ErrorForm form, const ImuState& truth, const ImuState& est) {
  Vec<15> e;
  const Vec3 dth = so3::Log(truth.R_G_I * est.R_G_I.transpose());
  e.segment<3>(idx::kTh) = dth;
  if (form == ErrorForm::kRightInvariant) {
    const Mat3 Ji = so3::Jl_inv(dth);
    const Mat3 dR = so3::Exp(dth);
    e.segment<3>(idx::kVel) = Ji * (truth.v_I_in_G - dR * est.v_I_in_G);
    e.segment<3>(idx::kPos) = Ji * (truth.p_I_in_G - dR * est.p_I_in_G);
  } else {
    e.segment<3>(idx::kVel) = truth.v_I_in_G - est.v_I_in_G;
    e.segment<3>(idx::kPos) = truth.p_I_in_G - est.p_I_in_G;
  }
  e.segment<3>(idx::kBg) = truth.b_g - est.b_g;
  e.segment<3>(idx::kBa) = truth.b_a - est.b_a;
  return e;
}

}  // namespace plv
