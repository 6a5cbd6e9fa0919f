#include "plv/sim/filter_study.hpp"

#include <memory>
#include <vector>

#include "plv/estimator/filter.hpp"
#include "plv/sim/initial_state.hpp"

namespace plv::sim {

RunTrace run_filter_on_dataset(const SimDataset& d, const FilterConfig& filter_cfg, const InitialPrior& filter_prior,
                               InitMode init_mode) {
  RunTrace trace;
  const ErrorForm form = filter_cfg.error_form;
  auto filter = std::make_unique<Filter<kSimWindow>>(filter_cfg);
  ImuState x0;
  Mat<15, 15> P0;
  if (init_mode == InitMode::kPerFilterForm) {
    x0 = perturbed_estimate(form, d.truth0, d.initial_error);
    P0 = filter_prior.covariance();
  } else {
    x0 = perturbed_estimate(ErrorForm::kStandard, d.truth0, d.initial_error);
    P0 = covariance_in_form(form, filter_prior.covariance(), x0);
  }
  x0.t_ns = d.truth0.t_ns;
  filter->initialize(x0, P0);

  std::vector<PointObservation> obs;
  std::size_t next_imu = 0;
  trace.steps.reserve(d.frames.empty() ? 0 : d.frames.size() - 1);
  for (std::size_t k = 0; k < d.frames.size(); ++k) {
    const SimFrame& f = d.frames[k];
    // Every IMU sample up to and including the one taken at the frame instant.
    while (next_imu < d.imu.size() && d.imu[next_imu].t_ns <= f.t_ns) filter->add_imu(d.imu[next_imu++]);
    obs.resize(static_cast<std::size_t>(f.obs_count));
    const PointMeasurement* m = d.frame_obs(f);
    for (int i = 0; i < f.obs_count; ++i) {
      obs[static_cast<std::size_t>(i)].track_id = m[i].track_id;
      obs[static_cast<std::size_t>(i)].uv = m[i].uv;
    }
    const FrameReport rep = filter->add_frame(f.t_ns, obs.data(), f.obs_count, d.frame_lines(f), f.line_count);
    if (!rep.accepted) {
      trace.ok = false;
      trace.message = "frame " + std::to_string(k) + " rejected by the filter";
      break;
    }
    trace.tracks_used += static_cast<std::uint64_t>(rep.tracks_used);
    trace.tracks_chi2 += static_cast<std::uint64_t>(rep.tracks_chi2);
    trace.tracks_geometry += static_cast<std::uint64_t>(rep.tracks_geometry);
    trace.updates += rep.updated ? 1U : 0U;
    trace.lines_used += static_cast<std::uint64_t>(rep.lines_used);
    trace.lines_chi2 += static_cast<std::uint64_t>(rep.lines_chi2);
    trace.lines_geometry += static_cast<std::uint64_t>(rep.lines_geometry);
    trace.vp_rows += static_cast<std::uint64_t>(rep.vp_rows);
    if (k == 0) continue;  // the initial pose: position known exactly, nothing to evaluate
    const ImuState& x = filter->imu();
    const PoseMetrics pm =
        evaluate_pose(form, f.truth.R_G_I, f.truth.p_I_in_G, x.R_G_I, x.p_I_in_G, filter->pose_covariance());
    if (!pm.finite()) {
      trace.ok = false;
      trace.message = "non-finite estimate or covariance at frame " + std::to_string(k);
      break;
    }
    trace.steps.push_back(pm);
  }
  return trace;
}

StudyResult run_study(const MonteCarloConfig& cfg) {
  const FilterConfig base = cfg.filter ? *cfg.filter : matched_filter_config(cfg.sim);
  const InitialPrior prior = cfg.filter_prior ? *cfg.filter_prior : cfg.sim.prior;
  return run_study_with(cfg, [&](const SimDataset& d, std::size_t v) {
    FilterConfig fc = base;
    fc.error_form = cfg.variants[v].form;
    fc.use_lines = cfg.variants[v].use_lines;
    fc.use_vps = cfg.variants[v].use_vps;
    return run_filter_on_dataset(d, fc, prior, cfg.init_mode);
  });
}

}  // namespace plv::sim
