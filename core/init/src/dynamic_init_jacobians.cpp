// The refinement's camera poses and their Jacobians w.r.t. the parameters y = (R_G_I0, v0, b_g, b_a)
// (docs/init.md, "Refinement").
#include "dynamic_init_workspace.hpp"
#include "plv/estimator/so3.hpp"
#include "plv/estimator/state.hpp"

namespace plv::init::detail {
namespace {

constexpr double kEpsJ = 1e-6;  ///< differentiation step (rad/s, m/s^2): truncation ~1e-12

}  // namespace

CameraClone camera_of(const ImuState& x, const Extrinsics& T) {
  CameraClone c;
  c.t_ns = x.t_ns;
  c.R_G_C = x.R_G_I * T.R_I_C;
  c.p_C_in_G = x.p_I_in_G + x.R_G_I * T.p_C_in_I;
  return c;
}

bool camera_jacobians(DynamicInitWorkspace& ws, const Vec3& gravity_in_G, const Extrinsics& T_I_C,
                      const ImuState& x_first) {
  if (!prepare_window_steps(ws, x_first.b_g) || !integrate_window(ws, x_first, gravity_in_G, ws.xs.data())) {
    return false;
  }
  // R_G_I0 and v0 in closed form. Every step's R, v - v0 - g t and p - p0 - v0 t - g t^2 / 2 is R_G_I0 times
  // a function of the readings and biases, so R_G_I0 <- Exp(d) R_G_I0 turns camera k by Exp(d) and moves it
  // by (Exp(d) - I) q_k, q_k = p_C - p0 - v0 t_k - g t_k^2 / 2 (the lever arm R_G_Ik p_C_in_I included); v0
  // moves it by t_k. Standard-form pose error: d(theta) = d, d(p) = -[q_k]x d + t_k dv0.
  for (int k = 0; k < ws.nf; ++k) {
    ws.cam[k] = camera_of(ws.xs[k], T_I_C);
    const double t_k = ns_to_s(ws.xs[k].t_ns - ws.xs[0].t_ns);
    const Vec3 q = ws.cam[k].p_C_in_G - x_first.p_I_in_G - x_first.v_I_in_G * t_k - (0.5 * t_k * t_k) * gravity_in_G;
    Mat<6, kParams>& J = ws.J_cam[k];
    J.leftCols<6>().setZero();
    J.block<3, 3>(0, 0).setIdentity();
    J.block<3, 3>(3, 0) = -so3::hat(q);
    J.block<3, 3>(3, 3).diagonal().setConstant(t_k);
  }
  // b_g and b_a: central differences of the integration (b_a through the steps' cached increments, b_g
  // integrating in full).
  for (int j = 6; j < kParams; ++j) {
    for (int sgn = 0; sgn < 2; ++sgn) {
      const double e = sgn == 0 ? kEpsJ : -kEpsJ;
      if (!integrate_window(ws, perturb(x_first, e * Vec12::Unit(j)), gravity_in_G, ws.xs_pert.data())) return false;
      for (int k = 0; k < ws.nf; ++k) {
        const CameraClone cp = camera_of(ws.xs_pert[k], T_I_C);
        const Vec6 d = pose_error(ErrorForm::kStandard, cp.R_G_C, cp.p_C_in_G, ws.cam[k].R_G_C, ws.cam[k].p_C_in_G);
        if (sgn == 0) {
          ws.J_cam[k].col(j) = d;
        } else {
          ws.J_cam[k].col(j) = (ws.J_cam[k].col(j) - d) / (2.0 * kEpsJ);
        }
      }
    }
  }
  return true;
}

}  // namespace plv::init::detail
