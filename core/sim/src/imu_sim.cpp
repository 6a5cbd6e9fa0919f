#include "plv/sim/imu_sim.hpp"

#include <cmath>

namespace plv::sim {

void ideal_imu(const TrajectoryState& s, const Vec3& gravity_in_G, Vec3& w_I, Vec3& f_I) {
  w_I = s.w_I;
  f_I = s.R_G_I.transpose() * (s.a_I_in_G - gravity_in_G);
}

std::vector<ImuSample> simulate_imu(const CircleTrajectory& traj, const ImuSimConfig& cfg, TimeNs t0_ns, int count,
                                    Rng& noise_rng, Rng& walk_rng, std::vector<ImuBias>* biases) {
  return simulate_imu([&traj](double t_s) { return traj.at(t_s); }, cfg, t0_ns, count, noise_rng, walk_rng, biases);
}

std::vector<ImuSample> simulate_imu(const std::function<TrajectoryState(double)>& truth, const ImuSimConfig& cfg,
                                    TimeNs t0_ns, int count, Rng& noise_rng, Rng& walk_rng,
                                    std::vector<ImuBias>* biases) {
  const TimeNs dt_ns = cfg.dt_ns();
  const double dt = ns_to_s(dt_ns);
  const double sg = cfg.noise.gyro_noise_density / std::sqrt(dt);
  const double sa = cfg.noise.accel_noise_density / std::sqrt(dt);
  const double swg = cfg.noise.gyro_random_walk * std::sqrt(dt);
  const double swa = cfg.noise.accel_random_walk * std::sqrt(dt);

  std::vector<ImuSample> out(static_cast<std::size_t>(count));
  if (biases != nullptr) biases->assign(static_cast<std::size_t>(count), ImuBias{});
  Vec3 bg = cfg.b_g0;
  Vec3 ba = cfg.b_a0;
  for (int k = 0; k < count; ++k) {
    const TimeNs dk = dt_ns * static_cast<TimeNs>(k);
    const TrajectoryState s = truth(ns_to_s(dk));
    Vec3 w, f;
    ideal_imu(s, cfg.gravity_in_G, w, f);
    ImuSample& m = out[static_cast<std::size_t>(k)];
    m.t_ns = t0_ns + dk;
    m.gyro_rad_s = w + bg;
    m.accel_m_s2 = f + ba;
    if (cfg.white_noise) {
      const Vec3 ng = noise_rng.normal3(sg);
      const Vec3 na = noise_rng.normal3(sa);
      m.gyro_rad_s += ng;
      m.accel_m_s2 += na;
    }
    if (biases != nullptr) (*biases)[static_cast<std::size_t>(k)] = ImuBias{bg, ba};
    if (cfg.bias_walk) {
      const Vec3 wg = walk_rng.normal3(swg);
      const Vec3 wa = walk_rng.normal3(swa);
      bg += wg;
      ba += wa;
    }
  }
  return out;
}

}  // namespace plv::sim
