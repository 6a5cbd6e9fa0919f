#pragma once
// The health state of every output pose (docs/health.md "Health"): ok, degraded or lost, judged from the
// filter's own statistics and physics, never from ground truth. Fed once per frame with a small plain
// struct the engine fills from the filter (FrameReport, imu(), imu_covariance(), the gate's statistics).
// Fixed-size windows; allocation-free after construction (the estimator thread may call it).
#include <array>
#include <cstdint>

#include "plv/estimator/types.hpp"
#include "plv/health/registry.hpp"

namespace plv::health {

enum class HealthState : std::uint8_t { kOk, kDegraded, kLost };
const char* to_string(HealthState s);

/// Why a frame is not ok; a frame can have several (a bit mask of these).
enum class HealthReason : std::uint8_t {
  // degraded
  kNoUpdate,           ///< no accepted update (vision or zero-velocity) for more than no_update_degraded_s
  kImuOnly,            ///< the engine propagated with the IMU only (no frame processed)
  kCameraFrozen,       ///< the image check saw a frozen camera
  kGapBridged,         ///< an IMU gap was bridged by this frame's propagation
  kNisHigh,            ///< windowed NIS of the accepted tracks above its chi-square bound
  kGateRejecting,      ///< the gate rejected most tested tracks over the window
  kVelocityUncertain,  ///< velocity sigma above sigma_v_degraded
  // lost (latched until reset())
  kNonFinite,           ///< NaN / inf in velocity, acceleration or covariance
  kCovarianceNotPd,     ///< the IMU covariance lost positive definiteness
  kCovarianceTooLarge,  ///< velocity or position sigma past its lost bound
  kSpeedImplausible,    ///< |v| beyond the platform's maximum speed
  kAccelImplausible,    ///< |a| beyond the platform's maximum acceleration
  kNoUpdateLong,        ///< no accepted update for more than no_update_lost_s
  kVisionContradicts,   ///< the gate-rejecting condition held for more than no_update_lost_s
  kCount
};
const char* to_string(HealthReason r);
inline constexpr std::uint32_t bit(HealthReason r) { return std::uint32_t{1} << static_cast<int>(r); }
bool is_lost_reason(HealthReason r);

/// What the engine reports per frame. See docs/health.md for how each field maps to the filter.
struct FrameHealthInput {
  TimeNs t_ns = 0;
  bool vision_update = false;  ///< FrameReport::updated
  bool zupt_update = false;    ///< a zero-velocity update was applied at this frame
  int tracks_tested = 0;       ///< features that reached the chi-square gate or contradicted the poses (points + lines)
  int tracks_rejected = 0;     ///< ... and failed the gate or contradicted the poses
  double nis_accepted = 0.0;   ///< sum of the full gate statistic gamma of the accepted features
  int dof_accepted = 0;        ///< sum of their rows (degrees of freedom)
  Vec3 v_I_in_G = Vec3::Zero();
  bool has_accel = false;  ///< a_I_in_G is filled (else the monitor differentiates v between frames)
  Vec3 a_I_in_G = Vec3::Zero();
  Vec<15> imu_cov_diag = Vec<15>::Zero();  ///< diagonal of Filter::imu_covariance() [th, v, p, b_g, b_a]
  double imu_cov_min_eig = 1.0;            ///< its smallest eigenvalue (set_covariance() fills both)
  bool imu_only = false;
  bool camera_frozen = false;
  bool gap_bridged = false;
};

/// Fill imu_cov_diag and imu_cov_min_eig from the 15x15 IMU covariance (fixed-size eigen solver: no heap).
void set_covariance(const Mat<15, 15>& P_imu, FrameHealthInput& in);

struct HealthConfig {
  /// Platform class bounds. Defaults: a hand-held rig or a MAV in a building (EuRoC flies < 3 m/s):
  /// 20 m/s and 5 g are beyond anything such a platform does; a car needs ~70 m/s.
  double max_speed_m_s = 20.0;
  double max_accel_m_s2 = 5.0 * 9.80665;
  /// IMU-only drift: a_err = g * tilt error + accel bias error ~ 9.81 * 0.5 deg + 0.015 ~ 0.1 m/s^2
  /// moves the position by a_err t^2 / 2. No accepted update for the time that drift reaches
  /// drift_degraded_m (5 cm: 1.0 s) is degraded, drift_lost_m (1 m: 4.5 s) is lost.
  double imu_drift_accel_m_s2 = 0.1;
  double drift_degraded_m = 0.05;
  double drift_lost_m = 1.0;
  /// Velocity sigma bounds: VIO observes velocity to ~0.1 m/s; 0.5 m/s means vision is not constraining
  /// it; a quarter of max speed means the filter does not know whether it moves.
  double sigma_v_degraded_m_s = 0.5;
  double sigma_v_lost_m_s = 5.0;
  double sigma_p_lost_m = 100.0;  ///< position sigma (unobservable, grows with drift ~1 % of distance)
  /// NIS window: sum over window_frames frames of the accepted features' gate statistic against the
  /// nis_probability quantile of chi2(sum of dof), once the window holds min_dof degrees of freedom.
  /// Accepted-only sums are truncated by the gate, so the bound is conservative for a consistent filter.
  int window_frames = 20;
  double nis_probability = 0.999;
  int min_dof = 30;
  /// A consistent filter's 95 % gate rejects 5 % of inlier tracks, and the front end's outliers after
  /// RANSAC are well under 30 %: rejecting more than half means filter and measurements disagree.
  double gate_reject_fraction = 0.5;
  int gate_min_tested = 20;
};

struct HealthStatus {
  HealthState state = HealthState::kOk;
  HealthReason reason = HealthReason::kCount;  ///< the first reason of the worst state (kCount: ok)
  std::uint32_t reasons = 0;                   ///< every reason of this frame (bit())
};

struct HealthSummary {
  HealthState final_state = HealthState::kOk;
  double degraded_s = 0.0;
  double lost_s = 0.0;
  bool ever_lost = false;
  TimeNs first_lost_t_ns = 0;  ///< valid if ever_lost
  std::uint64_t frames = 0;
};

class HealthMonitor {
 public:
  static constexpr int kMaxWindow = 64;

  /// Records a finding (kHealthDegraded / kHealthLost, source = the reason) into reg, if set, each time
  /// a reason appears after a frame without it.
  explicit HealthMonitor(const HealthConfig& cfg, Registry* reg = nullptr);

  HealthStatus update(const FrameHealthInput& in);
  /// Forget everything (after the engine re-initialises the filter); the summary's times are kept.
  void reset();

  const HealthStatus& status() const { return status_; }
  const HealthSummary& summary() const { return summary_; }
  double no_update_degraded_s() const { return t_degraded_s_; }
  double no_update_lost_s() const { return t_lost_s_; }
  /// The chi-square bound the NIS window is compared with, for dof degrees of freedom.
  double nis_bound(int dof) const;

 private:
  struct WindowEntry {
    double nis = 0.0;
    int dof = 0;
    int tested = 0;
    int rejected = 0;
  };
  static constexpr int kTableDof = 256;

  std::uint32_t lost_reasons(const FrameHealthInput& in) const;
  std::uint32_t degraded_reasons(const FrameHealthInput& in);
  void report(std::uint32_t reasons, TimeNs t);

  HealthConfig cfg_;
  Registry* reg_;
  double t_degraded_s_ = 0.0;
  double t_lost_s_ = 0.0;
  double z_ = 0.0;  ///< standard normal quantile of nis_probability (Wilson-Hilferty beyond the table)
  std::array<double, kTableDof + 1> chi2_table_{};
  std::array<WindowEntry, kMaxWindow> window_{};
  int win_n_ = 0;
  int win_head_ = 0;
  bool have_prev_ = false;
  TimeNs prev_t_ = 0;
  Vec3 prev_v_ = Vec3::Zero();
  bool have_update_ = false;
  TimeNs last_update_t_ = 0;    ///< last accepted update, or the first frame
  bool rejecting_ = false;      ///< the gate-rejecting condition holds ...
  TimeNs rejecting_since_ = 0;  ///< ... since this frame
  std::uint32_t latched_ = 0;   ///< lost reasons seen since reset()
  std::uint32_t prev_reasons_ = 0;
  HealthStatus status_;
  HealthSummary summary_;
};

/// The run's verdict for summary.json "ok": false if any refusal was recorded or the run was ever lost
/// (also when it recovered afterwards: not ok throughout).
bool run_ok(const Registry& reg, const HealthSummary& health);

}  // namespace plv::health
