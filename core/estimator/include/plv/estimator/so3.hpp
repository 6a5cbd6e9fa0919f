#pragma once
// SO(3) helpers: hat, Exp, Log, left Jacobian and the double integral Gamma2.
// Conventions (docs/conventions.md): Exp(phi) = I + sin|phi|/|phi| [phi]x + (1-cos|phi|)/|phi|^2 [phi]x^2,
// J_l(phi) = sum_k [phi]x^k/(k+1)!  (so that Exp(phi + dphi) ~ Exp(J_l dphi) Exp(phi)).
#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "plv/estimator/types.hpp"

namespace plv::so3 {

inline Mat3 hat(const Vec3& w) {
  Mat3 m;
  m << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return m;
}

inline Vec3 vee(const Mat3& m) { return Vec3(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1)) * 0.5; }

inline Mat3 Exp(const Vec3& phi) {
  const double theta2 = phi.squaredNorm();
  const Mat3 K = hat(phi);
  double a, b;
  if (theta2 < 1e-10) {
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  } else {
    const double theta = std::sqrt(theta2);
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  return Mat3::Identity() + a * K + b * K * K;
}

inline Vec3 Log(const Mat3& R) {
  // w = 2 sin(theta) a; theta from atan2 is well conditioned over the whole range.
  const Vec3 w(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  const double c = (R.trace() - 1.0) * 0.5;
  const double wn = w.norm();
  const double theta = std::atan2(0.5 * wn, c);
  if (theta < 1e-5) return 0.5 * (1.0 + theta * theta / 6.0) * w;
  if (kPi - theta > 1e-3) return (theta / wn) * w;
  // Near pi: (R + R^T)/2 - cos(theta) I = (1 - cos(theta)) a a^T; sign of a from w.
  const Mat3 B = 0.5 * (R + R.transpose()) - c * Mat3::Identity();
  int k = 0;
  B.diagonal().maxCoeff(&k);
  Vec3 a = B.col(k) / std::sqrt(std::max(B(k, k) * (1.0 - c), 1e-300));
  if (a.dot(w) < 0.0) a = -a;
  return theta * a.normalized();
}

/// Left Jacobian J_l(phi) = I + (1-cos t)/t^2 [phi]x + (t - sin t)/t^3 [phi]x^2.
inline Mat3 Jl(const Vec3& phi) {
  const double t2 = phi.squaredNorm();
  const Mat3 K = hat(phi);
  double a, b;
  if (t2 < 1e-8) {
    a = 0.5 - t2 / 24.0;
    b = 1.0 / 6.0 - t2 / 120.0;
  } else {
    const double t = std::sqrt(t2);
    a = (1.0 - std::cos(t)) / t2;
    b = (t - std::sin(t)) / (t2 * t);
  }
  return Mat3::Identity() + a * K + b * K * K;
}

/// Inverse of the left Jacobian.
inline Mat3 Jl_inv(const Vec3& phi) {
  const double t2 = phi.squaredNorm();
  const Mat3 K = hat(phi);
  double c;
  if (t2 < 1e-8) {
    c = 1.0 / 12.0 + t2 / 720.0;
  } else {
    const double t = std::sqrt(t2);
    c = 1.0 / t2 - (1.0 + std::cos(t)) / (2.0 * t * std::sin(t));
  }
  return Mat3::Identity() - 0.5 * K + c * K * K;
}

/// Right Jacobian J_r(phi) = J_l(-phi).
inline Mat3 Jr(const Vec3& phi) { return Jl(-phi); }

/// Gamma2(phi) = int_0^1 int_0^s Exp(u phi) du ds
///             = I/2 + (t - sin t)/t^3 [phi]x + (t^2 + 2 cos t - 2)/(2 t^4) [phi]x^2.
inline Mat3 Gamma2(const Vec3& phi) {
  const double t2 = phi.squaredNorm();
  const Mat3 K = hat(phi);
  double a, b;
  if (t2 < 1e-6) {
    a = 1.0 / 6.0 - t2 / 120.0;
    b = 1.0 / 24.0 - t2 / 720.0;
  } else {
    const double t = std::sqrt(t2);
    a = (t - std::sin(t)) / (t2 * t);
    b = (t2 + 2.0 * std::cos(t) - 2.0) / (2.0 * t2 * t2);
  }
  return 0.5 * Mat3::Identity() + a * K + b * K * K;
}

/// Re-orthonormalise a rotation matrix that accumulated round-off.
inline Mat3 normalized(const Mat3& R) { return Quat(R).normalized().toRotationMatrix(); }

}  // namespace plv::so3
