#include "plv/sim/trajectory.hpp"

#include <cmath>

#include "plv/estimator/types.hpp"
#include "plv/sim/axis_rotations.hpp"

namespace plv::sim {
namespace {

constexpr double kTwoPi = 2.0 * kPi;

}  // namespace

double TrajectoryConfig::speed_m_s() const {
  const double W = kTwoPi / loop_period_s;
  return radius_m * W;  // horizontal speed; the height oscillation adds a little
}

TrajectoryState CircleTrajectory::at(double t) const {
  const TrajectoryConfig& c = cfg_;
  const double W = kTwoPi / c.loop_period_s;
  const double r = c.radius_m;
  const double phi = W * t;  // angle travelled
  const double th = c.start_angle_rad + phi;
  const double ct = std::cos(th), st = std::sin(th);
  const double k = static_cast<double>(c.height_cycles_per_loop);
  const double A = c.height_amplitude_m;
  const double ck = std::cos(k * phi), sk = std::sin(k * phi);

  TrajectoryState s;
  s.p_I_in_G = Vec3(r * ct, r * st, c.height_m + A * sk);
  s.v_I_in_G = Vec3(-r * W * st, r * W * ct, A * k * W * ck);
  s.a_I_in_G = Vec3(-r * W * W * ct, -r * W * W * st, -A * k * k * W * W * sk);

  // Euler angles and their rates.
  const double yaw = th + 0.5 * kPi;  // along the counter-clockwise velocity
  const double yaw_rate = W;
  const double wr = kTwoPi / c.roll_period_s;
  const double wp = kTwoPi / c.pitch_period_s;
  const double roll = c.roll_amplitude_rad * std::sin(wr * t);
  const double roll_rate = c.roll_amplitude_rad * wr * std::cos(wr * t);
  const double pitch = c.pitch_amplitude_rad * std::sin(wp * t);
  const double pitch_rate = c.pitch_amplitude_rad * wp * std::cos(wp * t);

  const Mat3 Rx = rot_x(roll);
  const Mat3 Ry = rot_y(pitch);
  const Mat3 Rz = rot_z(yaw);
  s.R_G_I = Rz * Ry * Rx;
  // R^T dR/dt = (Ry Rx)^T [yaw_rate e_z]x (Ry Rx) + Rx^T [pitch_rate e_y]x Rx + [roll_rate e_x]x.
  s.w_I = (Ry * Rx).transpose() * Vec3(0.0, 0.0, yaw_rate) + Rx.transpose() * Vec3(0.0, pitch_rate, 0.0) +
          Vec3(roll_rate, 0.0, 0.0);
  return s;
}

}  // namespace plv::sim
