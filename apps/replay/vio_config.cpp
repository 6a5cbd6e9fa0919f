#include "vio_config.hpp"

namespace plv::replay {

FilterConfig filter_config(const plv::drivers::euroc::EurocSequence& seq, const plv::sim::Variant& v) {
  FilterConfig c;
  c.error_form = v.form;
  c.use_lines = v.use_lines;
  c.use_vps = v.use_vps;
  c.imu_noise.gyro_noise_density = seq.imu_calib.gyro_noise_density;
  c.imu_noise.gyro_random_walk = seq.imu_calib.gyro_random_walk;
  c.imu_noise.accel_noise_density = seq.imu_calib.accel_noise_density;
  c.imu_noise.accel_random_walk = seq.imu_calib.accel_random_walk;
  c.T_I_C.R_I_C = seq.cam.R_I_C;
  c.T_I_C.p_C_in_I = seq.cam.p_C_in_I;
  const double f = seq.cam.focal();
  c.pixel_sigma_norm = 1.0 / f;
  c.line_sigma_norm = 1.0 / f;
  c.vp_sigma_norm = 2.0 / f;
  return c;
}

plv::frontend::FrontendConfig frontend_config(const plv::drivers::euroc::EurocSequence& /*seq*/,
                                              const plv::sim::Variant& v) {
  plv::frontend::FrontendConfig fc;
  fc.enable_lines = v.use_lines;
  fc.enable_vps = v.use_vps;
  return fc;
}

}  // namespace plv::replay
