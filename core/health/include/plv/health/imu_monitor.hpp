#pragma once
// IMU stream checks, fed sample by sample (docs/health.md "IMU"): the stamp rules (StampMonitor: order,
// units, rate against rate_hz, gaps) and the sample values: finite, within the sensor's full scale, the
// accelerometer's mean magnitude over windows of seconds near g (a sustained mean far from g is
// physically impossible: units), the gyro's mean magnitude over the same windows below the platform's
// sustained rotation bound (deg/s read as rad/s). Allocation-free: live sources feed it directly; the
// batch checks (stream_checks.hpp) feed it a whole file.
#include "plv/estimator/imu.hpp"
#include "plv/health/stamp_monitor.hpp"

namespace plv::health {

inline constexpr double kStandardGravity = 9.80665;  ///< [m/s^2]
inline constexpr double kDegPerRad = 57.29577951308232;

struct ImuCheckConfig {
  StampCheckConfig stamps{0.0, 2.5, 0.05, 5e-5, 0.1};      ///< rate_hz from sensor.yaml; IMUs run 10 Hz .. 20 kHz
  double gyro_full_scale_rad_s = 2000.0 / kDegPerRad;      ///< the largest common MEMS range (+-2000 deg/s)
  double accel_full_scale_m_s2 = 16.0 * kStandardGravity;  ///< ... (+-16 g)
  double window_s = 2.0;                                   ///< averaging window of the magnitude checks
  double gravity_m_s2 = kStandardGravity;
  /// Mean |accel| over a window outside g * [1 - f, 1 + f] is a counted warning: a platform sustaining
  /// more than f g of mean acceleration change for window_s seconds is unusual for the platform classes
  /// PLV targets (handheld, MAV, ground robot).
  double accel_warn_fraction = 0.5;
  /// Outside g * [lo, hi] it is a refusal: a mean below 0.2 g over 2 s is 2 s of near free fall (a 16 m
  /// drop), above 3 g is beyond every target platform; an IMU in units of g reads ~1 m/s^2.
  double accel_refuse_lo = 0.2;
  double accel_refuse_hi = 3.0;
  /// Mean |gyro| over a window above this is a refusal (deg/s read as rad/s): 3 rad/s sustained for
  /// 2 s is one turn per 2 s without pause. Platforms that spin faster must raise it.
  double max_sustained_gyro_rad_s = 3.0;
};

/// IMU configuration with the declared rate (sensor.yaml rate_hz); every other field at its documented
/// default.
inline ImuCheckConfig imu_check_config(double rate_hz) {
  ImuCheckConfig c;
  c.stamps.rate_hz = rate_hz;
  return c;
}

class ImuMonitor {
 public:
  /// reg may be null; source must outlive the monitor. Streams shorter than window_s / 2 get no
  /// magnitude verdict.
  ImuMonitor(const ImuCheckConfig& cfg, Registry* reg, const char* source);

  /// One sample; index is its position in the stream (for messages). False if the sample is unusable
  /// (non-finite, not increasing in time, beyond full scale): the filter drops those too.
  bool feed(const ImuSample& s, long index);
  /// End of stream: the last partial block of stamps and the last window (if at least half full).
  void finish();

  const StampMonitor& stamps() const { return stamps_; }
  long samples() const { return samples_; }

 private:
  void evaluate_window(TimeNs t_end);

  ImuCheckConfig cfg_;
  Registry* reg_;
  const char* source_;
  StampMonitor stamps_;
  long samples_ = 0;
  // current magnitude window
  TimeNs win_start_ = 0;
  TimeNs win_last_ = 0;
  long win_first_index_ = 0;
  long win_n_ = 0;
  double win_accel_ = 0.0;
  double win_gyro_ = 0.0;
};

}  // namespace plv::health
