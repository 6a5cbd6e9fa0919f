#pragma once
// IMU propagation (paper eq. 4 and eq. 22) for one IMU interval, for either error form.
//
// Mean: the bias-corrected rate w and specific force a are held constant over the interval (the
// average of the interval's two samples) and the kinematics are integrated in closed form:
//   R(s) = R0 Exp(w s),  v(s) = v0 + g s + R0 s J_l(w s) a,  p(s) = p0 + v0 s + g s^2/2 + R0 s^2 Gamma2(w s) a.
// Covariance: Phi solves dPhi/ds = F(s) Phi along that mean trajectory, integrated with classical
// RK4 (F at s = 0, dt/2, dt; local error O(dt^5)); Qd = int Phi(dt,s) G(s) Qc G(s)^T Phi(dt,s)^T ds by
// Simpson's rule. See docs/estimator.md for F and G of both error forms.
#include "plv/estimator/imu.hpp"
#include "plv/estimator/state.hpp"

namespace plv {

using Mat15 = Mat<15, 15>;

/// Continuous-time error dynamics at one instant: F (15x15) and G (15x12), noise order
/// n_I = [n_g, n_wg, n_a, n_wa] (paper eq. 22).
struct ErrorDynamics {
  Mat15 F;
  Mat<15, 12> G;
};

/// F and G at the state (R, v, p) with bias-corrected specific force a_hat, for the given form.
void error_dynamics(ErrorForm form, const Mat3& R_G_I, const Vec3& v_I_in_G, const Vec3& p_I_in_G, const Vec3& a_hat,
                    const Vec3& gravity_in_G, ErrorDynamics& out);

/// The rotation-only part of the closed-form mean over s seconds at the constant bias-corrected rate w_hat
/// (phi = w_hat s): it does not depend on the state or the specific force, so a caller that integrates the
/// same readings from several states (the dynamic initializer's Jacobians) computes it once.
struct ImuIncrement {
  Mat3 R_Ia_Ib = Mat3::Identity();  ///< Exp(phi): interval end b in interval start a
  Mat3 Jl = Mat3::Identity();       ///< J_l(phi)
  Mat3 Gamma2 = Mat3::Identity();   ///< Gamma2(phi)
};
ImuIncrement imu_increment(const Vec3& w_hat, double s);

/// The mean state s seconds into the interval from x0 with the increment of (w_hat, s) and constant a_hat.
/// integrate_mean(x0, w, a, g, s, ...) = apply_imu_increment(x0, imu_increment(w, s), a, g, s, ...), bit for bit.
void apply_imu_increment(const ImuState& x0, const ImuIncrement& inc, const Vec3& a_hat, const Vec3& gravity_in_G,
                         double s, Mat3& R, Vec3& v, Vec3& p);

/// The mean state s seconds into an interval with constant bias-corrected inputs (w_hat, a_hat).
void integrate_mean(const ImuState& x0, const Vec3& w_hat, const Vec3& a_hat, const Vec3& gravity_in_G, double s,
                    Mat3& R, Vec3& v, Vec3& p);

/// One interval of length dt with averaged raw inputs (gyro, accel): updates x in place (t_ns is
/// advanced by the caller) and returns the transition Phi and discrete noise Qd.
void propagate_imu_interval(ErrorForm form, const ImuNoise& noise, const Vec3& gravity_in_G, const Vec3& gyro,
                            const Vec3& accel, double dt, ImuState& x, Mat15& Phi, Mat15& Qd);

}  // namespace plv
