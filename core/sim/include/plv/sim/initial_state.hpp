#pragma once
// The initial estimate of a Monte-Carlo run: truth at t0 perturbed by an error drawn from N(0, P0) in
// the filter's own error form (docs/simulation.md, "Initial state").
//
// Paper Sec. VII-A: P0 = diag(0.008^2 I3, 0.0004^2 I3, 0.01^2 I3, 0.003^2 I3), listed in the paper's
// state order (R, v, then the biases b_g, b_a; eq. 2) with the position left out. PLV maps it to the
// filter's error order [th, v, p, b_g, b_a] as
//   th: 0.008 rad, v: 0.0004 m/s, p: 0 (known exactly; fixes the global-position gauge),
//   b_g: 0.01 rad/s, b_a: 0.003 m/s^2.
#include <cstdint>

#include "plv/estimator/state.hpp"
#include "plv/estimator/types.hpp"
#include "plv/sim/rng.hpp"

namespace plv::sim {

struct InitialPrior {
  double sigma_theta_rad = 0.008;
  double sigma_velocity_m_s = 0.0004;
  double sigma_position_m = 0.0;
  double sigma_gyro_bias_rad_s = 0.01;
  double sigma_accel_bias_m_s2 = 0.003;

  /// P0 in the filter's error order [th, v, p, b_g, b_a].
  Mat<15, 15> covariance() const;
  /// Every standard deviation multiplied by s.
  InitialPrior scaled(double s) const;
};

/// How the initial estimates of the variants of one run are made.
enum class InitMode : std::uint8_t {
  /// Default. Each filter's estimate is truth (-) e in that filter's own error form, and the filter gets
  /// P0 as is: every filter starts exactly consistent with its own P0. Variants then start from
  /// different estimates (the right-invariant position and velocity errors are rotation-coupled:
  /// a zero invariant position error still leaves |p| th ~ 5 cm of position error at 6 m from G's origin).
  kPerFilterForm,
  /// One estimate for all variants, truth (-) e in the standard (MSCKF) form; a right-invariant filter
  /// gets P0 mapped into its error form to first order (covariance_in_form()).
  kCommonEstimate,
};

inline const char* to_string(InitMode m) { return m == InitMode::kPerFilterForm ? "per-filter-form" : "common"; }

/// P (15x15, standard form [d_th, d_v, d_p, d_bg, d_ba]) expressed in `form` at the estimate x:
/// to first order xi_th = d_th, xi_v = d_v + [v^]x d_th, xi_p = d_p + [p^]x d_th, biases equal.
Mat<15, 15> covariance_in_form(ErrorForm form, const Mat<15, 15>& P_standard, const ImuState& x);

/// e ~ N(0, P0): 15 standard normals (always 15, so the stream does not depend on the sigmas) scaled
/// by the prior's standard deviations, in the order [th, v, p, b_g, b_a].
Vec<15> sample_initial_error(const InitialPrior& prior, Rng& rng);

/// The estimate x^ with imu_error(form, truth, x^) = e, i.e. truth = x^ (+) e under the filter's
/// retraction: x^ = retract_imu(form, -e, truth) (exact inverse for both error forms).
ImuState perturbed_estimate(ErrorForm form, const ImuState& truth, const Vec<15>& e);

}  // namespace plv::sim
