#pragma once
// The simulated vehicle trajectory (paper Sec. VII-A): ten loops around a circle of radius 6 m.
//
// Closed-form and analytically differentiable (docs/simulation.md):
//   theta(t) = theta0 + W t,  W = 2 pi / loop_period          (constant speed r W, counter-clockwise)
//   p(t)     = (r cos theta, r sin theta, h0 + A_h sin(k (theta - theta0)))
//   R_G_I(t) = Rz(theta + pi/2) Ry(pitch(t)) Rx(roll(t))        (IMU x axis along the horizontal velocity,
//                                                                 y to the left = towards the centre, z up)
//   roll(t)  = A_r sin(2 pi t / T_r),  pitch(t) = A_p sin(2 pi t / T_p)   (suspension-like wobble)
// t is the time since the start of the trajectory in seconds.
#include "plv/estimator/types.hpp"

namespace plv::sim {

struct TrajectoryConfig {
  double radius_m = 6.0;               ///< paper: circle of radius 6 m
  double loop_period_s = 25.0;         ///< one loop in 25 s: speed 2 pi 6 / 25 = 1.508 m/s
  int loops = 10;                      ///< paper: ten loops
  double start_angle_rad = 0.0;        ///< theta0: start at (r, 0, h0)
  double height_m = 1.0;               ///< h0: mean height of the IMU above G's origin
  double height_amplitude_m = 0.2;     ///< A_h
  int height_cycles_per_loop = 3;      ///< k
  double roll_amplitude_rad = 0.05;    ///< A_r (about 2.9 deg)
  double roll_period_s = 7.3;          ///< T_r (incommensurate with the loop)
  double pitch_amplitude_rad = 0.035;  ///< A_p (about 2.0 deg)
  double pitch_period_s = 5.9;         ///< T_p

  double speed_m_s() const;
  /// If > 0, the scenario ends at this time instead of after `loops` loops (short tests).
  double end_time_s = 0.0;

  double duration_s() const { return end_time_s > 0.0 ? end_time_s : loop_period_s * static_cast<double>(loops); }
};

/// Truth at one instant: pose, first and second derivatives of position, body angular rate.
struct TrajectoryState {
  Mat3 R_G_I = Mat3::Identity();
  Vec3 p_I_in_G = Vec3::Zero();
  Vec3 v_I_in_G = Vec3::Zero();  ///< d/dt p_I_in_G
  Vec3 a_I_in_G = Vec3::Zero();  ///< d^2/dt^2 p_I_in_G (kinematic acceleration, gravity not included)
  Vec3 w_I = Vec3::Zero();       ///< angular velocity in I: d/dt R_G_I = R_G_I [w_I]x
};

class CircleTrajectory {
 public:
  explicit CircleTrajectory(const TrajectoryConfig& cfg = {}) : cfg_(cfg) {}

  /// Truth at t_s seconds after the start (any real t_s; the motion extends smoothly beyond the ends).
  TrajectoryState at(double t_s) const;
  double duration_s() const { return cfg_.duration_s(); }
  const TrajectoryConfig& config() const { return cfg_; }

 private:
  TrajectoryConfig cfg_;
};

}  // namespace plv::sim
