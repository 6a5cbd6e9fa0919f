#pragma once
// Consistency and accuracy metrics of one estimate (docs/simulation.md, "Metrics").
//   e     = pose_error(form, truth, estimate)          (6-dof error in the filter's own error form)
//   NEES  = e^T P^-1 e / 6 with P = the filter's pose covariance [th, p]
//   NEES_ori = e_th^T P_thth^-1 e_th / 3,   NEES_pos = e_p^T P_pp^-1 e_p / 3
//   squared errors: |Log(R_true R_est^T)|^2 [rad^2] and |p_true - p_est|^2 [m^2] (form independent)
#include "plv/estimator/state.hpp"
#include "plv/estimator/types.hpp"

namespace plv::sim {

struct PoseMetrics {
  double nees_pose = 0.0;  ///< per degree of freedom (divided by 6)
  double nees_ori = 0.0;   ///< per dof (divided by 3)
  double nees_pos = 0.0;   ///< per dof (divided by 3)
  double sq_pos_err_m2 = 0.0;
  double sq_ori_err_rad2 = 0.0;

  bool finite() const;
};

/// e^T P^-1 e via Cholesky; NaN if P is not symmetric positive definite (or anything is non-finite).
template <int D>
double mahalanobis_sq(const Vec<D>& e, const Mat<D, D>& P);

/// All metrics of an estimate against the truth. P is the filter's [th, p] pose covariance.
PoseMetrics evaluate_pose(ErrorForm form, const Mat3& R_true, const Vec3& p_true, const Mat3& R_est, const Vec3& p_est,
                          const Mat6& P);

}  // namespace plv::sim
