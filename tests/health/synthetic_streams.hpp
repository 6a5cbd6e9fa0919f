#pragma once
// Synthetic IMU and camera streams for the health tests: a platform hovering with gentle rotation and
// vibration, sampled like a real IMU (noise, exact period). Deterministic (seeded).
#include <cmath>
#include <random>
#include <vector>

#include "plv/estimator/imu.hpp"

namespace plv::health::test {

struct SyntheticSpec {
  double imu_rate_hz = 200.0;
  double cam_rate_hz = 20.0;
  double duration_s = 20.0;
  TimeNs t0_ns = 1'000'000'000'000;  ///< 1000 s
  double imu_lead_s = 1.0;           ///< IMU starts this long before the first frame
  double imu_trail_s = 0.5;          ///< ... and ends this long after the last
  unsigned seed = 7;
};

inline std::vector<ImuSample> synthetic_imu(const SyntheticSpec& s) {
  std::mt19937 rng(s.seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<ImuSample> out;
  const double span = s.duration_s + s.imu_lead_s + s.imu_trail_s;
  const long count = static_cast<long>(span * s.imu_rate_hz);
  const TimeNs start = s.t0_ns - s_to_ns(s.imu_lead_s);
  for (long i = 0; i < count; ++i) {
    ImuSample x;
    x.t_ns = start + s_to_ns(static_cast<double>(i) / s.imu_rate_hz);
    const double t = static_cast<double>(i) / s.imu_rate_hz;
    x.gyro_rad_s = Vec3(0.3 * std::sin(0.7 * t), 0.2 * std::cos(0.5 * t), 0.25 * std::sin(0.3 * t + 1.0)) +
                   0.01 * Vec3(n(rng), n(rng), n(rng));
    x.accel_m_s2 = Vec3(0.5 * std::sin(1.1 * t), 0.4 * std::cos(0.9 * t), 9.81) + 0.8 * Vec3(n(rng), n(rng), n(rng));
    out.push_back(x);
  }
  return out;
}

inline std::vector<TimeNs> synthetic_frames(const SyntheticSpec& s) {
  std::vector<TimeNs> out;
  const long count = static_cast<long>(s.duration_s * s.cam_rate_hz);
  for (long i = 0; i < count; ++i) out.push_back(s.t0_ns + s_to_ns(static_cast<double>(i) / s.cam_rate_hz));
  return out;
}

}  // namespace plv::health::test
