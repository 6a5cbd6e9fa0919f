#include "plv/health/gyro_vision.hpp"

#include <cmath>

namespace plv::health {

GyroVisionMonitor::GyroVisionMonitor(const GyroVisionConfig& cfg, Registry* reg, const char* source)
    : cfg_(cfg), reg_(reg), source_(source != nullptr ? source : "") {}

void GyroVisionMonitor::feed(TimeNs t_ns, double gyro_angle_rad, double visual_angle_rad) {
  if (!std::isfinite(gyro_angle_rad) || !std::isfinite(visual_angle_rad) || gyro_angle_rad < 0.0 ||
      visual_angle_rad < cfg_.min_visual_angle_rad) {
    return;
  }
  if (n_ == 0) t_first_ = t_ns;
  t_last_ = t_ns;
  gyro_ += gyro_angle_rad;
  visual_ += visual_angle_rad;
  if (++n_ >= cfg_.min_intervals) evaluate();
}

double GyroVisionMonitor::evaluate() {
  if (n_ < cfg_.min_intervals || !(visual_ > 0.0)) return 0.0;
  const double r = gyro_ / visual_;
  last_ratio_ = r;
  const int n = n_;
  const TimeNs t0 = t_first_;
  const TimeNs t1 = t_last_;
  gyro_ = 0.0;
  visual_ = 0.0;
  n_ = 0;
  if (reg_ == nullptr) return r;
  constexpr double kDeg = 57.29577951308232;
  if (std::fabs(r / kDeg - 1.0) <= cfg_.tolerance) {
    reg_->record(Code::kGyroUnits, Severity::kRefusal, source_, t0,
                 "gyro rotation is %.4g times the visual rotation over %d frame intervals (t = %.6f .. %.6f s): "
                 "expected 1; the gyro is in deg/s, expected rad/s",
                 r, n, ns_to_s(t0), ns_to_s(t1));
  } else if (std::fabs(r - 1.0) > cfg_.tolerance) {
    reg_->record(Code::kGyroVisionMismatch, Severity::kWarning, source_, t0,
                 "gyro rotation is %.4g times the visual rotation over %d frame intervals (t = %.6f .. %.6f s): "
                 "expected 1 +- %.2g (gyro scale, units or camera-IMU time offset wrong?)",
                 r, n, ns_to_s(t0), ns_to_s(t1), cfg_.tolerance);
  }
  return r;
}

}  // namespace plv::health
