#include "plv/health/coverage.hpp"

#include <cmath>

#include "plv/health/time_math.hpp"

namespace plv::health {

CoverageMonitor::CoverageMonitor(Mode mode, const CoverageConfig& cfg, Registry* reg, const char* imu_source,
                                 const char* cam_source)
    : mode_(mode),
      cfg_(cfg),
      reg_(reg),
      imu_source_(imu_source != nullptr ? imu_source : ""),
      cam_source_(cam_source != nullptr ? cam_source : "") {}

void CoverageMonitor::on_imu(TimeNs t_ns) {
  if (!have_imu_) {
    imu_first_ = t_ns;
    imu_last_ = t_ns;
    have_imu_ = true;
    return;
  }
  if (t_ns < imu_first_) imu_first_ = t_ns;
  if (t_ns > imu_last_) imu_last_ = t_ns;
}

void CoverageMonitor::on_frame(TimeNs t_ns) {
  if (frames_ == 0) cam_first_ = t_ns;
  if (frames_ == 0 || t_ns > cam_last_) cam_last_ = t_ns;
  ++frames_;
  const TimeNs tol = clamped_s_to_ns(cfg_.tolerance_s);
  if (!have_imu_ || t_ns < sat_sub(imu_first_, tol)) {
    if (before_ == 0) before_first_t_ = t_ns;
    before_last_t_ = t_ns;
    ++before_;
    if (mode_ == Mode::kLive && reg_ != nullptr) {
      if (have_imu_ && ns_to_s(sat_sub(imu_first_, t_ns)) > cfg_.max_offset_s) {
        reg_->record(Code::kClockDomain, Severity::kRefusal, cam_source_, t_ns,
                     "frame at t = %.6f s is %.6g s before the first IMU sample (t = %.6f s): expected within %.3g "
                     "s; the camera and the IMU are on different clocks",
                     ns_to_s(t_ns), ns_to_s(sat_sub(imu_first_, t_ns)), ns_to_s(imu_first_), cfg_.max_offset_s);
      } else {
        reg_->record(Code::kImuStartsAfterCamera, Severity::kWarning, cam_source_, t_ns,
                     "frame at t = %.6f s comes before the first IMU sample: it cannot be propagated and is dropped",
                     ns_to_s(t_ns));
      }
    }
    return;
  }
  if (mode_ == Mode::kFile) {
    if (t_ns > sat_add(imu_last_, tol)) {
      if (after_ == 0) after_first_t_ = t_ns;
      ++after_;
    } else {
      ++inside_;
    }
    return;
  }
  // Live: the IMU may lag; remember the frame until an IMU sample passes it (finish() counts the rest).
  if (ns_to_s(sat_sub(t_ns, imu_last_)) > cfg_.max_offset_s && reg_ != nullptr) {
    reg_->record(Code::kClockDomain, Severity::kRefusal, cam_source_, t_ns,
                 "frame at t = %.6f s is %.6g s after the newest IMU sample (t = %.6f s): expected within %.3g s; "
                 "different clocks or a stalled IMU",
                 ns_to_s(t_ns), ns_to_s(sat_sub(t_ns, imu_last_)), ns_to_s(imu_last_), cfg_.max_offset_s);
  }
  pending_[(pending_head_ + pending_n_) % kPending] = t_ns;
  if (pending_n_ < kPending) {
    ++pending_n_;
  } else {
    pending_head_ = (pending_head_ + 1) % kPending;
  }
  ++inside_;
}

void CoverageMonitor::finish() {
  if (reg_ == nullptr) return;
  const TimeNs tol = clamped_s_to_ns(cfg_.tolerance_s);
  if (mode_ == Mode::kLive) {
    for (int i = 0; i < pending_n_; ++i) {
      const TimeNs t = pending_[(pending_head_ + i) % kPending];
      if (t <= sat_add(imu_last_, tol)) continue;
      if (after_ == 0) after_first_t_ = t;
      ++after_;
      --inside_;
    }
    pending_n_ = 0;
  }
  if (frames_ == 0 || !have_imu_) return;  // the empty stream is the caller's finding (kImuEmpty / kCameraEmpty)
  if (inside_ == 0 && mode_ == Mode::kFile) {
    const double offset = ns_to_s(sat_sub(imu_first_, cam_first_));
    reg_->record(Code::kClockDomain, Severity::kRefusal, imu_source_, kNoTime,
                 "IMU [%.6f, %.6f] s and camera (%s) [%.6f, %.6f] s do not overlap: IMU starts %.6g s after the "
                 "first frame; expected both on the same clock",
                 ns_to_s(imu_first_), ns_to_s(imu_last_), cam_source_, ns_to_s(cam_first_), ns_to_s(cam_last_), offset);
    return;
  }
  const long uncovered = before_ + after_;
  const Severity sev = static_cast<double>(uncovered) > cfg_.refuse_fraction * static_cast<double>(frames_)
                           ? Severity::kRefusal
                           : Severity::kWarning;
  if (before_ > 0 && mode_ == Mode::kFile) {
    reg_->record(Code::kImuStartsAfterCamera, sev, imu_source_, before_first_t_,
                 "IMU starts at t = %.6f s, %.6g s after the first frame of %s (t = %.6f s): %ld of %ld frames "
                 "(up to t = %.6f s) have no IMU: they cannot be propagated",
                 ns_to_s(imu_first_), ns_to_s(sat_sub(imu_first_, cam_first_)), cam_source_, ns_to_s(cam_first_),
                 before_, frames_, ns_to_s(before_last_t_));
  }
  if (after_ > 0) {
    reg_->record(Code::kImuEndsBeforeCamera, sev, imu_source_, after_first_t_,
                 "IMU ends at t = %.6f s, %.6g s before the last frame of %s (t = %.6f s): the last %ld of %ld "
                 "frames (from t = %.6f s) have no IMU",
                 ns_to_s(imu_last_), ns_to_s(sat_sub(cam_last_, imu_last_)), cam_source_, ns_to_s(cam_last_), after_,
                 frames_, ns_to_s(after_first_t_));
  }
}

}  // namespace plv::health
