#pragma once
// IMU samples and noise model.
#include "plv/estimator/types.hpp"

namespace plv {

/// One IMU sample, in the IMU frame, at time t_ns of the plv clock.
struct ImuSample {
  TimeNs t_ns = 0;
  Vec3 gyro_rad_s = Vec3::Zero();
  Vec3 accel_m_s2 = Vec3::Zero();
};

/// Plausibility bounds of an IMU sample (Filter::add_imu rejects a sample beyond them, counted as
/// ImuReject::kOutOfRange). They lie beyond the full scale of any MEMS IMU used for VIO (gyroscopes
/// up to +-2000 deg/s = 34.9 rad/s; accelerometers up to +-18 g = 177 m/s^2, e.g. EuRoC's ADIS16448),
/// so a sample beyond them is corrupt data, not motion; within them, the sensor's own saturation
/// limits what it reports.
inline constexpr double kImuMaxPlausibleGyro_rad_s = 50.0;
inline constexpr double kImuMaxPlausibleAccel_m_s2 = 500.0;

/// Continuous-time IMU noise (as in Kalibr / EuRoC sensor.yaml).
struct ImuNoise {
  double gyro_noise_density = 1.6968e-04;  ///< [rad/s/sqrt(Hz)]
  double gyro_random_walk = 1.9393e-05;    ///< [rad/s^2/sqrt(Hz)]
  double accel_noise_density = 2.0000e-3;  ///< [m/s^2/sqrt(Hz)]
  double accel_random_walk = 3.0000e-3;    ///< [m/s^3/sqrt(Hz)]
};

}  // namespace plv
