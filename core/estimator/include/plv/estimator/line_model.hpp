#pragma once
// Line measurement model (paper eq. 10 and eq. 29).
//
// The line projects to l = n_C on the normalised image plane (n_C = R_G_C^T (n - p_C × d)); the
// measurement is a detected segment with endpoints p_s, p_e (normalised, homogeneous), and
//   h(x, o) = [p_s^T l, p_e^T l] / sqrt(l1^2 + l2^2),   r = 0 - h  (the endpoint-to-line distances).
// H_clone (2x6, [th, p]) follows the clone error form; H_line (2x4, [dpsi, dphi]) the line error form.
#include "plv/estimator/line_geometry.hpp"
#include "plv/estimator/state.hpp"

namespace plv {

/// J_L = dh/dl (eq. 29).
inline Mat<2, 3> line_projection_jacobian(const Vec3& l, const Vec3& ps, const Vec3& pe) {
  const double l12 = std::sqrt(l(0) * l(0) + l(1) * l(1));
  const double l12_3 = l12 * l12 * l12;
  Mat<2, 3> J;
  J << ps(0) / l12 - l(0) * ps.dot(l) / l12_3, ps(1) / l12 - l(1) * ps.dot(l) / l12_3, 1.0 / l12,
      pe(0) / l12 - l(0) * pe.dot(l) / l12_3, pe(1) / l12 - l(1) * pe.dot(l) / l12_3, 1.0 / l12;
  return J;
}

/// Residual of one segment observation (endpoints uv_s, uv_e on the normalised plane) of the line
/// lin (H_line needs lin's Jacobian) seen from clone C. Returns false if the line's image is
/// degenerate (passes through the centre).
inline bool line_residual(ErrorForm form, const CameraClone& C, const LineLinearization& lin, const Vec2& uv_s,
                          const Vec2& uv_e, Vec2& r, Mat<2, 6>* H_clone = nullptr, Mat<2, 4>* H_line = nullptr) {
  const PluckerLine& L = lin.L;
  const Mat3& R = C.R_G_C;
  const Vec3& p = C.p_C_in_G;
  const Vec3 m = L.n - p.cross(L.d);
  // l = R_G_C^T m: component k is R_G_C's column k dotted with m.
  const Vec3 l(R.col(0).dot(m), R.col(1).dot(m), R.col(2).dot(m));
  const double l12 = std::sqrt(l(0) * l(0) + l(1) * l(1));
  if (!(l12 > 1e-12 * (1.0 + std::abs(l(2))))) return false;
  const double ds = uv_s.x() * l(0) + uv_s.y() * l(1) + l(2);
  const double de = uv_e.x() * l(0) + uv_e.y() * l(1) + l(2);
  const double il = 1.0 / l12;
  r = Vec2(-ds * il, -de * il);
  if (H_clone != nullptr || H_line != nullptr) {
    // JLR = line_projection_jacobian(l, ps, pe) R_G_C^T: row i is R_G_C (J_L row i)^T, with J_L's
    // rows (p(0) - l(0) c, p(1) - l(1) c, 1) / l12, c = p.l / l12^2, for the endpoints p = ps, pe.
    const double il2 = il * il;
    const double cs = ds * il2, ce = de * il2;
    const Vec3 a0 = il * ((uv_s.x() - l(0) * cs) * R.col(0) + (uv_s.y() - l(1) * cs) * R.col(1) + R.col(2));
    const Vec3 a1 = il * ((uv_e.x() - l(0) * ce) * R.col(0) + (uv_e.y() - l(1) * ce) * R.col(1) + R.col(2));
    // a^T [p]x = (a x p)^T: w_i = JLR_i x p serves both Jacobians.
    const Vec3 w0 = a0.cross(p), w1 = a1.cross(p);
    if (H_clone != nullptr) {
      // Invariant: dl/dth = R^T([n]x - [p]x[d]x); standard: R^T [n - p x d]x. Both: dl/dp = R^T [d]x.
      // Rows: a^T([n]x - [p]x[d]x) = (a x n - (a x p) x d)^T, a^T [m]x = (a x m)^T, a^T [d]x = (a x d)^T.
      if (form == ErrorForm::kRightInvariant) {
        H_clone->row(0).head<3>() = (a0.cross(L.n) - w0.cross(L.d)).transpose();
        H_clone->row(1).head<3>() = (a1.cross(L.n) - w1.cross(L.d)).transpose();
      } else {
        H_clone->row(0).head<3>() = a0.cross(m).transpose();
        H_clone->row(1).head<3>() = a1.cross(m).transpose();
      }
      H_clone->row(0).tail<3>() = a0.cross(L.d).transpose();
      H_clone->row(1).tail<3>() = a1.cross(L.d).transpose();
    }
    if (H_line != nullptr) {
      // JLR (J_n - [p]x J_d) with J_n, J_d the n and d rows of the Plücker Jacobian.
      const Mat<6, 4>& Jo = lin.J_L;
      H_line->row(0).noalias() = a0.transpose() * Jo.topRows<3>() - w0.transpose() * Jo.bottomRows<3>();
      H_line->row(1).noalias() = a1.transpose() * Jo.topRows<3>() - w1.transpose() * Jo.bottomRows<3>();
    }
  }
  return true;
}

/// The same for the orthonormal line o in the given line error form.
inline bool line_residual(ErrorForm form, LineErrorForm line_form, const CameraClone& C, const OrthonormalLine& o,
                          const Vec2& uv_s, const Vec2& uv_e, Vec2& r, Mat<2, 6>* H_clone = nullptr,
                          Mat<2, 4>* H_line = nullptr) {
  return line_residual(form, C, LineLinearization(line_form, o, H_line != nullptr), uv_s, uv_e, r, H_clone, H_line);
}

}  // namespace plv
