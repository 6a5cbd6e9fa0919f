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

std::optional<LineObservation> observe_line(const SimConfig& cfg, const Mat3& R_G_C, const Vec3& p_C_in_G,
                                            const LineLandmark& l, std::uint64_t track_id) {
  const auto seg = project_segment_if_visible(cfg.camera, R_G_C, p_C_in_G, l.a_in_G, l.b_in_G, cfg.min_line_length_px);
  if (!seg) return std::nullopt;
  LineObservation o;
  o.track_id = track_id;
  o.uv_s = seg->uv_s;
  o.uv_e = seg->uv_e;
  if (l.manhattan_axis >= 0) {
    const Vec3 d_C = R_G_C.transpose().col(l.manhattan_axis);  // the axis direction in C
    if (std::abs(d_C.z()) >= cfg.vp_min_cos_axis) {
      o.has_vp = true;
      o.vp_uv = d_C.head<2>() / d_C.z();
      o.vp_sigma = cfg.vp_sigma_rad * (1.0 + o.vp_uv.squaredNorm());
    }
  }
  return o;
}

SimDataset simulate_run(const SimConfig& cfg, std::uint64_t seed, std::uint64_t run) {
  SimDataset d;
  const CircleTrajectory traj(cfg.trajectory);
  d.landmarks = make_landmarks(cfg.landmarks, seed);
  d.line_landmarks = make_line_landmarks(cfg.lines, seed);

  Rng imu_noise(seed, run, Stream::kImuNoise);
  Rng imu_walk(seed, run, Stream::kImuBiasWalk);
  Rng pixel(seed, run, Stream::kPixelNoise);
  Rng init(seed, run, Stream::kInitialError);
  Rng line_noise(seed, run, Stream::kLineNoise);
  Rng vp_noise(seed, run, Stream::kVpNoise);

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
    f.line_begin = static_cast<int>(d.line_observations.size());
    for (std::size_t j = 0; j < d.line_landmarks.size(); ++j) {
      auto o = observe_line(cfg, R_G_C, p_C_in_G, d.line_landmarks[j], j);
      if (!o) continue;
      if (cfg.pixel_noise) {
        o->uv_s += line_noise.normal2(sigma);
        o->uv_e += line_noise.normal2(sigma);
        if (o->has_vp) o->vp_uv += vp_noise.normal2(o->vp_sigma);
      }
      d.line_observations.push_back(*o);
    }
    f.line_count = static_cast<int>(d.line_observations.size()) - f.line_begin;
    d.frames.push_back(f);
  }
  d.truth0 = d.frames.front().truth;
  d.initial_error = sample_initial_error(cfg.prior, init);
  return d;
}

}  // namespace plv::sim
