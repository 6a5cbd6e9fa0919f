#pragma once
// Vanishing-point measurement model (paper eq. 13 and eq. 14).
//
// A structural line's direction in the camera, d_C = R_G_C^T d, projects to the vanishing point
// h = (d1, d2) / d3 on the normalised plane; the residual is r = p_v - h. The VP depends on the
// clone's rotation only, and on the line's direction.
#include "plv/estimator/line_geometry.hpp"
#include "plv/estimator/point_model.hpp"

namespace plv {

/// VP residual of the line lin (H_line needs lin's Jacobian) seen from clone C. Returns false if the
/// VP is at infinity on the normalised plane (direction parallel to the image plane).
inline bool vp_residual(const CameraClone& C, const LineLinearization& lin, const Vec2& p_v, Vec2& r,
                        Mat<2, 6>* H_clone = nullptr, Mat<2, 4>* H_line = nullptr) {
  const Vec3& d = lin.L.d;
  const Mat3& R = C.R_G_C;
  // d_C = R_G_C^T d: component k is R_G_C's column k dotted with d.
  Vec3 dC(R.col(0).dot(d), R.col(1).dot(d), R.col(2).dot(d));
  // A direction is defined up to sign: use the one pointing into the image.
  const double sgn = dC.z() < 0.0 ? -1.0 : 1.0;
  dC *= sgn;
  if (!(dC.z() > 1e-9 * dC.norm())) return false;  // VP at infinity on the image plane
  const double iz = 1.0 / dC.z();
  const double u = dC.x() * iz, v = dC.y() * iz;
  r = Vec2(p_v.x() - u, p_v.y() - v);
  if (H_clone != nullptr || H_line != nullptr) {
    // JR = projection_jacobian(d_C) R_G_C^T sgn: rows sgn (R col 0 - u R col 2) / z and
    // sgn (R col 1 - v R col 2) / z.
    const double s = sgn * iz;
    const Vec3 j0 = s * (R.col(0) - u * R.col(2));
    const Vec3 j1 = s * (R.col(1) - v * R.col(2));
    if (H_clone != nullptr) {
      // Same for both clone error forms: the rotation error enters as [d]x th (eq. 14); a row
      // a^T [d]x is (a x d)^T.
      H_clone->row(0) << j0.cross(d).transpose(), 0.0, 0.0, 0.0;
      H_clone->row(1) << j1.cross(d).transpose(), 0.0, 0.0, 0.0;
    }
    if (H_line != nullptr) {
      H_line->row(0).noalias() = j0.transpose() * lin.J_L.bottomRows<3>();
      H_line->row(1).noalias() = j1.transpose() * lin.J_L.bottomRows<3>();
    }
  }
  return true;
}

/// The same for the orthonormal line o in the given line error form.
inline bool vp_residual(LineErrorForm line_form, const CameraClone& C, const OrthonormalLine& o, const Vec2& p_v,
                        Vec2& r, Mat<2, 6>* H_clone = nullptr, Mat<2, 4>* H_line = nullptr) {
  return vp_residual(C, LineLinearization(line_form, o, H_line != nullptr), p_v, r, H_clone, H_line);
}

}  // namespace plv
