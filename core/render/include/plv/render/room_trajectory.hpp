#pragma once
// The rendered sequence's trajectory (docs/render.md): at rest for `rest_s`, then a smooth start into
// sums of sinusoids in position and yaw / pitch / roll.
//
// Motion time u(t) warps the clock: u' = r(t) ramps from 0 to 1 over [rest_s, rest_s + ramp_s] with
// the quintic smoothstep r = 6 x^5 - 15 x^4 + 10 x^3 (x the fraction of the ramp), so
//   u(t) = 0 (t <= T0),  u = Tr (x^6 - 3 x^5 + 5/2 x^4) (ramp),  u = t - T0 - Tr / 2 (after).
// Position and angles are functions f(u) = c + sum_i A_i sin(w_i u + phi_i), hence
//   p = f(u),  v = f'(u) r,  a = f''(u) r^2 + f'(u) r'
// exactly (r is C2, so p is C2 and the IMU samples are exact derivatives). Attitude:
//   R_G_I = Rz(yaw) Ry(pitch) Rx(roll) R_L_I,
// R_L_I the mounting of the IMU in a level frame L (x forward, z up): EuRoC's IMU x up, z forward
// (its camera looks along IMU z), so R_L_I = [e_z, -e_y, e_x] (columns). Body rates:
//   w_L = (Ry Rx)^T (0, 0, yaw') + Rx^T (0, pitch', 0) + (roll', 0, 0),   w_I = R_L_I^T w_L.
// The seed picks the phases phi_i and the initial heading; amplitudes are fixed, so the path stays in
// |x| <= 2.55 m, |y| <= 1.45 m, z in [1.0, 1.8] m (the room's free zone, scene.hpp).
#include <array>
#include <cstdint>

#include "plv/sim/trajectory.hpp"

namespace plv::render {

struct RoomTrajectoryConfig {
  double rest_s = 1.0;  ///< at rest for this long (a static initializer's window)
  double ramp_s = 1.5;  ///< smooth start from rest to full motion
};

class RoomTrajectory {
 public:
  RoomTrajectory(std::uint64_t seed, const RoomTrajectoryConfig& cfg = {});

  /// Truth t_s seconds after the start (t_s < 0 is at rest as well).
  sim::TrajectoryState at(double t_s) const;
  const RoomTrajectoryConfig& config() const { return cfg_; }

  /// One sinusoid term of a channel.
  struct Term {
    double amplitude, omega, phase;
  };
  static constexpr int kTerms = 2;
  struct Channel {
    double offset;
    std::array<Term, kTerms> terms;
  };

 private:
  RoomTrajectoryConfig cfg_;
  std::array<Channel, 6> ch_{};  ///< x, y, z, yaw, pitch, roll
};

}  // namespace plv::render
