#include "plv/eval/alignment.hpp"

#include <Eigen/SVD>
#include <cmath>

namespace plv::eval {

namespace {

void centroids(const std::vector<Vec3>& est, const std::vector<Vec3>& gt, Vec3& me, Vec3& mg) {
  me.setZero();
  mg.setZero();
  for (std::size_t i = 0; i < est.size(); ++i) {
    me += est[i];
    mg += gt[i];
  }
  me /= static_cast<double>(est.size());
  mg /= static_cast<double>(est.size());
}

}  // namespace

Alignment align_se3(const std::vector<Vec3>& est, const std::vector<Vec3>& gt) {
  Alignment a;
  if (est.size() != gt.size() || est.size() < 3) return a;
  Vec3 me, mg;
  centroids(est, gt, me, mg);
  Mat3 S = Mat3::Zero();  // cross-covariance sum (gt - mg)(est - me)^T
  for (std::size_t i = 0; i < est.size(); ++i) S.noalias() += (gt[i] - mg) * (est[i] - me).transpose();
  const Eigen::JacobiSVD<Mat3> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec3 sv = svd.singularValues();
  if (!(sv(1) > 1e-12 * std::max(1.0, sv(0)))) return a;  // collinear points: rotation about the line free
  Mat3 D = Mat3::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) D(2, 2) = -1.0;
  a.R = svd.matrixU() * D * svd.matrixV().transpose();
  a.t = mg - a.R * me;
  a.ok = a.R.allFinite() && a.t.allFinite();
  return a;
}

Alignment align_position_yaw(const std::vector<Vec3>& est, const std::vector<Vec3>& gt) {
  Alignment a;
  if (est.size() != gt.size() || est.size() < 2) return a;
  Vec3 me, mg;
  centroids(est, gt, me, mg);
  // With x, y of the centred points: yaw = atan2(sum (e x g)_z, sum e . g) maximises the correlation.
  double sxy = 0.0, sdot = 0.0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    const Vec3 e = est[i] - me, g = gt[i] - mg;
    sdot += e.x() * g.x() + e.y() * g.y();
    sxy += e.x() * g.y() - e.y() * g.x();
  }
  if (!(std::hypot(sxy, sdot) > 0.0)) return a;
  const double yaw = std::atan2(sxy, sdot);
  a.R = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  a.t = mg - a.R * me;
  a.ok = a.R.allFinite() && a.t.allFinite();
  return a;
}

}  // namespace plv::eval
