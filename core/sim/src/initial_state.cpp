#include "plv/sim/initial_state.hpp"

namespace plv::sim {

Mat<15, 15> InitialPrior::covariance() const {
  Vec<15> sd;
  sd.segment<3>(idx::kTh).setConstant(sigma_theta_rad);
  sd.segment<3>(idx::kVel).setConstant(sigma_velocity_m_s);
  sd.segment<3>(idx::kPos).setConstant(sigma_position_m);
  sd.segment<3>(idx::kBg).setConstant(sigma_gyro_bias_rad_s);
  sd.segment<3>(idx::kBa).setConstant(sigma_accel_bias_m_s2);
  return sd.cwiseAbs2().asDiagonal();
}

InitialPrior InitialPrior::scaled(double s) const {
  InitialPrior p = *this;
  p.sigma_theta_rad *= s;
  p.sigma_velocity_m_s *= s;
  p.sigma_position_m *= s;
  p.sigma_gyro_bias_rad_s *= s;
  p.sigma_accel_bias_m_s2 *= s;
  return p;
}

Vec<15> sample_initial_error(const InitialPrior& prior, Rng& rng) {
  Vec<15> e;
  e.segment<3>(idx::kTh) = rng.normal3(prior.sigma_theta_rad);
  e.segment<3>(idx::kVel) = rng.normal3(prior.sigma_velocity_m_s);
  e.segment<3>(idx::kPos) = rng.normal3(prior.sigma_position_m);
  e.segment<3>(idx::kBg) = rng.normal3(prior.sigma_gyro_bias_rad_s);
  e.segment<3>(idx::kBa) = rng.normal3(prior.sigma_accel_bias_m_s2);
  return e;
}

Mat<15, 15> covariance_in_form(ErrorForm form, const Mat<15, 15>& P_standard, const ImuState& x) {
  if (form == ErrorForm::kStandard) return P_standard;
  Mat<15, 15> J = Mat<15, 15>::Identity();
  J.block<3, 3>(idx::kVel, idx::kTh) = so3::hat(x.v_I_in_G);
  J.block<3, 3>(idx::kPos, idx::kTh) = so3::hat(x.p_I_in_G);
  const Mat<15, 15> P = J * P_standard * J.transpose();
  return 0.5 * (P + P.transpose());
}

ImuState perturbed_estimate(ErrorForm form, const ImuState& truth, const Vec<15>& e) {
  ImuState x = truth;
  const Vec<15> minus_e = -e;
  retract_imu(form, minus_e, x);
  return x;
}

}  // namespace plv::sim
