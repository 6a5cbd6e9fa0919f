// Maximum-likelihood refinement over the window (docs/init.md, "Refinement").
//
// Parameters y = (R_G_I0, v0, b_g, b_a) at the first frame (p_I0 = 0) and the features p_f in G. The IMU
// generates every frame's pose from y (integrate_window); the cost is the sum of the whitened
// reprojection errors plus the priors (first frame's heading: the yaw gauge; b_g and b_a turn-on priors).
// Levenberg-Marquardt on the Gauss-Newton normal equations; each feature's 3x3 block is eliminated by a
// Schur complement, so the reduced system is 12x12. The camera poses' Jacobians w.r.t. y are in
// the closed form for R_G_I0 and v0 and central differences of the integration for b_g and b_a
// (dynamic_init_jacobians.cpp); the reprojection Jacobians are the estimator's (point_model.hpp).
#include <cmath>
#include <limits>

#include "dynamic_init_workspace.hpp"
#include "plv/estimator/chi2.hpp"
#include "plv/estimator/point_model.hpp"
#include "plv/estimator/so3.hpp"

namespace plv::init::detail {
namespace {

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

struct Priors {
  double sigma_yaw, sigma_bg, sigma_ba;
  Vec3 b_g_prior;
  int yaw_axis;
};

double prior_cost(const ImuState& x, const Priors& p) {
  const double ry = wrap(heading(x.R_G_I, p.yaw_axis)) / p.sigma_yaw;
  return ry * ry + ((x.b_g - p.b_g_prior) / p.sigma_bg).squaredNorm() + (x.b_a / p.sigma_ba).squaredNorm();
}

/// Whitened cost of the state and features; +inf when a feature is behind a camera. Per-track chi-square
/// into chi2_out (indexed by track) if given.
double window_cost(DynamicInitWorkspace& ws, const RefineInput& in, const Priors& pr, const ImuState& x_first,
                   const Vec3* p_f, double* chi2_out, int* observations) {
  const FilterConfig& fc = *in.filter;
  if (!prepare_window_steps(ws, x_first.b_g) || !integrate_window(ws, x_first, fc.gravity_in_G, ws.xs_pert.data()))
    return std::numeric_limits<double>::infinity();
  for (int k = 0; k < ws.nf; ++k) ws.cam[k] = camera_of(ws.xs_pert[k], fc.T_I_C);
  const double inv_s2 = 1.0 / (fc.pixel_sigma_norm * fc.pixel_sigma_norm);
  double total = 0.0;
  int nobs = 0;
  for (int i = 0; i < ws.ntr; ++i) {
    if (!ws.tr[i].active) continue;
    const auto& tr = ws.store[ws.tr[i].index];
    double c = 0.0;
    for (int k = ws.tr[i].first; k <= ws.tr[i].last; ++k) {
      if (!(tr.slot_mask >> k & 1ULL)) continue;
      Vec2 r;
      if (!point_residual(ErrorForm::kStandard, ws.cam[k], p_f[i], tr.obs[k], r)) {
        return std::numeric_limits<double>::infinity();
      }
      c += r.squaredNorm() * inv_s2;
      ++nobs;
    }
    if (chi2_out != nullptr) chi2_out[i] = c;
    total += c;
  }
  if (observations != nullptr) *observations = nobs;
  return total + prior_cost(x_first, pr);
}

/// Gauss-Newton blocks at (x_first, features): per track A (in ws.A_inv, not yet inverted), B, bf; the
/// parameter block C, c (priors included). False if a feature is behind a camera or integration fails.
bool linearize(DynamicInitWorkspace& ws, const RefineInput& in, const Priors& pr, const ImuState& x_first, Mat12& C,
               Vec12& c) {
  const FilterConfig& fc = *in.filter;
  if (!camera_jacobians(ws, fc.gravity_in_G, fc.T_I_C, x_first)) return false;
  const double inv_s = 1.0 / fc.pixel_sigma_norm;
  C.setZero();
  c.setZero();
  for (int i = 0; i < ws.ntr; ++i) {
    if (!ws.tr[i].active) continue;
    const auto& tr = ws.store[ws.tr[i].index];
    Mat3 A = Mat3::Zero();
    Mat<3, kParams> B = Mat<3, kParams>::Zero();
    Vec3 bf = Vec3::Zero();
    for (int k = ws.tr[i].first; k <= ws.tr[i].last; ++k) {
      if (!(tr.slot_mask >> k & 1ULL)) continue;
      Vec2 r;
      Mat<2, 6> Hc;
      Mat<2, 3> Hf;
      if (!point_residual(ErrorForm::kStandard, ws.cam[k], ws.tr[i].p_f, tr.obs[k], r, &Hc, &Hf)) return false;
      r *= inv_s;
      Hf *= inv_s;
      Mat<2, kParams> Hy;
      Hy.noalias() = (inv_s * Hc).lazyProduct(ws.J_cam[k]);
      A += Hf.transpose() * Hf;
      B += Hf.transpose() * Hy;
      bf += Hf.transpose() * r;
      C.noalias() += Hy.transpose().lazyProduct(Hy);
      c += Hy.transpose() * r;
    }
    ws.A_inv[i] = A;
    ws.B[i] = B;
    ws.bf[i] = bf;
  }
  // Priors (whitened rows r = (prior - h(y)) / sigma, J = dh/dy / sigma).
  Vec12 Jy = Vec12::Zero();
  Jy.head<3>() = heading_jacobian(x_first.R_G_I, pr.yaw_axis) / pr.sigma_yaw;
  const double ry = -wrap(heading(x_first.R_G_I, pr.yaw_axis)) / pr.sigma_yaw;
  C += Jy * Jy.transpose();
  c += Jy * ry;
  for (int a = 0; a < 3; ++a) {
    C(6 + a, 6 + a) += 1.0 / (pr.sigma_bg * pr.sigma_bg);
    c(6 + a) += (pr.b_g_prior(a) - x_first.b_g(a)) / (pr.sigma_bg * pr.sigma_bg);
    C(9 + a, 9 + a) += 1.0 / (pr.sigma_ba * pr.sigma_ba);
    c(9 + a) += -x_first.b_a(a) / (pr.sigma_ba * pr.sigma_ba);
  }
  return true;
}

/// Damped inverse of a track's A (Levenberg-Marquardt: A + mu diag(A)).
Mat3 damped_inverse(const Mat3& A, double mu) {
  Mat3 Ad = A;
  Ad.diagonal() *= 1.0 + mu;
  return Ad.inverse();
}

/// Reduced system S y = s with the features eliminated, at damping mu.
void reduce(const DynamicInitWorkspace& ws, const Mat12& C, const Vec12& c, double mu, Mat12& S, Vec12& s) {
  S = C;
  S.diagonal() *= 1.0 + mu;
  s = c;
  for (int i = 0; i < ws.ntr; ++i) {
    if (!ws.tr[i].active) continue;
    const Mat3 Ai = damped_inverse(ws.A_inv[i], mu);
    const Mat<kParams, 3> BtAi = ws.B[i].transpose() * Ai;
    S.noalias() -= BtAi.lazyProduct(ws.B[i]);
    s.noalias() -= BtAi * ws.bf[i];
  }
}

}  // namespace

RefineResult refine(DynamicInitWorkspace& ws, const RefineInput& in, ImuState& x_first) {
  RefineResult res;
  ws.steps.valid = false;  // a new window
  const DynamicInitConfig& cfg = *in.cfg;
  const Priors pr{cfg.sigma_yaw_rad, cfg.sigma_gyro_bias_prior_rad_s, cfg.sigma_accel_bias_prior_m_s2,
                  cfg.gyro_bias_prior, in.yaw_axis};
  std::array<Vec3, DI::kMaxTracks> p_f{};
  int tracks_in = 0;
  for (int i = 0; i < ws.ntr; ++i) tracks_in += ws.tr[i].active ? 1 : 0;
  double mu = 1e-4;
  Mat12 C, S;
  Vec12 c, s;
  for (int round = 0; round < 3; ++round) {
    for (int i = 0; i < ws.ntr; ++i) p_f[i] = ws.tr[i].p_f;
    double cost = window_cost(ws, in, pr, x_first, p_f.data(), nullptr, nullptr);
    if (!std::isfinite(cost)) return res;
    for (int it = 0; it < cfg.max_iterations; ++it) {
      if (!linearize(ws, in, pr, x_first, C, c)) return res;
      ++res.iterations;
      bool accepted = false;
      double new_cost = cost;
      for (int attempt = 0; attempt < 8 && !accepted; ++attempt) {
        reduce(ws, C, c, mu, S, s);
        const Vec12 dy = S.ldlt().solve(s);
        if (dy.allFinite()) {
          for (int i = 0; i < ws.ntr; ++i) {
            if (!ws.tr[i].active) continue;
            ws.p_f_trial[i] = ws.tr[i].p_f + damped_inverse(ws.A_inv[i], mu) * (ws.bf[i] - ws.B[i] * dy);
          }
          const ImuState x_trial = perturb(x_first, dy);
          new_cost = window_cost(ws, in, pr, x_trial, ws.p_f_trial.data(), nullptr, nullptr);
          if (new_cost < cost) {
            accepted = true;
            x_first = x_trial;
            for (int i = 0; i < ws.ntr; ++i) {
              if (ws.tr[i].active) ws.tr[i].p_f = ws.p_f_trial[i];
            }
            mu = std::max(mu * 0.1, 1e-10);
            break;
          }
        }
        mu *= 10.0;
      }
      if (!accepted) break;  // no decrease at any damping: at the minimum (to round-off)
      const double decrease = cost - new_cost;
      cost = new_cost;
      if (decrease < 1e-8 * cost + 1e-12) break;
    }
    // Per-track gate: chi-square of the track's 2n residuals with 2n - 3 dof.
    for (int i = 0; i < ws.ntr; ++i) p_f[i] = ws.tr[i].p_f;
    window_cost(ws, in, pr, x_first, p_f.data(), ws.scratch.data(), nullptr);
    int removed = 0;
    for (int i = 0; i < ws.ntr; ++i) {
      if (!ws.tr[i].active) continue;
      const int dof = 2 * ws.tr[i].views - 3;
      if (ws.scratch[i] > chi2_quantile(cfg.track_gate_probability, dof)) {
        ws.tr[i].active = false;
        ++removed;
      }
    }
    res.outliers += removed;
    if (removed == 0) break;
    // Outliers only accumulate, and try_initialize refuses a window with more than this share of them
    // (kLargeResidual) before anything else it computes from the solution: stop here.
    if (res.outliers > cfg.max_outlier_fraction * tracks_in) {
      res.too_many_outliers = true;
      res.tracks = tracks_in - res.outliers;
      return res;
    }
  }
  // The information at the solution (undamped).
  if (!linearize(ws, in, pr, x_first, C, c)) return res;
  reduce(ws, C, c, 0.0, S, s);
  res.information = 0.5 * (S + S.transpose());
  for (int i = 0; i < ws.ntr; ++i) p_f[i] = ws.tr[i].p_f;
  const double total = window_cost(ws, in, pr, x_first, p_f.data(), ws.scratch.data(), &res.observations);
  double tracks_chi2 = 0.0;
  for (int i = 0; i < ws.ntr; ++i) {
    if (!ws.tr[i].active) continue;
    tracks_chi2 += ws.scratch[i];
    ++res.tracks;
  }
  res.chi2 = tracks_chi2;
  res.ok = std::isfinite(total);
  return res;
}

}  // namespace plv::init::detail
