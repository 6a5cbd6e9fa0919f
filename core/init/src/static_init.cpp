#include "plv/init/static_init.hpp"

#include <cmath>

#include "plv/estimator/so3.hpp"
#include "plv/init/gravity_alignment.hpp"

namespace plv::init {

const char* to_string(StaticInitStatus s) {
  switch (s) {
    case StaticInitStatus::kOk: return "ok";
    case StaticInitStatus::kNotEnoughData: return "window not covered yet";
    case StaticInitStatus::kImuMoving: return "IMU not at rest (spread over bound)";
    case StaticInitStatus::kImageMoving: return "image moving (disparity over bound)";
    case StaticInitStatus::kBadGravity: return "mean specific force far from gravity";
  }
  return "?";
}

StaticInitResult StaticInitializer::try_initialize(TimeNs t_init, double gravity_m_s2) const {
  StaticInitResult r;
  const StandstillResult st = det_.test(t_init);
  r.gyro_std = st.gyro_std;
  r.accel_std = st.accel_std;
  r.max_disparity_px = st.max_disparity_px;
  switch (st.status) {
    case StandstillStatus::kNotEnoughData: r.status = StaticInitStatus::kNotEnoughData; return r;
    case StandstillStatus::kImuMoving: r.status = StaticInitStatus::kImuMoving; return r;
    case StandstillStatus::kImageMoving: r.status = StaticInitStatus::kImageMoving; return r;
    case StandstillStatus::kStill: break;
  }
  const Vec3& w_mean = st.gyro_mean;
  const Vec3& f_mean = st.accel_mean;
  if (std::abs(f_mean.norm() - gravity_m_s2) > 0.1 * gravity_m_s2) {
    r.status = StaticInitStatus::kBadGravity;
    return r;
  }
  r.x0 = ImuState{};
  r.x0.t_ns = t_init;
  r.x0.R_G_I = so3::normalized(gravity_alignment(f_mean.normalized(), Vec3::UnitZ()));  // specific force is up
  r.x0.b_g = w_mean;
  Vec<15> sig;
  sig << cfg_.sigma_tilt_rad, cfg_.sigma_tilt_rad, cfg_.sigma_yaw_rad, Vec3::Constant(cfg_.sigma_velocity_m_s),
      Vec3::Constant(cfg_.sigma_position_m), Vec3::Constant(cfg_.sigma_gyro_bias_rad_s),
      Vec3::Constant(cfg_.sigma_accel_bias_m_s2);
  r.P0 = sig.cwiseProduct(sig).asDiagonal();
  r.status = StaticInitStatus::kOk;
  return r;
}

Mat<15, 15> groundtruth_prior(double sigma_th_rad, double sigma_v_m_s, double sigma_p_m, double sigma_bg_rad_s,
                              double sigma_ba_m_s2) {
  Vec<15> sig;
  sig << Vec3::Constant(sigma_th_rad), Vec3::Constant(sigma_v_m_s), Vec3::Constant(sigma_p_m),
      Vec3::Constant(sigma_bg_rad_s), Vec3::Constant(sigma_ba_m_s2);
  return sig.cwiseProduct(sig).asDiagonal();
}

}  // namespace plv::init
