#pragma once
// The rendered sequence's trajectory (docs/render.md): at rest for `rest_s`, then a smooth start into
// one of two shapes of motion (`TrajectoryShape`), or (ramp_s = 0) in full motion from the first sample.
//
// Motion time u(t) warps the clock: u' = r(t) ramps from 0 to 1 over [rest_s, rest_s + ramp_s] with
// the quintic smoothstep r = 6 x^5 - 15 x^4 + 10 x^3 (x the fraction of the ramp), so
//   u(t) = 0 (t <= T0),  u = Tr (x^6 - 3 x^5 + 5/2 x^4) (ramp),  u = t - T0 - Tr / 2 (after).
// With ramp_s = 0 (and rest_s = 0: a velocity cannot jump) u = t for every t, so the motion is already
// at full speed at t = 0. Position and angles are smooth functions f(u) of motion time, hence
//   p = f(u),  v = f'(u) r,  a = f''(u) r^2 + f'(u) r'
// exactly (r is C2, so p is C2 and the IMU samples are exact derivatives). Attitude:
//   R_G_I = Rz(yaw) Ry(pitch) Rx(roll) R_L_I,
// R_L_I the mounting of the IMU in a level frame L (x forward, z up): EuRoC's IMU x up, z forward
// (its camera looks along IMU z), so R_L_I = [e_z, -e_y, e_x] (columns). Body rates:
//   w_L = (Ry Rx)^T (0, 0, yaw') + Rx^T (0, pitch', 0) + (roll', 0, 0),   w_I = R_L_I^T w_L.
//
// Shapes (the seed picks the phases, headings and direction; amplitudes are fixed):
// - kSines: every channel (x, y, z, yaw, pitch, roll) a sum of two sinusoids about a seed-random heading;
//   the path stays in |x| <= 2.55 m, |y| <= 1.45 m, z in [1.05, 1.75] m (the room's free zone, scene.hpp).
// - kOrbit: laps of the ellipse x = 2.5 cos(theta), y = 1.4 sin(theta) about the room's centre, with
//   theta(u) = theta0 + s w u + A sin(w_t u + phi): 16 s a lap on average, the angular rate varying by
//   +-35 % over 5.1 s (A w_t = 0.35 w), direction s = +-1 and theta0 from the seed; the camera looks
//   outwards at the walls (yaw = theta + 0.15 rad / 4.1 s); z, pitch and roll sums of two sinusoids;
//   |x| <= 2.5 m, |y| <= 1.4 m, z in [1.12, 1.68] m.
#include <array>
#include <cstdint>
#include <string>

#include "plv/sim/trajectory.hpp"

namespace plv::render {

enum class TrajectoryShape {
  kSines,  ///< sums of sinusoids about one heading (the default)
  kOrbit,  ///< laps of an ellipse about the room's centre, looking outwards at the walls
};

/// "sines", "orbit".
const char* to_string(TrajectoryShape s);
/// The shape named by to_string(); false (and *s unchanged) for any other name.
bool shape_from_string(const std::string& name, TrajectoryShape* s);

struct RoomTrajectoryConfig {
  double rest_s = 1.0;  ///< at rest for this long (a static initializer's window)
  double ramp_s = 1.5;  ///< smooth start from rest to full motion; 0 (with rest_s 0): in full motion at t = 0
  TrajectoryShape shape = TrajectoryShape::kSines;
};

class RoomTrajectory {
 public:
  RoomTrajectory(std::uint64_t seed, const RoomTrajectoryConfig& cfg = {});

  /// Truth t_s seconds after the start (t_s < 0 is at rest as well; with ramp_s = 0 the motion's own
  /// continuation backwards).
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
  /// The orbit's ellipse: semi-axes along x and y [m], mean angular rate [rad/s] (signed: direction).
  struct Orbit {
    double semi_x = 0.0, semi_y = 0.0, rate = 0.0;
  };

 private:
  RoomTrajectoryConfig cfg_;
  /// kSines: x, y, z, yaw, pitch, roll. kOrbit: theta's periodic part, unused, z, yaw about theta, pitch, roll.
  std::array<Channel, 6> ch_{};
  Orbit orbit_;
};

}  // namespace plv::render
