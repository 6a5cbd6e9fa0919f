#include "plv/health/imu_monitor.hpp"

#include <cmath>

#include "plv/health/time_math.hpp"

namespace plv::health {

ImuMonitor::ImuMonitor(const ImuCheckConfig& cfg, Registry* reg, const char* source)
    : cfg_(cfg),
      reg_(reg),
      source_(source != nullptr ? source : ""),
      stamps_(cfg.stamps, imu_stamp_codes(), reg, source_) {}

bool ImuMonitor::feed(const ImuSample& s, long index) {
  ++samples_;
  if (!s.gyro_rad_s.allFinite() || !s.accel_m_s2.allFinite()) {
    if (reg_ != nullptr) {
      reg_->record(Code::kImuNonFinite, Severity::kWarning, source_, s.t_ns,
                   "sample %ld (t = %.6f s) has a non-finite gyro or accel value: expected finite numbers", index,
                   ns_to_s(s.t_ns));
    }
    return false;
  }
  if (!stamps_.feed(s.t_ns, index)) return false;
  // Out-of-range samples still enter the magnitude windows: they are part of what the stream says.
  if (win_n_ == 0) {
    win_start_ = s.t_ns;
    win_first_index_ = index;
  }
  win_accel_ += s.accel_m_s2.norm();
  win_gyro_ += s.gyro_rad_s.norm();
  ++win_n_;
  win_last_ = s.t_ns;
  if (ns_to_s(sat_sub(s.t_ns, win_start_)) >= cfg_.window_s) evaluate_window(s.t_ns);
  const double g_max = s.gyro_rad_s.cwiseAbs().maxCoeff();
  const double a_max = s.accel_m_s2.cwiseAbs().maxCoeff();
  if (g_max > cfg_.gyro_full_scale_rad_s || a_max > cfg_.accel_full_scale_m_s2) {
    if (reg_ != nullptr) {
      reg_->record(Code::kImuOutOfRange, Severity::kWarning, source_, s.t_ns,
                   "sample %ld (t = %.6f s): |gyro| component %.4g rad/s, |accel| component %.4g m/s^2; expected "
                   "within full scale %.4g rad/s, %.4g m/s^2 (deg/s or other units?)",
                   index, ns_to_s(s.t_ns), g_max, a_max, cfg_.gyro_full_scale_rad_s, cfg_.accel_full_scale_m_s2);
    }
    return false;
  }
  return true;
}

void ImuMonitor::finish() {
  stamps_.finish();
  if (win_n_ > 1 && ns_to_s(sat_sub(win_last_, win_start_)) >= 0.5 * cfg_.window_s) evaluate_window(win_last_);
  win_n_ = 0;
}

void ImuMonitor::evaluate_window(TimeNs t_end) {
  const double n = static_cast<double>(win_n_);
  const double a = win_accel_ / n;
  const double w = win_gyro_ / n;
  const double span = ns_to_s(sat_sub(t_end, win_start_));
  const double g = cfg_.gravity_m_s2;
  const TimeNs t0 = win_start_;
  const long i0 = win_first_index_;
  win_n_ = 0;
  win_accel_ = 0.0;
  win_gyro_ = 0.0;
  // A window only means seconds when the stamps are nanoseconds.
  if (reg_ == nullptr || stamps_.units_wrong()) return;
  if (a < cfg_.accel_refuse_lo * g || a > cfg_.accel_refuse_hi * g) {
    const bool in_g = std::fabs(a - 1.0) < 0.5;
    reg_->record(Code::kAccelUnits, Severity::kRefusal, source_, t0,
                 "mean |accel| %.4g m/s^2 over %.3g s from sample %ld (t = %.6f s): expected about g = %.4g "
                 "(physically possible sustained range %.3g .. %.3g)%s",
                 a, span, i0, ns_to_s(t0), g, cfg_.accel_refuse_lo * g, cfg_.accel_refuse_hi * g,
                 in_g ? "; looks like units of g, expected m/s^2" : "");
  } else if (std::fabs(a - g) > cfg_.accel_warn_fraction * g) {
    reg_->record(Code::kAccelMagnitude, Severity::kWarning, source_, t0,
                 "mean |accel| %.4g m/s^2 over %.3g s from sample %ld (t = %.6f s): expected within %.0f %% of "
                 "g = %.4g (scale or bias wrong?)",
                 a, span, i0, ns_to_s(t0), 100.0 * cfg_.accel_warn_fraction, g);
  }
  if (w > cfg_.max_sustained_gyro_rad_s) {
    reg_->record(Code::kGyroUnits, Severity::kRefusal, source_, t0,
                 "mean |gyro| %.4g rad/s over %.3g s from sample %ld (t = %.6f s): expected below the platform's "
                 "sustained rate %.3g rad/s; as deg/s it would be %.3g rad/s (units deg/s, expected rad/s?)",
                 w, span, i0, ns_to_s(t0), cfg_.max_sustained_gyro_rad_s, w / kDegPerRad);
  }
}

}  // namespace plv::health
