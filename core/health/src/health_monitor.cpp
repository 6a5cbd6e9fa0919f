#include "plv/health/health_monitor.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "plv/estimator/chi2.hpp"
#include "plv/health/time_math.hpp"

namespace plv::health {
namespace {

constexpr int kFirstLost = static_cast<int>(HealthReason::kNonFinite);

/// Standard normal quantile by bisection on erfc (construction only).
double normal_quantile(double p) {
  double lo = -10.0, hi = 10.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace

const char* to_string(HealthState s) {
  switch (s) {
    case HealthState::kOk: return "ok";
    case HealthState::kDegraded: return "degraded";
    case HealthState::kLost: return "lost";
  }
  return "?";
}

const char* to_string(HealthReason r) {
  switch (r) {
    case HealthReason::kNoUpdate: return "no_update";
    case HealthReason::kImuOnly: return "imu_only";
    case HealthReason::kCameraFrozen: return "camera_frozen";
    case HealthReason::kGapBridged: return "gap_bridged";
    case HealthReason::kNisHigh: return "nis_high";
    case HealthReason::kGateRejecting: return "gate_rejecting";
    case HealthReason::kVelocityUncertain: return "velocity_uncertain";
    case HealthReason::kNonFinite: return "non_finite";
    case HealthReason::kCovarianceNotPd: return "covariance_not_pd";
    case HealthReason::kCovarianceTooLarge: return "covariance_too_large";
    case HealthReason::kSpeedImplausible: return "speed_implausible";
    case HealthReason::kAccelImplausible: return "accel_implausible";
    case HealthReason::kNoUpdateLong: return "no_update_long";
    case HealthReason::kVisionContradicts: return "vision_contradicts";
    case HealthReason::kCount: break;
  }
  return "?";
}

bool is_lost_reason(HealthReason r) { return static_cast<int>(r) >= kFirstLost && r != HealthReason::kCount; }

void set_covariance(const Mat<15, 15>& P_imu, FrameHealthInput& in) {
  in.imu_cov_diag = P_imu.diagonal();
  if (!P_imu.allFinite()) {
    in.imu_cov_min_eig = std::nan("");
    return;
  }
  const Mat<15, 15> S = 0.5 * (P_imu + P_imu.transpose());
  Eigen::SelfAdjointEigenSolver<Mat<15, 15>> es(S, Eigen::EigenvaluesOnly);
  in.imu_cov_min_eig = es.info() == Eigen::Success ? es.eigenvalues()(0) : std::nan("");
}

HealthMonitor::HealthMonitor(const HealthConfig& cfg, Registry* reg) : cfg_(cfg), reg_(reg) {
  cfg_.window_frames = std::clamp(cfg_.window_frames, 1, kMaxWindow);
  const double a = cfg_.imu_drift_accel_m_s2;
  t_degraded_s_ = std::sqrt(2.0 * cfg_.drift_degraded_m / a);
  t_lost_s_ = std::sqrt(2.0 * cfg_.drift_lost_m / a);
  z_ = normal_quantile(cfg_.nis_probability);
  chi2_table_[0] = 0.0;
  for (int d = 1; d <= kTableDof; ++d) chi2_table_[d] = chi2_quantile(cfg_.nis_probability, d);
}

double HealthMonitor::nis_bound(int dof) const {
  if (dof <= 0) return 0.0;
  if (dof <= kTableDof) return chi2_table_[dof];
  // Wilson-Hilferty: (X / k)^(1/3) is nearly normal with mean 1 - 2 / (9k), variance 2 / (9k); its
  // relative error at k > 256 is below 1e-4.
  const double k = dof;
  const double c = 2.0 / (9.0 * k);
  const double q = 1.0 - c + z_ * std::sqrt(c);
  return k * q * q * q;
}

void HealthMonitor::reset() {
  win_n_ = 0;
  win_head_ = 0;
  have_prev_ = false;
  have_update_ = false;
  rejecting_ = false;
  latched_ = 0;
  prev_reasons_ = 0;
  status_ = HealthStatus{};
}

std::uint32_t HealthMonitor::lost_reasons(const FrameHealthInput& in) const {
  std::uint32_t r = 0;
  if (!in.v_I_in_G.allFinite() || !in.imu_cov_diag.allFinite() || !std::isfinite(in.imu_cov_min_eig) ||
      (in.has_accel && !in.a_I_in_G.allFinite())) {
    return bit(HealthReason::kNonFinite);
  }
  if (in.imu_cov_min_eig <= 0.0 || in.imu_cov_diag.minCoeff() <= 0.0) r |= bit(HealthReason::kCovarianceNotPd);
  const double sv = std::sqrt(std::max(0.0, in.imu_cov_diag.segment<3>(3).maxCoeff()));
  const double sp = std::sqrt(std::max(0.0, in.imu_cov_diag.segment<3>(6).maxCoeff()));
  if (sv > cfg_.sigma_v_lost_m_s || sp > cfg_.sigma_p_lost_m) r |= bit(HealthReason::kCovarianceTooLarge);
  if (in.v_I_in_G.norm() > cfg_.max_speed_m_s) r |= bit(HealthReason::kSpeedImplausible);
  double accel = 0.0;
  if (in.has_accel) {
    accel = in.a_I_in_G.norm();
  } else if (have_prev_ && in.t_ns > prev_t_) {
    accel = (in.v_I_in_G - prev_v_).norm() / ns_to_s(sat_sub(in.t_ns, prev_t_));
  }
  if (accel > cfg_.max_accel_m_s2) r |= bit(HealthReason::kAccelImplausible);
  if (have_prev_ && ns_to_s(sat_sub(in.t_ns, last_update_t_)) > t_lost_s_) r |= bit(HealthReason::kNoUpdateLong);
  return r;
}

std::uint32_t HealthMonitor::degraded_reasons(const FrameHealthInput& in) {
  std::uint32_t r = 0;
  if (have_prev_ && ns_to_s(sat_sub(in.t_ns, last_update_t_)) > t_degraded_s_) r |= bit(HealthReason::kNoUpdate);
  if (in.imu_only) r |= bit(HealthReason::kImuOnly);
  if (in.camera_frozen) r |= bit(HealthReason::kCameraFrozen);
  if (in.gap_bridged) r |= bit(HealthReason::kGapBridged);
  const double sv = std::sqrt(std::max(0.0, in.imu_cov_diag.segment<3>(3).maxCoeff()));
  if (sv > cfg_.sigma_v_degraded_m_s) r |= bit(HealthReason::kVelocityUncertain);

  WindowEntry& e = window_[(win_head_ + win_n_) % kMaxWindow];
  e.nis = std::isfinite(in.nis_accepted) && in.nis_accepted > 0.0 ? in.nis_accepted : 0.0;
  e.dof = std::max(0, in.dof_accepted);
  e.tested = std::max(0, in.tracks_tested);
  e.rejected = std::clamp(in.tracks_rejected, 0, e.tested);
  if (win_n_ < cfg_.window_frames) {
    ++win_n_;
  } else {
    win_head_ = (win_head_ + 1) % kMaxWindow;
  }
  double nis = 0.0;
  long dof = 0, tested = 0, rejected = 0;
  for (int i = 0; i < win_n_; ++i) {
    const WindowEntry& w = window_[(win_head_ + i) % kMaxWindow];
    nis += w.nis;
    dof += w.dof;
    tested += w.tested;
    rejected += w.rejected;
  }
  const int dof_i = static_cast<int>(std::min<long>(dof, 1 << 30));
  if (dof_i >= cfg_.min_dof && nis > nis_bound(dof_i)) r |= bit(HealthReason::kNisHigh);
  if (tested >= cfg_.gate_min_tested &&
      static_cast<double>(rejected) > cfg_.gate_reject_fraction * static_cast<double>(tested)) {
    r |= bit(HealthReason::kGateRejecting);
  }
  return r;
}

void HealthMonitor::report(std::uint32_t reasons, TimeNs t) {
  if (reg_ == nullptr) return;
  const std::uint32_t fresh = reasons & ~prev_reasons_;
  for (int i = 0; i < static_cast<int>(HealthReason::kCount); ++i) {
    if ((fresh & (std::uint32_t{1} << i)) == 0) continue;
    const auto why = static_cast<HealthReason>(i);
    const bool lost = is_lost_reason(why);
    reg_->record(lost ? Code::kHealthLost : Code::kHealthDegraded, Severity::kWarning, to_string(why), t,
                 "%s at t = %.6f s: %s", lost ? "lost" : "degraded", ns_to_s(t), to_string(why));
  }
}

HealthStatus HealthMonitor::update(const FrameHealthInput& in) {
  if (!have_prev_) last_update_t_ = in.t_ns;  // the no-update clock starts at the first frame
  if (in.vision_update || in.zupt_update) {
    have_update_ = true;
    last_update_t_ = in.t_ns;
  }
  latched_ |= lost_reasons(in);
  const std::uint32_t degraded = degraded_reasons(in);
  // Most tracks contradicting the filter: the updates it makes with the rest are no evidence that its state
  // is right, which then drifts as without updates; past the no-update lost time it is lost.
  if ((degraded & bit(HealthReason::kGateRejecting)) == 0) {
    rejecting_ = false;
  } else if (!rejecting_) {
    rejecting_ = true;
    rejecting_since_ = in.t_ns;
  } else if (ns_to_s(sat_sub(in.t_ns, rejecting_since_)) > t_lost_s_) {
    latched_ |= bit(HealthReason::kVisionContradicts);
  }
  const std::uint32_t reasons = latched_ | degraded;

  HealthStatus st;
  st.reasons = reasons;
  for (int i = 0; i < static_cast<int>(HealthReason::kCount); ++i) {
    if ((reasons & (std::uint32_t{1} << i)) == 0) continue;
    const auto why = static_cast<HealthReason>(i);
    if (is_lost_reason(why) && st.state != HealthState::kLost) {
      st.state = HealthState::kLost;
      st.reason = why;
    } else if (!is_lost_reason(why) && st.state == HealthState::kOk) {
      st.state = HealthState::kDegraded;
      st.reason = why;
    }
  }
  report(reasons, in.t_ns);
  prev_reasons_ = reasons;

  if (have_prev_ && in.t_ns > prev_t_) {
    const double dt = ns_to_s(sat_sub(in.t_ns, prev_t_));
    if (st.state == HealthState::kDegraded) summary_.degraded_s += dt;
    if (st.state == HealthState::kLost) summary_.lost_s += dt;
  }
  if (st.state == HealthState::kLost && !summary_.ever_lost) {
    summary_.ever_lost = true;
    summary_.first_lost_t_ns = in.t_ns;
  }
  summary_.final_state = st.state;
  ++summary_.frames;
  have_prev_ = true;
  prev_t_ = in.t_ns;
  if (in.v_I_in_G.allFinite()) prev_v_ = in.v_I_in_G;
  status_ = st;
  return st;
}

bool run_ok(const Registry& reg, const HealthSummary& health) {
  // A run that was ever lost is not ok, even when it recovered (its poses before the reset were wrong):
  // it is reported as recovered (summary.json "init"), not as ok throughout.
  return !reg.has_refusal() && !health.ever_lost && health.final_state != HealthState::kLost;
}

}  // namespace plv::health
