// The IMU white noise's share of the initial covariance (docs/init.md, "Covariance").
//
// The refinement generates the poses from the IMU readings u as if they were exact. With readings
// u = u_true + n, the solution moves by dy = -Sigma G H_u n (G: the reduced gradient operator of the
// refinement with the features eliminated, H_u = dh/du through the poses) and the newest state, integrated
// from the first frame with the noisy readings, by -J_u n besides. So the newest state's error gains
// (J Sigma G H_u - J_u) n. n is discretised per frame interval m and axis: the interval's mean reading
// noise, variance sigma^2 / dt_m (white-noise density sigma). Its Jacobians are forward differences of
// the whole window integration with an offset on that interval's readings.
#include "dynamic_init_workspace.hpp"
#include "plv/estimator/point_model.hpp"

namespace plv::init::detail {

void add_imu_noise_covariance(DynamicInitWorkspace& ws, const FilterConfig& filter, const ImuState& x_first,
                              const Mat12& Sigma, const Mat<15, kParams>* J, Mat<15, 15>* P) {
  const double inv_s = 1.0 / filter.pixel_sigma_norm;
  // L_k = sum over the views in frame k of (Hy^T - B^T A^-1 Hf^T) Hc: the reduced gradient per unit
  // pose error of camera k (all whitened). The blocks are the refinement's final linearization.
  if (!integrate_window(ws, x_first, filter.gravity_in_G, ws.xs.data())) return;
  for (int k = 0; k < ws.nf; ++k) {
    ws.cam[k] = camera_of(ws.xs[k], filter.T_I_C);
    ws.L[k].setZero();
  }
  for (int i = 0; i < ws.ntr; ++i) {
    if (!ws.tr[i].active) continue;
    const auto& tr = ws.store[ws.tr[i].index];
    const Mat<kParams, 3> BtAi = ws.B[i].transpose() * ws.A_inv[i].inverse();
    for (int k = ws.tr[i].first; k <= ws.tr[i].last; ++k) {
      if (!(tr.slot_mask >> k & 1ULL)) continue;
      Vec2 r;
      Mat<2, 6> Hc;
      Mat<2, 3> Hf;
      if (!point_residual(ErrorForm::kStandard, ws.cam[k], ws.tr[i].p_f, tr.obs[k], r, &Hc, &Hf)) continue;
      Hc *= inv_s;
      Hf *= inv_s;
      const Mat<2, kParams> Hy = Hc * ws.J_cam[k];
      const Mat<kParams, 2> K = Hy.transpose() - BtAi * Hf.transpose();
      ws.L[k].noalias() += K * Hc;
    }
  }
  const ImuState xN = ws.xs[ws.nf - 1];
  constexpr double kEpsGyro = 1e-5, kEpsAccel = 1e-4;  // rad/s, m/s^2: the response is linear to ~1e-9
  for (int m = 0; m + 1 < ws.nf; ++m) {
    const double dt = ns_to_s(ws.t_ns[m + 1] - ws.t_ns[m]);
    for (int c = 0; c < 6; ++c) {
      ReadingOffset off;
      off.interval = m;
      const double eps = c < 3 ? kEpsGyro : kEpsAccel;
      (c < 3 ? off.d_gyro : off.d_accel)(c % 3) = eps;
      const double density = c < 3 ? filter.imu_noise.gyro_noise_density : filter.imu_noise.accel_noise_density;
      const double q = density * density / dt;
      if (!integrate_window(ws, x_first, filter.gravity_in_G, ws.xs_pert.data(), off)) return;
      Vec12 g = Vec12::Zero();  // G H_u e_mc
      for (int k = m + 1; k < ws.nf; ++k) {
        const CameraClone cp = camera_of(ws.xs_pert[k], filter.T_I_C);
        g.noalias() +=
            ws.L[k] *
            (pose_error(ErrorForm::kStandard, cp.R_G_C, cp.p_C_in_G, ws.cam[k].R_G_C, ws.cam[k].p_C_in_G) / eps);
      }
      const Vec12 dy = Sigma * g;
      for (int f = 0; f < 2; ++f) {
        const ErrorForm ef = f == 0 ? ErrorForm::kRightInvariant : ErrorForm::kStandard;
        const Vec<15> Ju = imu_error(ef, ws.xs_pert[ws.nf - 1], xN) / eps;
        const Vec<15> d = J[f] * dy - Ju;
        P[f].noalias() += q * d * d.transpose();
      }
    }
  }
}

}  // namespace plv::init::detail
