#include "plv/sim/monte_carlo.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include "plv/estimator/types.hpp"

namespace plv::sim {

FilterConfig matched_filter_config(const SimConfig& sim) {
  FilterConfig f;
  f.imu_noise = sim.imu.noise;
  f.gravity_in_G = sim.imu.gravity_in_G;
  f.T_I_C = sim.camera.T_I_C;
  f.pixel_sigma_norm = sim.camera.sigma_norm();
  f.line_sigma_norm = sim.camera.sigma_norm();  // endpoint noise, isotropic: its normal part has the same sigma
  f.vp_sigma_norm = sim.vp_sigma_rad;           // the VP at the image centre; observations carry their own
  return f;
}

const VariantResult* StudyResult::find(const std::string& name) const {
  for (const VariantResult& v : variants) {
    if (v.variant.name == name) return &v;
  }
  return nullptr;
}

VariantResult reduce_runs(const Variant& v, const std::vector<RunTrace>& traces, const std::vector<double>& times_s) {
  constexpr double kRadToDeg = 180.0 / kPi;
  VariantResult out;
  out.variant = v;
  const std::size_t K = times_s.size();
  std::vector<double> s_pose(K, 0.0), s_ori(K, 0.0), s_pos(K, 0.0), s_ep(K, 0.0), s_eo(K, 0.0);
  for (std::size_t r = 0; r < traces.size(); ++r) {  // fixed order: independent of the thread count
    const RunTrace& t = traces[r];
    bool ok = t.ok && t.steps.size() == K;
    std::string why = t.message;
    if (ok) {
      for (const PoseMetrics& m : t.steps) {
        if (!m.finite()) {
          ok = false;
          why = "non-finite metrics";
          break;
        }
      }
    } else if (t.ok) {
      why = "trace has " + std::to_string(t.steps.size()) + " steps, expected " + std::to_string(K);
    }
    if (!ok) {
      ++out.failed_runs;
      out.failures.push_back("run " + std::to_string(r) + ": " + why);
      continue;
    }
    ++out.runs;
    out.tracks_used += t.tracks_used;
    out.tracks_chi2 += t.tracks_chi2;
    out.tracks_geometry += t.tracks_geometry;
    out.updates += t.updates;
    out.lines_used += t.lines_used;
    out.lines_chi2 += t.lines_chi2;
    out.lines_geometry += t.lines_geometry;
    out.vp_rows += t.vp_rows;
    for (std::size_t k = 0; k < K; ++k) {
      const PoseMetrics& m = t.steps[k];
      s_pose[k] += m.nees_pose;
      s_ori[k] += m.nees_ori;
      s_pos[k] += m.nees_pos;
      s_ep[k] += m.sq_pos_err_m2;
      s_eo[k] += m.sq_ori_err_rad2;
    }
  }
  if (out.runs == 0 || K == 0) return out;
  const double n = static_cast<double>(out.runs);
  out.steps.resize(K);
  double sum_pose = 0.0, sum_ori = 0.0, sum_pos = 0.0, sum_ep = 0.0, sum_eo = 0.0;
  for (std::size_t k = 0; k < K; ++k) {
    StepStats& s = out.steps[k];
    s.t_s = times_s[k];
    s.anees_pose = s_pose[k] / n;
    s.anees_ori = s_ori[k] / n;
    s.anees_pos = s_pos[k] / n;
    s.rmse_pos_m = std::sqrt(s_ep[k] / n);
    s.rmse_ori_deg = std::sqrt(s_eo[k] / n) * kRadToDeg;
    sum_pose += s.anees_pose;
    sum_ori += s.anees_ori;
    sum_pos += s.anees_pos;
    sum_ep += s_ep[k] / n;
    sum_eo += s_eo[k] / n;
  }
  const double nk = static_cast<double>(K);
  out.anees_pose = sum_pose / nk;
  out.anees_orientation = sum_ori / nk;
  out.anees_position = sum_pos / nk;
  out.rmse_position_m = std::sqrt(sum_ep / nk);
  out.rmse_orientation_deg = std::sqrt(sum_eo / nk) * kRadToDeg;
  const auto minmax = [&](double StepStats::*field, double& lo, double& hi) {
    lo = hi = out.steps.front().*field;
    for (const StepStats& s : out.steps) {
      lo = std::min(lo, s.*field);
      hi = std::max(hi, s.*field);
    }
  };
  minmax(&StepStats::anees_pose, out.anees_pose_min, out.anees_pose_max);
  minmax(&StepStats::anees_ori, out.anees_orientation_min, out.anees_orientation_max);
  minmax(&StepStats::anees_pos, out.anees_position_min, out.anees_position_max);
  return out;
}

StudyResult run_study_with(const MonteCarloConfig& cfg, const RunVariantFn& run_variant) {
  if (cfg.runs <= 0) throw std::invalid_argument("run_study: runs must be positive");
  if (cfg.variants.empty()) throw std::invalid_argument("run_study: no variants");
  if (cfg.sim.trajectory.loops <= 0) throw std::invalid_argument("run_study: loops must be positive");
  if (!run_variant) throw std::invalid_argument("run_study: no variant runner");

  const std::size_t V = cfg.variants.size();
  const std::size_t M = static_cast<std::size_t>(cfg.runs);
  std::vector<std::vector<RunTrace>> traces(V, std::vector<RunTrace>(M));

  StudyResult result;
  std::vector<double> times_s;
  {
    // Run-independent parts: landmarks, frame times, true positions (pure functions of the config).
    const SimDataset d0 = simulate_run(cfg.sim, cfg.seed, 0);
    result.landmarks = d0.landmarks;
    result.line_landmarks = d0.line_landmarks;
    for (std::size_t k = 0; k < d0.frames.size(); ++k) {
      result.true_positions.push_back(d0.frames[k].truth.p_I_in_G);
      if (k >= 1) times_s.push_back(ns_to_s(d0.frames[k].t_ns - d0.frames[0].t_ns));
    }
  }

  std::atomic<std::size_t> next{0};
  std::atomic<bool> abort{false};
  std::mutex mu;
  std::exception_ptr first_error;
  int done = 0;
  const auto worker = [&]() {
    for (;;) {
      if (abort.load()) return;
      const std::size_t r = next.fetch_add(1);
      if (r >= M) return;
      try {
        const SimDataset d = simulate_run(cfg.sim, cfg.seed, r);
        for (std::size_t v = 0; v < V; ++v) traces[v][r] = run_variant(d, v);
        const std::lock_guard<std::mutex> lock(mu);
        ++done;
        if (cfg.progress) cfg.progress(done, cfg.runs);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mu);
        if (!first_error) first_error = std::current_exception();
        abort.store(true);
        return;
      }
    }
  };
  const int nthreads = std::max(1, std::min(cfg.threads, cfg.runs));
  if (nthreads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(nthreads));
    for (int i = 0; i < nthreads; ++i) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
  }
  if (first_error) std::rethrow_exception(first_error);

  for (std::size_t v = 0; v < V; ++v) result.variants.push_back(reduce_runs(cfg.variants[v], traces[v], times_s));
  return result;
}

}  // namespace plv::sim
