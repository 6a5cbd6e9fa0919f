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

/// Continuous-time IMU noise (as in Kalibr / EuRoC sensor.yaml).
struct ImuNoise {
  double gyro_noise_density = 1.6968e-04;  ///< [rad/s/sqrt(Hz)]
  double gyro_random_walk = 1.9393e-05;    ///< [rad/s^2/sqrt(Hz)]
  double accel_noise_density = 2.0000e-3;  ///< [m/s^2/sqrt(Hz)]
  double accel_random_walk = 3.0000e-3;    ///< [m/s^3/sqrt(Hz)]
};

}  // namespace plv
