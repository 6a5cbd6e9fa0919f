#include "plv/sim/scenario.hpp"

#include <cmath>

namespace plv::sim {

int imu_sample_count(const SimConfig& cfg) {
  const double n = std::round(cfg.trajectory.duration_s() * cfg.imu.rate_hz);
  return static_cast<int>(n) + 1;
}

ImuState truth_state(const CircleTrajectory& traj, TimeNs t0_ns, TimeNs t_ns, const ImuBias& bias) {
  const TrajectoryState s = traj.at(ns_to_s(t_ns - t0_ns));
  ImuState x;
  x.t_ns = t_ns;
  x.R_G_I = s.R_G_I;
  x.v_I_in_G = s.v_I_in_G;
  x.p_I_in_G = s.p_I_in_G;
  x.b_g = bias.b_g;
  x.b_a = bias.b_a;
  return x;
}

SimDataset simulate_run(const SimConfig& cfg, std::uint64_t seed, std::uint64_t run) {
  SimDataset d;
  const CircleTrajectory traj(cfg.trajectory);
  d.landmarks = make_landmarks(cfg.landmarks, seed);

  Rng imu_noise(seed, run, Stream::kImuNoise);
  Rng imu_walk(seed, run, Stream::kImuBiasWalk);
  Rng pixel(seed, run, Stream::kPixelNoise);
  Rng init(seed, run, Stream::kInitialError);

  const int n_imu = imu_sample_count(cfg);
  std::vector<ImuBias> biases;
  d.imu = simulate_imu(traj, cfg.imu, cfg.t0_ns, n_imu, imu_noise, imu_walk, &biases);

  const double sigma = cfg.camera.sigma_norm();
  const int per = cfg.imu_per_frame > 0 ? cfg.imu_per_frame : 1;
  d.frames.reserve(static_cast<std::size_t>(n_imu / per) + 1);
  for (int k = 0; k < n_imu; k += per) {
    SimFrame f;
    f.imu_index = k;
    f.t_ns = d.imu[static_cast<std::size_t>(k)].t_ns;
    f.truth = truth_state(traj, cfg.t0_ns, f.t_ns, biases[static_cast<std::size_t>(k)]);
    f.obs_begin = static_cast<int>(d.observations.size());
    Mat3 R_G_C;
    Vec3 p_C_in_G;
    camera_pose(cfg.camera.T_I_C, f.truth.R_G_I, f.truth.p_I_in_G, R_G_C, p_C_in_G);
    for (std::size_t j = 0; j < d.landmarks.size(); ++j) {
      const auto uv = project_if_visible(cfg.camera, R_G_C, p_C_in_G, d.landmarks[j]);
      if (!uv) continue;
      PointMeasurement m;
      m.track_id = j;
      m.uv = *uv;
      if (cfg.pixel_noise) m.uv += pixel.normal2(sigma);
      d.observations.push_back(m);
    }
    f.obs_count = static_cast<int>(d.observations.size()) - f.obs_begin;
    d.frames.push_back(f);
  }
  d.truth0 = d.frames.front().truth;
  d.initial_error = sample_initial_error(cfg.prior, init);
  return d;
}

}  // namespace plv::sim
