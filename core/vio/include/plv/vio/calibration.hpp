#pragma once
// What the VIO system needs to know about its sensors: the camera model (intrinsics, distortion and the
// camera-IMU extrinsics T_I_C) and the IMU's noise and rate, as the calibration files state them. A plain
// struct: the replay (apps/common, from an ASL folder's sensor.yaml files) and the live system (from the
// Kalibr/EuRoC files its YAML names) fill it; the engine and filter_config() read it.
#include <Eigen/Core>

#include "plv/camera/camera_model.hpp"
#include "plv/estimator/imu.hpp"
#include "plv/estimator/state.hpp"

namespace plv::vio {

struct Calibration {
  /// Intrinsics, distortion and T_I_C (cam.R_I_C, cam.p_C_in_I; EuRoC's T_BS of the camera).
  plv::CameraModel cam;
  /// The IMU's white-noise densities and bias random walks as calibrated (at rest; filter_config()
  /// inflates the walks for flight).
  ImuNoise imu_noise;
  double imu_rate_hz = 0.0;  ///< nominal IMU sample rate [Hz]

  /// T_I_C as the estimator takes it (camera-frame coordinates into the IMU frame).
  Extrinsics T_I_C() const {
    Extrinsics e;
    e.R_I_C = cam.R_I_C;
    e.p_C_in_I = cam.p_C_in_I;
    return e;
  }
};

}  // namespace plv::vio
