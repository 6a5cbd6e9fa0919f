#pragma once
// The metrics plv_replay prints and plv_eval computes for any TUM trajectory against an ASL ground
// truth (both through plv::eval): position ATE RMSE after SE3 and after 4-DoF (position + yaw)
// alignment, rotation RMSE (under SE3 alignment), RPE over fixed travelled distances, and the drift
// from the start (the estimate's displacement against the ground truth's, anchored at the first pose).
#include <string>
#include <vector>

#include "plv/eval/metrics.hpp"

namespace plv::replay {

struct TrajectoryMetrics {
  bool ok = false;
  std::string message;  ///< why not ok
  int pairs = 0;        ///< associated poses
  int unmatched = 0;    ///< estimates outside the ground truth
  double duration_s = 0.0;
  double path_length_m = 0.0;  ///< of the associated ground truth
  plv::eval::AteResult ate_se3, ate_posyaw;
  std::vector<plv::eval::RpeResult> rpe;
  double drift_max_m = 0.0;  ///< max |dp_est(t) - R0 dp_gt(t)|, dp from the first pose, R0 the first poses' rotation
  double drift_end_m = 0.0;  ///< the same at the last pose
};

inline const std::vector<double>& rpe_distances_m() {
  static const std::vector<double> d = {1.0, 2.0, 5.0};
  return d;
}

TrajectoryMetrics evaluate_trajectory(const plv::eval::Trajectory& est, const plv::eval::Trajectory& gt);

/// The summary table (stdout).
void print_metrics(const TrajectoryMetrics& m);

}  // namespace plv::replay
