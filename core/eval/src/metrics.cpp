#include "plv/eval/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "plv/estimator/so3.hpp"
#include "plv/estimator/types.hpp"

namespace plv::eval {

namespace {
constexpr double kRadToDeg = 180.0 / kPi;
}  // namespace

AteResult absolute_trajectory_error(const Association& a, AlignMode mode) {
  AteResult r;
  const std::size_t n = a.est.size();
  if (n == 0 || a.gt.size() != n) return r;
  std::vector<Vec3> pe(n), pg(n);
  for (std::size_t i = 0; i < n; ++i) {
    pe[i] = a.est[i].p_I_in_W;
    pg[i] = a.gt[i].p_I_in_W;
  }
  if (mode == AlignMode::kSe3) {
    r.alignment = align_se3(pe, pg);
  } else if (mode == AlignMode::kPositionYaw) {
    r.alignment = align_position_yaw(pe, pg);
  } else {
    r.alignment.ok = true;
  }
  if (!r.alignment.ok) return r;
  double sp = 0.0, sr = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = (pg[i] - (r.alignment.R * pe[i] + r.alignment.t)).norm();
    sp += e * e;
    r.position_max_m = std::max(r.position_max_m, e);
    const double ang = so3::Log(a.gt[i].R_W_I * (r.alignment.R * a.est[i].R_W_I).transpose()).norm();
    sr += ang * ang;
  }
  r.pairs = static_cast<int>(n);
  r.position_rmse_m = std::sqrt(sp / static_cast<double>(n));
  r.rotation_rmse_deg = std::sqrt(sr / static_cast<double>(n)) * kRadToDeg;
  r.ok = true;
  return r;
}

double path_length_m(const Trajectory& t) {
  double s = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) s += (t[i].p_I_in_W - t[i - 1].p_I_in_W).norm();
  return s;
}

std::vector<RpeResult> relative_pose_error(const Association& a, const std::vector<double>& distances_m) {
  std::vector<RpeResult> out;
  const std::size_t n = a.est.size();
  std::vector<double> cum(n, 0.0);  // ground-truth path length from the first pose
  for (std::size_t i = 1; i < n; ++i) cum[i] = cum[i - 1] + (a.gt[i].p_I_in_W - a.gt[i - 1].p_I_in_W).norm();
  for (const double d : distances_m) {
    RpeResult r;
    r.distance_m = d;
    double st = 0.0, sr = 0.0, sum = 0.0;
    std::size_t j = 0;
    for (std::size_t i = 0; i < n; ++i) {
      j = std::max(j, i + 1);
      while (j < n && cum[j] - cum[i] < d) ++j;
      if (j >= n) break;
      // Relative motions from i to j in the start frame of each.
      const Mat3 Rg = a.gt[i].R_W_I.transpose() * a.gt[j].R_W_I;
      const Vec3 tg = a.gt[i].R_W_I.transpose() * (a.gt[j].p_I_in_W - a.gt[i].p_I_in_W);
      const Mat3 Re = a.est[i].R_W_I.transpose() * a.est[j].R_W_I;
      const Vec3 te = a.est[i].R_W_I.transpose() * (a.est[j].p_I_in_W - a.est[i].p_I_in_W);
      // E = (Rg, tg)^-1 (Re, te) = (Rg^T Re, Rg^T (te - tg))
      const double et = (Rg.transpose() * (te - tg)).norm();
      const double er = so3::Log(Rg.transpose() * Re).norm();
      st += et * et;
      sum += et;
      sr += er * er;
      r.translation_max_m = std::max(r.translation_max_m, et);
      ++r.pairs;
    }
    if (r.pairs > 0) {
      r.translation_rmse_m = std::sqrt(st / r.pairs);
      r.translation_mean_m = sum / r.pairs;
      r.rotation_rmse_deg = std::sqrt(sr / r.pairs) * kRadToDeg;
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace plv::eval
