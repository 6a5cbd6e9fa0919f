#pragma once
// Aligning an estimated trajectory to the ground truth before computing the ATE:
//   SE3 (Umeyama 1991 without scale): the rotation and translation that minimise
//       sum_i |p_gt_i - (R p_est_i + t)|^2;
//   4-DoF (position + yaw, as VIO is observable up to them): the same with R a rotation about the
//       gravity axis z of W only.
#include <vector>

#include "plv/estimator/types.hpp"

namespace plv::eval {

/// x_gt = R x_est + t.
struct Alignment {
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  bool ok = false;  ///< false with fewer than 2 (4-DoF) / 3 (SE3) distinct points
};

Alignment align_se3(const std::vector<Vec3>& est, const std::vector<Vec3>& gt);
Alignment align_position_yaw(const std::vector<Vec3>& est, const std::vector<Vec3>& gt);

}  // namespace plv::eval
