#include "plv/render/room_trajectory.hpp"

#include <cmath>
#include <string>

#include "plv/sim/axis_rotations.hpp"

#include "plv/estimator/types.hpp"
#include "plv/sim/rng.hpp"

namespace plv::render {
namespace {

constexpr double kTwoPi = 2.0 * kPi;

using sim::rot_x;
using sim::rot_y;
using sim::rot_z;

// Value and first two derivatives of a channel at motion time u.
void eval(const RoomTrajectory::Channel& c, double u, double* f, double* df, double* ddf) {
  *f = c.offset;
  *df = 0.0;
  *ddf = 0.0;
  for (const auto& t : c.terms) {
    const double s = std::sin(t.omega * u + t.phase), co = std::cos(t.omega * u + t.phase);
    *f += t.amplitude * s;
    *df += t.amplitude * t.omega * co;
    *ddf -= t.amplitude * t.omega * t.omega * s;
  }
}

// The orbit's six channels at motion time u: theta = ch[0] + rate u; (x, y) on the ellipse at theta;
// z = ch[2]; yaw = theta + ch[3]; pitch, roll = ch[4], ch[5].
void eval_orbit(const std::array<RoomTrajectory::Channel, 6>& ch, const RoomTrajectory::Orbit& o, double u, double* f,
                double* df, double* ddf) {
  double th = 0.0, dth = 0.0, ddth = 0.0;
  eval(ch[0], u, &th, &dth, &ddth);
  th += o.rate * u;
  dth += o.rate;
  const double c = std::cos(th), s = std::sin(th);
  f[0] = o.semi_x * c;
  df[0] = -o.semi_x * s * dth;
  ddf[0] = -o.semi_x * (c * dth * dth + s * ddth);
  f[1] = o.semi_y * s;
  df[1] = o.semi_y * c * dth;
  ddf[1] = o.semi_y * (c * ddth - s * dth * dth);
  eval(ch[2], u, &f[2], &df[2], &ddf[2]);
  eval(ch[3], u, &f[3], &df[3], &ddf[3]);
  f[3] += th;
  df[3] += dth;
  ddf[3] += ddth;
  eval(ch[4], u, &f[4], &df[4], &ddf[4]);
  eval(ch[5], u, &f[5], &df[5], &ddf[5]);
}

}  // namespace

const char* to_string(TrajectoryShape s) {
  switch (s) {
    case TrajectoryShape::kSines: return "sines";
    case TrajectoryShape::kOrbit: return "orbit";
  }
  return "?";
}

bool shape_from_string(const std::string& name, TrajectoryShape* s) {
  for (const TrajectoryShape c : {TrajectoryShape::kSines, TrajectoryShape::kOrbit})
    if (name == to_string(c)) {
      *s = c;
      return true;
    }
  return false;
}

RoomTrajectory::RoomTrajectory(std::uint64_t seed, const RoomTrajectoryConfig& cfg) : cfg_(cfg) {
  sim::Rng rng(seed, 0, sim::Stream::kLandmarks);
  const auto ph = [&rng] { return rng.uniform(0.0, kTwoPi); };
  // {offset, {{amplitude, omega = 2 pi / period, phase}, ...}}; periods are mutually incommensurate.
  if (cfg_.shape == TrajectoryShape::kOrbit) {
    // The lap's direction, then theta0 and the phases.
    const double direction = rng.uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0;
    orbit_ = Orbit{2.5, 1.4, direction * kTwoPi / 16.0};
    const double w_theta = kTwoPi / 5.1;
    const double theta0 = ph();
    ch_[0] = Channel{theta0, {Term{0.35 * std::abs(orbit_.rate) / w_theta, w_theta, ph()}, Term{0.0, 0.0, 0.0}}};
    ch_[1] = Channel{0.0, {Term{0.0, 0.0, 0.0}, Term{0.0, 0.0, 0.0}}};
    ch_[2] = Channel{1.4, {Term{0.2, kTwoPi / 6.3, ph()}, Term{0.08, kTwoPi / 2.7, ph()}}};
    ch_[3] = Channel{0.0, {Term{0.15, kTwoPi / 4.1, ph()}, Term{0.0, 0.0, 0.0}}};
    ch_[4] = Channel{0.0, {Term{0.1, kTwoPi / 5.7, ph()}, Term{0.04, kTwoPi / 2.1, ph()}}};
    ch_[5] = Channel{0.0, {Term{0.08, kTwoPi / 7.3, ph()}, Term{0.04, kTwoPi / 3.3, ph()}}};
    return;
  }
  ch_[0] = Channel{0.0, {Term{2.2, kTwoPi / 14.0, ph()}, Term{0.35, kTwoPi / 5.3, ph()}}};
  ch_[1] = Channel{0.0, {Term{1.2, kTwoPi / 11.0, ph()}, Term{0.25, kTwoPi / 4.3, ph()}}};
  ch_[2] = Channel{1.4, {Term{0.25, kTwoPi / 7.7, ph()}, Term{0.1, kTwoPi / 3.1, ph()}}};
  const double heading = ph();
  ch_[3] = Channel{heading, {Term{0.9, kTwoPi / 13.0, ph()}, Term{0.25, kTwoPi / 3.7, ph()}}};
  ch_[4] = Channel{0.0, {Term{0.12, kTwoPi / 6.1, ph()}, Term{0.05, kTwoPi / 2.3, ph()}}};
  ch_[5] = Channel{0.0, {Term{0.08, kTwoPi / 7.9, ph()}, Term{0.04, kTwoPi / 2.9, ph()}}};
}

sim::TrajectoryState RoomTrajectory::at(double t) const {
  // Time warp u(t), r = u', dr = u''.
  double u = 0.0, r = 0.0, dr = 0.0;
  const double T0 = cfg_.rest_s, Tr = cfg_.ramp_s;
  if (!(Tr > 0.0)) {  // in full motion at every t (validate(): rest_s is then 0)
    u = t - T0;
    r = 1.0;
  } else if (t > T0 + Tr) {
    u = t - T0 - 0.5 * Tr;
    r = 1.0;
  } else if (t > T0) {
    const double x = (t - T0) / Tr;
    const double x2 = x * x, x3 = x2 * x, x4 = x3 * x;
    u = Tr * (x4 * x2 - 3.0 * x4 * x + 2.5 * x4);
    r = 6.0 * x4 * x - 15.0 * x4 + 10.0 * x3;
    dr = (30.0 * x4 - 60.0 * x3 + 30.0 * x2) / Tr;
  }
  double f[6], df[6], ddf[6];
  if (cfg_.shape == TrajectoryShape::kOrbit)
    eval_orbit(ch_, orbit_, u, f, df, ddf);
  else
    for (int i = 0; i < 6; ++i) eval(ch_[static_cast<std::size_t>(i)], u, &f[i], &df[i], &ddf[i]);

  sim::TrajectoryState s;
  for (int i = 0; i < 3; ++i) {
    s.p_I_in_G[i] = f[i];
    s.v_I_in_G[i] = df[i] * r;
    s.a_I_in_G[i] = ddf[i] * r * r + df[i] * dr;
  }
  const double yaw = f[3], pitch = f[4], roll = f[5];
  const double yaw_rate = df[3] * r, pitch_rate = df[4] * r, roll_rate = df[5] * r;
  Mat3 R_L_I;
  R_L_I << 0.0, 0.0, 1.0,  //
      0.0, -1.0, 0.0,      //
      1.0, 0.0, 0.0;
  const Mat3 Rx = rot_x(roll), Ry = rot_y(pitch), Rz = rot_z(yaw);
  s.R_G_I = Rz * Ry * Rx * R_L_I;
  const Vec3 w_L = (Ry * Rx).transpose() * Vec3(0.0, 0.0, yaw_rate) + Rx.transpose() * Vec3(0.0, pitch_rate, 0.0) +
                   Vec3(roll_rate, 0.0, 0.0);
  s.w_I = R_L_I.transpose() * w_L;
  return s;
}

}  // namespace plv::render
