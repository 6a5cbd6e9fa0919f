#include "plv/estimator/imu_propagator.hpp"

namespace plv {
namespace {

Mat<12, 12> continuous_noise(const ImuNoise& n) {
  Mat<12, 12> Qc = Mat<12, 12>::Zero();
  Qc.block<3, 3>(0, 0).diagonal().setConstant(n.gyro_noise_density * n.gyro_noise_density);
  Qc.block<3, 3>(3, 3).diagonal().setConstant(n.gyro_random_walk * n.gyro_random_walk);
  Qc.block<3, 3>(6, 6).diagonal().setConstant(n.accel_noise_density * n.accel_noise_density);
  Qc.block<3, 3>(9, 9).diagonal().setConstant(n.accel_random_walk * n.accel_random_walk);
  return Qc;
}

}  // namespace

void error_dynamics(ErrorForm form, const Mat3& R, const Vec3& v, const Vec3& p, const Vec3& a_hat, const Vec3& g,
                    ErrorDynamics& out) {
  using namespace idx;
  Mat15& F = out.F;
  Mat<15, 12>& G = out.G;
  F.setZero();
  G.setZero();
  // Rotation error: d/dt th = -R (d_bg + n_g), the same for both forms (left/global perturbation).
  F.block<3, 3>(kTh, kBg) = -R;
  F.block<3, 3>(kPos, kVel).setIdentity();
  F.block<3, 3>(kVel, kBa) = -R;
  G.block<3, 3>(kTh, 0) = -R;
  G.block<3, 3>(kVel, 6) = -R;
  G.block<3, 3>(kBg, 3).setIdentity();
  G.block<3, 3>(kBa, 9).setIdentity();
  if (form == ErrorForm::kRightInvariant) {
    // xi_v' = [g]x xi_th - [v]x R d_bg - R d_ba - [v]x R n_g - R n_a
    // xi_p' = xi_v - [p]x R d_bg - [p]x R n_g
    const Mat3 vxR = so3::hat(v) * R;
    const Mat3 pxR = so3::hat(p) * R;
    F.block<3, 3>(kVel, kTh) = so3::hat(g);
    F.block<3, 3>(kVel, kBg) = -vxR;
    F.block<3, 3>(kPos, kBg) = -pxR;
    G.block<3, 3>(kVel, 0) = -vxR;
    G.block<3, 3>(kPos, 0) = -pxR;
  } else {
    // d_v' = -[R a]x d_th - R d_ba - R n_a ;  d_p' = d_v
    F.block<3, 3>(kVel, kTh) = -so3::hat(R * a_hat);
  }
}

ImuIncrement imu_increment(const Vec3& w, double s) {
  const Vec3 phi = w * s;
  ImuIncrement inc;
  inc.R_Ia_Ib = so3::Exp(phi);
  inc.Jl = so3::Jl(phi);
  inc.Gamma2 = so3::Gamma2(phi);
  return inc;
}

void apply_imu_increment(const ImuState& x0, const ImuIncrement& inc, const Vec3& a, const Vec3& g, double s, Mat3& R,
                         Vec3& v, Vec3& p) {
  // R first, as before the split: a caller whose R aliases x0.R_G_I gets the same (updated) R in v and p.
  R = x0.R_G_I * inc.R_Ia_Ib;
  v = x0.v_I_in_G + g * s + x0.R_G_I * (inc.Jl * a) * s;
  p = x0.p_I_in_G + x0.v_I_in_G * s + 0.5 * g * s * s + x0.R_G_I * (inc.Gamma2 * a) * (s * s);
}

void integrate_mean(const ImuState& x0, const Vec3& w, const Vec3& a, const Vec3& g, double s, Mat3& R, Vec3& v,
                    Vec3& p) {
  apply_imu_increment(x0, imu_increment(w, s), a, g, s, R, v, p);
}

void propagate_imu_interval(ErrorForm form, const ImuNoise& noise, const Vec3& g, const Vec3& gyro, const Vec3& accel,
                            double dt, ImuState& x, Mat15& Phi, Mat15& Qd) {
  const Vec3 w = gyro - x.b_g;
  const Vec3 a = accel - x.b_a;

  // Mean trajectory at the RK4 / Simpson nodes s = 0, dt/2, dt.
  Mat3 Rm, R1;
  Vec3 vm, pm, v1, p1;
  integrate_mean(x, w, a, g, 0.5 * dt, Rm, vm, pm);
  integrate_mean(x, w, a, g, dt, R1, v1, p1);

  ErrorDynamics d0, dm, d1;
  error_dynamics(form, x.R_G_I, x.v_I_in_G, x.p_I_in_G, a, g, d0);
  error_dynamics(form, Rm, vm, pm, a, g, dm);
  error_dynamics(form, R1, v1, p1, a, g, d1);

  // RK4 for dPhi/ds = F(s) Phi, Phi(0) = I.
  const Mat15 I = Mat15::Identity();
  const Mat15 k1 = d0.F;
  const Mat15 k2 = dm.F * (I + (0.5 * dt) * k1);
  const Mat15 k3 = dm.F * (I + (0.5 * dt) * k2);
  const Mat15 k4 = d1.F * (I + dt * k3);
  Phi = I + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);

  // Simpson for Qd. Phi(dt, dt/2) by a second-order expansion over the half interval.
  const Mat<12, 12> Qc = continuous_noise(noise);
  const Mat15 Phi_half = I + (0.25 * dt) * (dm.F + d1.F) + (0.125 * dt * dt) * (d1.F * dm.F);
  const Mat<15, 12> A0 = Phi * d0.G;
  const Mat<15, 12> Am = Phi_half * dm.G;
  Qd.noalias() = (dt / 6.0) * (A0 * Qc * A0.transpose());
  Qd.noalias() += (4.0 * dt / 6.0) * (Am * Qc * Am.transpose());
  Qd.noalias() += (dt / 6.0) * (d1.G * Qc * d1.G.transpose());
  Qd = 0.5 * (Qd + Qd.transpose()).eval();

  x.R_G_I = so3::normalized(R1);
  x.v_I_in_G = v1;
  x.p_I_in_G = p1;
}

}  // namespace plv
