#pragma once
// The Monte-Carlo study with PLV's filter (plv::Filter<kSimWindow>): the in-process entry point for
// plv_sim and for consistency tests.
//   MonteCarloConfig cfg;  cfg.runs = 4;  cfg.sim.trajectory.loops = 2;
//   const StudyResult r = run_study(cfg);   // r.find("iekf")->anees_pose ...
#include "plv/sim/monte_carlo.hpp"

namespace plv::sim {

/// Sliding-window size of the study (paper Sec. VII-A: 20).
inline constexpr int kSimWindow = 20;

/// Run one filter of the given form over a dataset: initialise from the perturbed truth (InitMode)
/// with P0 from filter_prior, feed every IMU sample, then each frame; record metrics at frames 1 .. K-1.
RunTrace run_filter_on_dataset(const SimDataset& d, const FilterConfig& filter_cfg, const InitialPrior& filter_prior,
                               InitMode init_mode = InitMode::kPerFilterForm);

/// run_study_with() using run_filter_on_dataset() for every variant.
StudyResult run_study(const MonteCarloConfig& cfg);

}  // namespace plv::sim
