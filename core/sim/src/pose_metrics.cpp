#include "plv/sim/pose_metrics.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

namespace plv::sim {

bool PoseMetrics::finite() const {
  return std::isfinite(nees_pose) && std::isfinite(nees_ori) && std::isfinite(nees_pos) &&
         std::isfinite(sq_pos_err_m2) && std::isfinite(sq_ori_err_rad2);
}

template <int D>
double mahalanobis_sq(const Vec<D>& e, const Mat<D, D>& P) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (!e.allFinite() || !P.allFinite()) return kNaN;
  const Mat<D, D> S = 0.5 * (P + P.transpose());
  const Eigen::LLT<Mat<D, D>> llt(S);
  if (llt.info() != Eigen::Success) return kNaN;
  const Vec<D> y = llt.matrixL().solve(e);
  return y.squaredNorm();
}

template double mahalanobis_sq<3>(const Vec<3>&, const Mat<3, 3>&);
template double mahalanobis_sq<6>(const Vec<6>&, const Mat<6, 6>&);

PoseMetrics evaluate_pose(ErrorForm form, const Mat3& R_true, const Vec3& p_true, const Mat3& R_est, const Vec3& p_est,
                          const Mat6& P) {
  const Vec6 e = pose_error(form, R_true, p_true, R_est, p_est);
  PoseMetrics m;
  m.nees_pose = mahalanobis_sq<6>(e, P) / 6.0;
  const Vec3 e_th = e.head<3>();
  const Vec3 e_p = e.tail<3>();
  const Mat3 P_th = P.topLeftCorner<3, 3>();
  const Mat3 P_p = P.bottomRightCorner<3, 3>();
  m.nees_ori = mahalanobis_sq<3>(e_th, P_th) / 3.0;
  m.nees_pos = mahalanobis_sq<3>(e_p, P_p) / 3.0;
  m.sq_ori_err_rad2 = so3::Log(R_true * R_est.transpose()).squaredNorm();
  m.sq_pos_err_m2 = (p_true - p_est).squaredNorm();
  return m;
}

}  // namespace plv::sim
