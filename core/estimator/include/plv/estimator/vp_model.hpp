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
  const Mat3 R_C_G = C.R_G_C.transpose();
  Vec3 dC = R_C_G * d;
  // A direction is defined up to sign: use the one pointing into the image.
  const double sgn = dC.z() < 0.0 ? -1.0 : 1.0;
  dC *= sgn;
  if (!(dC.z() > 1e-9 * dC.norm())) return false;  // VP at infinity on the image plane
  r = p_v - dC.head<2>() / dC.z();
  if (H_clone != nullptr || H_line != nullptr) {
    const Mat<2, 3> JR = projection_jacobian(dC) * R_C_G * sgn;
    if (H_clone != nullptr) {
      // Same for both clone error forms: the rotation error enters as [d]x th (eq. 14).
      H_clone->leftCols<3>() = JR * so3::hat(d);
      H_clone->rightCols<3>().setZero();
    }
    if (H_line != nullptr) *H_line = JR * lin.J_L.bottomRows<3>();
  }
  return true;
}

/// The same for the orthonormal line o in the given line error form.
inline bool vp_residual(LineErrorForm line_form, const CameraClone& C, const OrthonormalLine& o, const Vec2& p_v,
                        Vec2& r, Mat<2, 6>* H_clone = nullptr, Mat<2, 4>* H_line = nullptr) {
  return vp_residual(C, LineLinearization(line_form, o, H_line != nullptr), p_v, r, H_clone, H_line);
}

}  // namespace plv
