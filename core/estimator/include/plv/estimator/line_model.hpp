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
  const Mat3 R_C_G = C.R_G_C.transpose();
  const Vec3 m = L.n - C.p_C_in_G.cross(L.d);
  const Vec3 l = R_C_G * m;
  const double l12 = std::sqrt(l(0) * l(0) + l(1) * l(1));
  if (!(l12 > 1e-12 * (1.0 + std::abs(l(2))))) return false;
  const Vec3 ps(uv_s.x(), uv_s.y(), 1.0), pe(uv_e.x(), uv_e.y(), 1.0);
  r = -Vec2(ps.dot(l), pe.dot(l)) / l12;
  if (H_clone != nullptr || H_line != nullptr) {
    const Mat<2, 3> JLR = line_projection_jacobian(l, ps, pe) * R_C_G;
    if (H_clone != nullptr) {
      const Mat3 hd = so3::hat(L.d);
      // Invariant: dl/dth = R^T([n]x - [p]x[d]x); standard: R^T [n - p x d]x. Both: dl/dp = R^T [d]x.
      H_clone->leftCols<3>() = form == ErrorForm::kRightInvariant
                                   ? Mat<2, 3>(JLR * (so3::hat(L.n) - so3::hat(C.p_C_in_G) * hd))
                                   : Mat<2, 3>(JLR * so3::hat(m));
      H_clone->rightCols<3>() = JLR * hd;
    }
    if (H_line != nullptr) {
      const Mat<6, 4>& Jo = lin.J_L;
      *H_line = JLR * (Jo.topRows<3>() - so3::hat(C.p_C_in_G) * Jo.bottomRows<3>());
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
