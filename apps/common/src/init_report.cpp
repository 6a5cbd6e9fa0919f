#include "plv/app/init_report.hpp"

#include <cmath>

#include "plv/time.hpp"

namespace plv::replay {

using plv::drivers::euroc::GroundTruthState;
using plv::drivers::euroc::interpolate_state;
using plv::drivers::euroc::kMaxGroundTruthGapNs;

constexpr double kDegPerRad = 57.295779513082320876798;

plv::app::InitSummary summarize_init(const plv::vio::EngineCounters& c) {
  plv::app::InitSummary s;
  s.requested = plv::vio::to_string(c.init);
  if (c.filter_started) {
    s.mode = plv::vio::to_string(c.init_started_by);
    s.t_s = ns_to_s(c.t_init_ns - c.t_first_frame_ns);
  }
  s.attempts = c.init_attempts;
  s.refusals = c.init_refusals;
  s.resets = c.resets;
  s.reinit_s = c.reinit_s;
  s.recovered = c.resets > 0 && !c.reinitializing;
  return s;
}

plv::app::InitSummary summarize_init(const plv::vio::EngineCounters& c, const plv::drivers::euroc::EurocSequence& seq) {
  plv::app::InitSummary s = summarize_init(c);
  const plv::vio::DynamicStartInfo& d = c.dynamic_start;
  GroundTruthState g, g_first;
  if (d.valid && interpolate_state(seq.gt, d.t_ns, kMaxGroundTruthGapNs, &g) &&
      interpolate_state(seq.gt, d.t_first_ns, kMaxGroundTruthGapNs, &g_first)) {
    const Eigen::Matrix3d R_gt = g.q_G_I.toRotationMatrix();
    const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
    // Gravity direction in the IMU frame: yaw-free, so the estimate's yaw gauge does not enter.
    const Eigen::Vector3d up_est = d.R_G_I.transpose() * z, up_gt = R_gt.transpose() * z;
    s.gravity_error_deg = std::atan2(up_est.cross(up_gt).norm(), up_est.dot(up_gt)) * kDegPerRad;
    s.speed_error_m_s = (d.R_G_I.transpose() * d.v_I_in_G - R_gt.transpose() * g.v_I_in_G).norm();
    const double true_disp = (g.p_I_in_G - g_first.p_I_in_G).norm();
    if (true_disp > 0) {
      s.scale_error_pct = (d.p_I_first_in_G.norm() / true_disp - 1.0) * 100.0;
      s.have_errors = true;
    }
  }
  return s;
}

}  // namespace plv::replay
