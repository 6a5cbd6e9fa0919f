#pragma once
// Accuracy metrics of an associated trajectory pair (est[i], gt[i] at the same time):
//   ATE: RMSE of |p_gt - (R p_est + t)| after an alignment (SE3 or 4-DoF), and the RMSE of the
//        rotation error angle |Log(R_gt (R R_est)^T)| under the same alignment;
//   RPE over fixed travelled distances d (alignment-free, as in the KITTI / evo "delta in metres"
//        protocol): for each start i the first j whose ground-truth path length from i is >= d, the
//        relative-pose error E = (T_gt_i^-1 T_gt_j)^-1 (T_est_i^-1 T_est_j); its translation norm
//        and rotation angle.
#include <vector>

#include "plv/eval/alignment.hpp"
#include "plv/eval/trajectory.hpp"

namespace plv::eval {

struct AteResult {
  bool ok = false;
  Alignment alignment;
  double position_rmse_m = 0.0;
  double position_max_m = 0.0;
  double rotation_rmse_deg = 0.0;
  int pairs = 0;
};

enum class AlignMode { kSe3, kPositionYaw, kNone };

AteResult absolute_trajectory_error(const Association& a, AlignMode mode);

struct RpeResult {
  double distance_m = 0.0;  ///< the travelled distance d
  int pairs = 0;            ///< (i, j) pairs used
  double translation_rmse_m = 0.0;
  double translation_mean_m = 0.0;
  double translation_max_m = 0.0;
  double rotation_rmse_deg = 0.0;
};

/// RPE for each distance (pairs = 0 where the trajectory is shorter than the distance).
std::vector<RpeResult> relative_pose_error(const Association& a, const std::vector<double>& distances_m);

/// Length of the ground-truth path.
double path_length_m(const Trajectory& t);

}  // namespace plv::eval
