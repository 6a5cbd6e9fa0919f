#include "plv/app/trajectory_metrics.hpp"

#include <algorithm>
#include <cstdio>

namespace plv::replay {

TrajectoryMetrics evaluate_trajectory(const plv::eval::Trajectory& est, const plv::eval::Trajectory& gt) {
  TrajectoryMetrics m;
  std::string why;
  if (!plv::eval::is_time_ordered(est, &why)) {
    m.message = "estimate not time ordered: " + why;
    return m;
  }
  // Ground truth is 200 Hz (MH_05) or at the camera stamps (V1_01 clip, 20 Hz): bridge at most 0.1 s.
  const plv::eval::Association a = plv::eval::associate(est, gt, 100'000'000);
  m.pairs = static_cast<int>(a.est.size());
  m.unmatched = a.dropped;
  if (m.pairs < 3) {
    m.message = "fewer than 3 estimates overlap the ground truth";
    return m;
  }
  m.duration_s = plv::ns_to_s(a.est.back().t_ns - a.est.front().t_ns);
  m.path_length_m = plv::eval::path_length_m(a.gt);
  m.ate_se3 = plv::eval::absolute_trajectory_error(a, plv::eval::AlignMode::kSe3);
  m.ate_posyaw = plv::eval::absolute_trajectory_error(a, plv::eval::AlignMode::kPositionYaw);
  m.rpe = plv::eval::relative_pose_error(a, rpe_distances_m());
  const Mat3 R0 = a.est.front().R_W_I * a.gt.front().R_W_I.transpose();
  for (std::size_t i = 0; i < a.est.size(); ++i) {
    const Vec3 de = a.est[i].p_I_in_W - a.est.front().p_I_in_W;
    const Vec3 dg = a.gt[i].p_I_in_W - a.gt.front().p_I_in_W;
    const double d = (de - R0 * dg).norm();
    m.drift_max_m = std::max(m.drift_max_m, d);
    m.drift_end_m = d;
  }
  m.ok = m.ate_se3.ok;
  if (!m.ok) m.message = "no SE3 alignment (the estimate does not move: degenerate), ATE not defined";
  return m;
}

void print_metrics(const TrajectoryMetrics& m) {
  if (!m.ok) {
    std::printf("  evaluation: %s\n", m.message.c_str());
    if (m.pairs >= 3) {
      std::printf("  poses evaluated          %d, %.1f s, ground-truth path %.3f m\n", m.pairs, m.duration_s,
                  m.path_length_m);
      std::printf("  drift from start         max %.4f m, end %.4f m\n", m.drift_max_m, m.drift_end_m);
    }
    return;
  }
  std::printf("  poses evaluated          %d (%d outside the ground truth), %.1f s, path %.2f m\n", m.pairs,
              m.unmatched, m.duration_s, m.path_length_m);
  std::printf("  ATE RMSE, SE3 aligned    %.4f m  (max %.4f m)\n", m.ate_se3.position_rmse_m, m.ate_se3.position_max_m);
  std::printf("  ATE RMSE, 4-DoF aligned  %.4f m  (max %.4f m)\n", m.ate_posyaw.position_rmse_m,
              m.ate_posyaw.position_max_m);
  std::printf("  rotation RMSE (SE3)      %.3f deg\n", m.ate_se3.rotation_rmse_deg);
  std::printf("  drift from start         max %.4f m, end %.4f m\n", m.drift_max_m, m.drift_end_m);
  for (const plv::eval::RpeResult& r : m.rpe) {
    if (r.pairs == 0) {
      std::printf("  RPE over %4.1f m          (path too short)\n", r.distance_m);
    } else {
      std::printf("  RPE over %4.1f m          %.4f m RMSE, %.3f deg RMSE (%d pairs)\n", r.distance_m,
                  r.translation_rmse_m, r.rotation_rmse_deg, r.pairs);
    }
  }
}

}  // namespace plv::replay
