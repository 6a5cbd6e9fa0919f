#include "plv/vio/vio_config.hpp"

namespace plv::vio {

namespace {

/// Factor on both IMU bias random walks of the calibration (imu0/sensor.yaml). Its values are labelled
/// "static" (measured at rest); in flight the accelerometer and gyro errors the model leaves out (scale
/// factor, axis misalignment, vibration rectification, temperature) show up as extra bias wander. With the
/// datasheet walks the filter's velocity error on MH_05 is ~6 sigma (|e|^2 / tr P_v: mean 36); x10 brings
/// that to 9, and larger factors hardly improve it (x20: 8). docs/replay.md has the sensitivity table.
/// The white-noise densities are used as they are (inflating them did not help).
constexpr double kBiasWalkInflation = 10.0;

}  // namespace

FilterConfig filter_config(const Calibration& calib, const Variant& v) {
  FilterConfig c;
  c.error_form = v.form;
  c.use_lines = v.use_lines;
  c.use_vps = v.use_vps;
  c.imu_noise.gyro_noise_density = calib.imu_noise.gyro_noise_density;
  c.imu_noise.gyro_random_walk = kBiasWalkInflation * calib.imu_noise.gyro_random_walk;
  c.imu_noise.accel_noise_density = calib.imu_noise.accel_noise_density;
  c.imu_noise.accel_random_walk = kBiasWalkInflation * calib.imu_noise.accel_random_walk;
  c.T_I_C = calib.T_I_C();
  const double f = calib.cam.focal();
  c.pixel_sigma_norm = 1.0 / f;
  c.line_sigma_norm = 1.0 / f;
  c.vp_sigma_norm = 2.0 / f;
  return c;
}

plv::frontend::FrontendConfig frontend_config(const Variant& v) {
  plv::frontend::FrontendConfig fc;
  fc.enable_lines = v.use_lines;
  fc.enable_vps = v.use_vps;
  return fc;
}

}  // namespace plv::vio
