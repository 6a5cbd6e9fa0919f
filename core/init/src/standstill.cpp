#include "plv/init/standstill.hpp"

#include <algorithm>
#include <cmath>

namespace plv::init {

const char* to_string(StandstillStatus s) {
  switch (s) {
    case StandstillStatus::kStill: return "at rest";
    case StandstillStatus::kNotEnoughData: return "window not covered yet";
    case StandstillStatus::kImuMoving: return "IMU not at rest (spread over bound)";
    case StandstillStatus::kImageMoving: return "image moving (disparity over bound)";
  }
  return "?";
}

void StandstillDetector::add_imu(const ImuSample& s) {
  if (imu_count_ > 0 && s.t_ns <= imu_[(imu_head_ + imu_count_ - 1) % kImuCapacity].t_ns) return;
  if (!s.gyro_rad_s.allFinite() || !s.accel_m_s2.allFinite()) return;
  if (imu_count_ == kImuCapacity) {
    imu_head_ = (imu_head_ + 1) % kImuCapacity;
    --imu_count_;
  }
  imu_[(imu_head_ + imu_count_) % kImuCapacity] = s;
  ++imu_count_;
}

void StandstillDetector::add_frame(TimeNs t_ns, double disparity_px) {
  if (frame_count_ == kFrameCapacity) {
    frame_head_ = (frame_head_ + 1) % kFrameCapacity;
    --frame_count_;
  }
  frame_t_[(frame_head_ + frame_count_) % kFrameCapacity] = t_ns;
  frame_disp_[(frame_head_ + frame_count_) % kFrameCapacity] = std::isfinite(disparity_px) ? disparity_px : 1e9;
  ++frame_count_;
}

StandstillResult StandstillDetector::test(TimeNs t) const {
  StandstillResult r;
  const TimeNs t0 = t - s_to_ns(cfg_.window_s);
  if (imu_count_ < 2 || imu_[imu_head_].t_ns > t0) return r;  // the window's start is not covered
  Vec3 sw = Vec3::Zero(), sf = Vec3::Zero(), sww = Vec3::Zero(), sff = Vec3::Zero();
  int n = 0;
  for (int i = 0; i < imu_count_; ++i) {
    const ImuSample& s = imu_[(imu_head_ + i) % kImuCapacity];
    if (s.t_ns < t0 || s.t_ns > t) continue;
    sw += s.gyro_rad_s;
    sf += s.accel_m_s2;
    sww += s.gyro_rad_s.cwiseProduct(s.gyro_rad_s);
    sff += s.accel_m_s2.cwiseProduct(s.accel_m_s2);
    ++n;
  }
  for (int i = 0; i < frame_count_; ++i) {
    const int k = (frame_head_ + i) % kFrameCapacity;
    if (frame_t_[k] < t0 || frame_t_[k] > t) continue;
    r.max_disparity_px = std::max(r.max_disparity_px, frame_disp_[k]);
    ++r.frames;
  }
  r.imu_samples = n;
  if (n < 10 || r.frames < cfg_.min_frames) return r;
  const double inv = 1.0 / n;
  r.gyro_mean = sw * inv;
  r.accel_mean = sf * inv;
  r.gyro_std = (sww * inv - r.gyro_mean.cwiseProduct(r.gyro_mean)).cwiseMax(0.0).cwiseSqrt();
  r.accel_std = (sff * inv - r.accel_mean.cwiseProduct(r.accel_mean)).cwiseMax(0.0).cwiseSqrt();
  if (r.gyro_std.maxCoeff() > cfg_.max_gyro_std_rad_s || r.accel_std.maxCoeff() > cfg_.max_accel_std_m_s2) {
    r.status = StandstillStatus::kImuMoving;
  } else if (r.max_disparity_px > cfg_.max_disparity_px) {
    r.status = StandstillStatus::kImageMoving;
  } else {
    r.status = StandstillStatus::kStill;
  }
  return r;
}

}  // namespace plv::init
