#include "plv/init/static_init.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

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

void StaticInitializer::add_imu(const ImuSample& s) {
  if (imu_count_ > 0 && s.t_ns <= imu_[(imu_head_ + imu_count_ - 1) % kImuCapacity].t_ns) return;
  if (!s.gyro_rad_s.allFinite() || !s.accel_m_s2.allFinite()) return;
  if (imu_count_ == kImuCapacity) {
    imu_head_ = (imu_head_ + 1) % kImuCapacity;
    --imu_count_;
  }
  imu_[(imu_head_ + imu_count_) % kImuCapacity] = s;
  ++imu_count_;
}

void StaticInitializer::add_frame(TimeNs t_ns, double disparity_px) {
  if (frame_count_ == kFrameCapacity) {
    frame_head_ = (frame_head_ + 1) % kFrameCapacity;
    --frame_count_;
  }
  frame_t_[(frame_head_ + frame_count_) % kFrameCapacity] = t_ns;
  frame_disp_[(frame_head_ + frame_count_) % kFrameCapacity] = std::isfinite(disparity_px) ? disparity_px : 1e9;
  ++frame_count_;
}

StaticInitResult StaticInitializer::try_initialize(TimeNs t_init, double gravity_m_s2) const {
  StaticInitResult r;
  const TimeNs t0 = t_init - s_to_ns(cfg_.window_s);
  if (imu_count_ < 2 || imu_[imu_head_].t_ns > t0) return r;  // the window's start is not covered
  Vec3 sw = Vec3::Zero(), sf = Vec3::Zero(), sww = Vec3::Zero(), sff = Vec3::Zero();
  int n = 0;
  for (int i = 0; i < imu_count_; ++i) {
    const ImuSample& s = imu_[(imu_head_ + i) % kImuCapacity];
    if (s.t_ns < t0 || s.t_ns > t_init) continue;
    sw += s.gyro_rad_s;
    sf += s.accel_m_s2;
    sww += s.gyro_rad_s.cwiseProduct(s.gyro_rad_s);
    sff += s.accel_m_s2.cwiseProduct(s.accel_m_s2);
    ++n;
  }
  int frames = 0;
  for (int i = 0; i < frame_count_; ++i) {
    const int k = (frame_head_ + i) % kFrameCapacity;
    if (frame_t_[k] < t0 || frame_t_[k] > t_init) continue;
    r.max_disparity_px = std::max(r.max_disparity_px, frame_disp_[k]);
    ++frames;
  }
  if (n < 10 || frames < cfg_.min_frames) return r;
  const double inv = 1.0 / n;
  const Vec3 w_mean = sw * inv, f_mean = sf * inv;
  r.gyro_std = (sww * inv - w_mean.cwiseProduct(w_mean)).cwiseMax(0.0).cwiseSqrt();
  r.accel_std = (sff * inv - f_mean.cwiseProduct(f_mean)).cwiseMax(0.0).cwiseSqrt();
  if (r.gyro_std.maxCoeff() > cfg_.max_gyro_std_rad_s || r.accel_std.maxCoeff() > cfg_.max_accel_std_m_s2) {
    r.status = StaticInitStatus::kImuMoving;
    return r;
  }
  if (r.max_disparity_px > cfg_.max_disparity_px) {
    r.status = StaticInitStatus::kImageMoving;
    return r;
  }
  if (std::abs(f_mean.norm() - gravity_m_s2) > 0.1 * gravity_m_s2) {
    r.status = StaticInitStatus::kBadGravity;
    return r;
  }
  const Eigen::Quaterniond q_G_I = Eigen::Quaterniond::FromTwoVectors(f_mean.normalized(), Vec3::UnitZ());
  r.x0 = ImuState{};
  r.x0.t_ns = t_init;
  r.x0.R_G_I = q_G_I.toRotationMatrix();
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
