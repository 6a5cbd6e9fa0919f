#pragma once
// Monte-Carlo consistency study (docs/simulation.md, "Monte-Carlo study").
//
// For run r in [0, runs) one dataset is simulated from (seed, r) and every variant's filter runs on
// that same dataset (same truth, same noise, same initial error vector). Per camera frame k >= 1 the
// pose metrics are recorded; averaging over the runs gives ANEES(t) and RMSE(t).
// Runs are spread over `threads` worker threads; results are stored per run and reduced in run
// order afterwards, so they do not depend on the thread count.
//
// This header is filter independent: run_study_with() takes the function that runs one variant on
// one dataset. run_study() in plv/sim/filter_study.hpp plugs in plv::Filter.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "plv/estimator/config.hpp"
#include "plv/estimator/state.hpp"
#include "plv/sim/pose_metrics.hpp"
#include "plv/sim/scenario.hpp"
#include "plv/vio/variant.hpp"

namespace plv::sim {

// The filter variants live with the VIO system (plv/vio/variant.hpp, OpenCV-free); the study uses them
// under its own namespace.
using plv::vio::known_variant_names;
using plv::vio::Variant;
using plv::vio::variant_from_name;

struct MonteCarloConfig {
  SimConfig sim;
  std::vector<Variant> variants = {{"msckf", ErrorForm::kStandard},
                                   {"iekf", ErrorForm::kRightInvariant}};  ///< points only
  int runs = 30;
  std::uint64_t seed = 1;
  int threads = 2;
  /// Filter configuration; error_form is overwritten per variant. Empty: matched_filter_config(sim).
  std::optional<FilterConfig> filter;
  /// P0 given to the filter. Empty: sim.prior (the distribution the initial error is drawn from).
  std::optional<InitialPrior> filter_prior;
  /// How the variants' initial estimates are made from the run's initial error (see InitMode).
  InitMode init_mode = InitMode::kPerFilterForm;
  /// Called after each finished run (from worker threads, serialised): (runs done, runs total).
  std::function<void(int, int)> progress;
};

/// The filter configuration that models the simulator exactly (IMU noise, gravity, T_I_C, pixel, line
/// and VP sigmas; the VP sigma also comes with each observation).
FilterConfig matched_filter_config(const SimConfig& sim);

/// What one filter run produced: metrics for frames 1 .. K-1 (frame 0 is the known initial pose).
struct RunTrace {
  std::vector<PoseMetrics> steps;
  bool ok = true;       ///< false if the filter diverged (non-finite state or covariance)
  std::string message;  ///< reason when !ok
  // Filter bookkeeping summed over the run (0 if the runner does not report it).
  std::uint64_t tracks_used = 0;
  std::uint64_t tracks_chi2 = 0;      ///< tracks rejected by the Mahalanobis gate
  std::uint64_t tracks_geometry = 0;  ///< tracks rejected by triangulation checks
  std::uint64_t updates = 0;          ///< frames with an EKF update
  std::uint64_t lines_used = 0;
  std::uint64_t lines_chi2 = 0;
  std::uint64_t lines_geometry = 0;
  std::uint64_t vp_rows = 0;  ///< VP measurement rows stacked
};

/// Averages over the (successful) runs at one camera step.
struct StepStats {
  double t_s = 0.0;         ///< time since t0
  double anees_pose = 0.0;  ///< per dof
  double anees_ori = 0.0;
  double anees_pos = 0.0;
  double rmse_pos_m = 0.0;
  double rmse_ori_deg = 0.0;
};

struct VariantResult {
  Variant variant;
  std::vector<StepStats> steps;
  int runs = 0;                       ///< runs averaged
  int failed_runs = 0;                ///< runs excluded because the filter diverged
  std::vector<std::string> failures;  ///< "run r: message"
  // Filter bookkeeping summed over the averaged runs.
  std::uint64_t tracks_used = 0, tracks_chi2 = 0, tracks_geometry = 0, updates = 0;
  std::uint64_t lines_used = 0, lines_chi2 = 0, lines_geometry = 0, vp_rows = 0;
  // Whole-run figures: means over time of ANEES(t); RMSE over all steps and runs.
  double anees_pose = 0.0, anees_orientation = 0.0, anees_position = 0.0;
  double anees_pose_min = 0.0, anees_pose_max = 0.0;
  double anees_orientation_min = 0.0, anees_orientation_max = 0.0;
  double anees_position_min = 0.0, anees_position_max = 0.0;
  double rmse_position_m = 0.0, rmse_orientation_deg = 0.0;
};

struct StudyResult {
  std::vector<VariantResult> variants;
  std::vector<Vec3> landmarks;  ///< of the study (same for every run)
  std::vector<LineLandmark> line_landmarks;
  std::vector<Vec3> true_positions;  ///< true IMU positions at the camera frames (for plots)
  const VariantResult* find(const std::string& name) const;
};

/// Runs variant `variant_index` of cfg.variants on one dataset.
using RunVariantFn = std::function<RunTrace(const SimDataset&, std::size_t variant_index)>;

/// The study with a caller-provided filter runner. Throws std::invalid_argument on a bad config and
/// rethrows the first exception of a worker.
StudyResult run_study_with(const MonteCarloConfig& cfg, const RunVariantFn& run_variant);

/// Reduce per-run traces (index = run) of one variant; `times_s` are the step times.
VariantResult reduce_runs(const Variant& v, const std::vector<RunTrace>& traces, const std::vector<double>& times_s);

}  // namespace plv::sim
