#pragma once
// 3D lines: Plücker coordinates L = (n, d) and the orthonormal representation (U, W) <-> (psi, phi)
// of paper eq. 27, with the globally- and locally-defined 4-DoF updates of eq. 31.
//
//   n = x × d for any point x on the line (normal of the plane through the line and the origin),
//   d the direction. L is homogeneous: (n, d) and (s n, s d) are the same line; |n|/|d| is the
//   line's distance from the origin.
//   U = [n/|n|, d/|d|, n×d/|n×d|] in SO(3),  W = [[cos phi, -sin phi], [sin phi, cos phi]],
//   cos phi = |n| / |L|, sin phi = |d| / |L|  (phi in (0, pi/2]).
#include <cmath>

#include "plv/estimator/so3.hpp"
#include "plv/estimator/types.hpp"

namespace plv {

struct PluckerLine {
  Vec3 n = Vec3::Zero();
  Vec3 d = Vec3::UnitZ();
};

struct OrthonormalLine {
  Mat3 U = Mat3::Identity();
  double phi = kPi / 4.0;
};

/// Which side the line-parameter error multiplies (eq. 31): global U = Exp(dpsi) U^, W = Exp(dphi) W^;
/// local U = U^ Exp(dpsi), W = W^ Exp(dphi). For W in SO(2) both are phi + dphi.
enum class LineErrorForm : std::uint8_t { kGlobal, kLocal };

inline PluckerLine line_from_points(const Vec3& a, const Vec3& b) {
  PluckerLine L;
  L.d = b - a;
  L.n = a.cross(b);  // = a × (b - a)
  return L;
}

/// The same line in frame C, given T_G_C = (R_G_C, p_C_in_G): n_C = R^T (n_G - p × d_G), d_C = R^T d_G.
inline PluckerLine line_to_camera(const PluckerLine& L_G, const Mat3& R_G_C, const Vec3& p_C_in_G) {
  PluckerLine L;
  L.n = R_G_C.transpose() * (L_G.n - p_C_in_G.cross(L_G.d));
  L.d = R_G_C.transpose() * L_G.d;
  return L;
}

/// Closest point of the line to the origin: (d × n) / |d|^2.
inline Vec3 line_closest_point(const PluckerLine& L) { return L.d.cross(L.n) / L.d.squaredNorm(); }

/// Orthonormal representation. Requires d != 0; a line through the origin (n = 0) gets an arbitrary
/// but valid first axis.
inline OrthonormalLine to_orthonormal(const PluckerLine& L) {
  OrthonormalLine o;
  const double nn = L.n.norm(), dn = L.d.norm();
  const Vec3 u2 = L.d / dn;
  Vec3 u1;
  if (nn > 1e-12 * dn) {
    u1 = L.n / nn;
  } else {
    u1 = u2.unitOrthogonal();
  }
  o.U.col(0) = u1;
  o.U.col(1) = u2;
  o.U.col(2) = u1.cross(u2);
  o.phi = std::atan2(dn, nn);
  return o;
}

/// Plücker coordinates with |L| = 1: n = cos(phi) u1, d = sin(phi) u2.
inline PluckerLine to_plucker(const OrthonormalLine& o) {
  PluckerLine L;
  L.n = std::cos(o.phi) * o.U.col(0);
  L.d = std::sin(o.phi) * o.U.col(1);
  return L;
}

/// Minimal parameters o = (psi, phi), psi = Log(U) (eq. 27).
inline Vec4 orthonormal_params(const OrthonormalLine& o) {
  Vec4 p;
  p.head<3>() = so3::Log(o.U);
  p(3) = o.phi;
  return p;
}

/// Apply a 4-DoF correction (dpsi, dphi) in the chosen error form.
inline OrthonormalLine retract_line(LineErrorForm form, const OrthonormalLine& o, const Vec4& delta) {
  OrthonormalLine r;
  const Mat3 dU = so3::Exp(delta.head<3>());
  r.U = form == LineErrorForm::kGlobal ? Mat3(dU * o.U) : Mat3(o.U * dU);
  r.phi = o.phi + delta(3);
  return r;
}

/// d(n, d)/d(dpsi, dphi) at the estimate, for the unit-norm Plücker coordinates of to_plucker():
/// columns 0..2 psi, 3 phi; rows 0..2 n, 3..5 d.
inline Mat<6, 4> plucker_jacobian(LineErrorForm form, const OrthonormalLine& o) {
  const double c = std::cos(o.phi), s = std::sin(o.phi);
  const Vec3 u1 = o.U.col(0), u2 = o.U.col(1);
  Mat<6, 4> J;
  if (form == LineErrorForm::kGlobal) {
    // u_i <- Exp(dpsi) u_i: du_i = -[u_i]x dpsi
    J.block<3, 3>(0, 0) = -c * so3::hat(u1);
    J.block<3, 3>(3, 0) = -s * so3::hat(u2);
  } else {
    // U <- U Exp(dpsi): du_i = U [dpsi]x e_i = -U [e_i]x dpsi
    J.block<3, 3>(0, 0) = -c * o.U * so3::hat(Vec3::UnitX());
    J.block<3, 3>(3, 0) = -s * o.U * so3::hat(Vec3::UnitY());
  }
  J.block<3, 1>(0, 3) = -s * u1;
  J.block<3, 1>(3, 3) = c * u2;
  return J;
}

/// A line's unit Plücker coordinates and, if asked for, their Jacobian w.r.t. the line error: what
/// the line and VP models need, computed once per line rather than once per view.
struct LineLinearization {
  PluckerLine L;
  Mat<6, 4> J_L = Mat<6, 4>::Zero();  ///< plucker_jacobian(form, o), when with_jacobian
  LineLinearization(LineErrorForm form, const OrthonormalLine& o, bool with_jacobian) : L(to_plucker(o)) {
    if (with_jacobian) J_L = plucker_jacobian(form, o);
  }
};

}  // namespace plv
