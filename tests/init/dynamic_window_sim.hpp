#pragma once
// Measurement-level simulator of short visual-inertial windows for the dynamic initializer's tests
// (docs/init.md, "Tests"). EuRoC-like: ADIS16448 noise (plv::ImuNoise defaults, MH_05 imu0/sensor.yaml)
// at 200 Hz with random turn-on biases and their random walk (core/sim's IMU simulator), a 20 Hz camera
// with MH_05 cam0's extrinsics, 752x480 image, 458 px focal, 1 px pixel noise on the normalised plane.
//
// Motion: p(t) = p0 + v_c t + sum of one sinusoid per axis; attitude Rz(yaw) Ry(pitch) Rx(roll) R_base
// (IMU x up, z forward, as EuRoC's MAV) with sinusoidal angles. Landmarks are drawn in the views of the
// first, middle and last frame at depths 2.5-8 m (WindowSpec); a landmark is observed in every frame that sees it.
// A start from rest (WindowSpec::start_s > 0) runs the motion on a warped clock tau(t) with tau' = e(t), e the
// quintic smoothstep from 0 at start_s to 1 at start_s + ramp_s (> 0): at rest before; position C3 (velocity,
// acceleration and jerk continuous), so the IMU sees a continuous specific force and a C2 angular rate.
#include <algorithm>
#include <cmath>
#include <vector>

#include "plv/estimator/config.hpp"
#include "plv/estimator/point_tracks.hpp"
#include "plv/estimator/so3.hpp"
#include "plv/sim/imu_sim.hpp"
#include "plv/sim/rng.hpp"

namespace plv::test {

/// kSlowTranslation: a slow take-off (MH_05's first seconds): 0.1-0.2 m/s accelerating by 0.15-0.25 m/s^2
/// mostly upwards, 1-2 cm sinusoids at 5-8 rad/s for excitation, attitude sinusoids of 0.02-0.05 rad.
enum class Motion { kRandom, kConstantVelocity, kPureRotation, kStatic, kSlowTranslation };

struct WindowSpec {
  Motion motion = Motion::kRandom;
  std::uint64_t seed = 100;  ///< the default window is a well-excited one
  double duration_s = 2.0;
  double imu_rate_hz = 200.0;
  double cam_rate_hz = 20.0;
  int landmarks_per_view = 60;  ///< drawn in each of 3 views
  double pixel_sigma_px = 1.0;
  double focal_px = 458.0;
  double gyro_bias_sigma = 0.03;                ///< turn-on bias spread drawn per seed [rad/s]
  double accel_bias_sigma = 0.1;                ///< [m/s^2]
  Vec3 gyro_bias_offset = Vec3::Zero();         ///< added to the drawn turn-on gyro bias [rad/s]
  double min_depth_m = 2.5, max_depth_m = 8.0;  ///< landmark depths in the views they are drawn in
  double start_s = 0.0;                         ///< > 0: at rest until start_s, then the motion ramps in
  double ramp_s = 0.5;                          ///< over ramp_s (see the header)
};

/// The IMU states along the motion (R, p, v, a, w_I).
class WindowMotion {
 public:
  WindowMotion(Motion m, sim::Rng& rng) {
    yaw0_ = rng.uniform(-M_PI, M_PI);
    for (int a = 0; a < 3; ++a) {
      amp_[a] = (m == Motion::kRandom) ? rng.uniform(0.2, 0.6) * (a == 2 ? 0.5 : 1.0) : 0.0;
      om_[a] = rng.uniform(1.0, 2.5);
      ph_[a] = rng.uniform(0.0, 2.0 * M_PI);
      rot_amp_[a] = rng.uniform(0.05, 0.15);
      rot_om_[a] = rng.uniform(0.8, 2.0);
      rot_ph_[a] = rng.uniform(0.0, 2.0 * M_PI);
    }
    if (m == Motion::kPureRotation) rot_amp_[2] = 0.4;  // yaw
    if (m == Motion::kStatic) rot_amp_ = {0.0, 0.0, 0.0};
    const double speed = (m == Motion::kRandom || m == Motion::kConstantVelocity) ? rng.uniform(0.4, 1.2) : 0.0;
    const double dir = yaw0_ + rng.uniform(-1.0, 1.0);  // roughly along the view, some sideways
    v_c_ = speed * Vec3(std::cos(dir), std::sin(dir), 0.0);
    p0_ = Vec3(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(0.5, 1.5));
    if (m == Motion::kSlowTranslation) {
      const Vec3 up = Vec3(0.3 * std::cos(dir), 0.3 * std::sin(dir), 1.0).normalized();
      v_c_ = rng.uniform(0.1, 0.2) * up;
      a_c_ = rng.uniform(0.15, 0.25) * up;
      for (int a = 0; a < 3; ++a) {
        amp_[a] = rng.uniform(0.01, 0.02);
        om_[a] = rng.uniform(5.0, 8.0);
        rot_amp_[a] = rng.uniform(0.02, 0.05);
      }
    }
  }

  Mat3 attitude(double t) const {
    Mat3 base;  // columns: IMU x = up, y, z = forward (along G x before the yaw)
    base << 0.0, 0.0, 1.0, 0.0, -1.0, 0.0, 1.0, 0.0, 0.0;
    const double roll = rot_amp_[0] * std::sin(rot_om_[0] * t + rot_ph_[0]);
    const double pitch = rot_amp_[1] * std::sin(rot_om_[1] * t + rot_ph_[1]);
    const double yaw = yaw0_ + rot_amp_[2] * std::sin(rot_om_[2] * t + rot_ph_[2]);
    return so3::Exp(Vec3(0, 0, yaw)) * so3::Exp(Vec3(0, pitch, 0)) * so3::Exp(Vec3(roll, 0, 0)) * base;
  }

  sim::TrajectoryState at(double t) const {
    sim::TrajectoryState s;
    s.p_I_in_G = p0_ + v_c_ * t + 0.5 * t * t * a_c_;
    s.v_I_in_G = v_c_ + t * a_c_;
    for (int a = 0; a < 3; ++a) {
      s.p_I_in_G(a) += amp_[a] * std::sin(om_[a] * t + ph_[a]);
      s.v_I_in_G(a) += amp_[a] * om_[a] * std::cos(om_[a] * t + ph_[a]);
      s.a_I_in_G(a) = a_c_(a) - amp_[a] * om_[a] * om_[a] * std::sin(om_[a] * t + ph_[a]);
    }
    s.R_G_I = attitude(t);
    constexpr double h = 1e-5;
    s.w_I = so3::vee(s.R_G_I.transpose() * (attitude(t + h) - attitude(t - h)) / (2.0 * h));
    return s;
  }

 private:
  double yaw0_ = 0.0;
  std::array<double, 3> amp_{}, om_{}, ph_{}, rot_amp_{}, rot_om_{}, rot_ph_{};
  Vec3 v_c_ = Vec3::Zero(), a_c_ = Vec3::Zero(), p0_ = Vec3::Zero();
};

/// The motion started from rest at start_s (the header): p(t) = P(tau), v = e V(tau), a = e^2 A(tau) + e' V(tau),
/// w_I = e W(tau), with tau = integral of e, e(u) = 10u^3 - 15u^4 + 6u^5, u = (t - start_s) / ramp_s in [0, 1].
inline sim::TrajectoryState started_at(const WindowMotion& m, double t, double start_s, double ramp_s) {
  if (start_s <= 0.0) return m.at(t);
  const double u = std::clamp((t - start_s) / ramp_s, 0.0, 1.0);
  const double e = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
  const double de = 30.0 * u * u * (1.0 - u) * (1.0 - u) / ramp_s;
  const double tau = t <= start_s ? 0.0
                     : u < 1.0    ? ramp_s * u * u * u * u * (2.5 - 3.0 * u + u * u)
                                  : 0.5 * ramp_s + (t - start_s - ramp_s);
  sim::TrajectoryState s = m.at(tau);
  s.a_I_in_G = e * e * s.a_I_in_G + de * s.v_I_in_G;
  s.v_I_in_G *= e;
  s.w_I *= e;
  return s;
}

/// MH_05 cam0's T_BS (EuRoC): camera to IMU.
inline Extrinsics euroc_cam0_extrinsics() {
  Extrinsics T;
  T.R_I_C << 0.0148655429818, -0.999880929698, 0.00414029679422, 0.999557249008, 0.0149672133247, 0.025715529948,
      -0.0257744366974, 0.00375618835797, 0.999660727178;
  T.R_I_C = so3::normalized(T.R_I_C);
  T.p_C_in_I = Vec3(-0.0216401454975, -0.064676986768, 0.00981073058949);
  return T;
}

struct SimWindow {
  std::vector<ImuSample> imu;
  std::vector<TimeNs> frame_t;
  std::vector<std::vector<PointObservation>> obs;
  std::vector<sim::TrajectoryState> truth;  ///< at the frames
  std::vector<sim::ImuBias> bias;           ///< at the frames
  FilterConfig filter;
};

inline SimWindow simulate_window(const WindowSpec& spec) {
  SimWindow w;
  w.filter.T_I_C = euroc_cam0_extrinsics();
  w.filter.pixel_sigma_norm = spec.pixel_sigma_px / spec.focal_px;
  sim::Rng motion_rng(spec.seed, 0, sim::Stream::kInitialError);
  const WindowMotion motion(spec.motion, motion_rng);
  const TimeNs t0 = 1'000'000'000;  // an arbitrary clock origin
  sim::ImuSimConfig ic;
  ic.rate_hz = spec.imu_rate_hz;
  ic.b_g0 = motion_rng.normal3(spec.gyro_bias_sigma) + spec.gyro_bias_offset;
  ic.b_a0 = motion_rng.normal3(spec.accel_bias_sigma);
  sim::Rng noise(spec.seed, 0, sim::Stream::kImuNoise), walk(spec.seed, 0, sim::Stream::kImuBiasWalk);
  const int n_imu = static_cast<int>(std::lround(spec.duration_s * spec.imu_rate_hz)) + 1;
  std::vector<sim::ImuBias> biases;
  auto state = [&](double t) { return started_at(motion, t, spec.start_s, spec.ramp_s); };
  w.imu = sim::simulate_imu(state, ic, t0, n_imu, noise, walk, &biases);

  const int n_frames = static_cast<int>(std::lround(spec.duration_s * spec.cam_rate_hz)) + 1;
  const TimeNs imu_dt = ic.dt_ns();
  for (int k = 0; k < n_frames; ++k) {
    const TimeNs t = t0 + s_to_ns(k / spec.cam_rate_hz);
    w.frame_t.push_back(t);
    w.truth.push_back(state(ns_to_s(t - t0)));
    const auto j = static_cast<std::size_t>(std::min<TimeNs>((t - t0) / imu_dt, n_imu - 1));
    w.bias.push_back(biases[j]);
  }
  auto camera = [&](int k, Mat3& R_G_C, Vec3& p_C) {
    const sim::TrajectoryState& s = w.truth[static_cast<std::size_t>(k)];
    R_G_C = s.R_G_I * w.filter.T_I_C.R_I_C;
    p_C = s.p_I_in_G + s.R_G_I * w.filter.T_I_C.p_C_in_I;
  };
  sim::Rng lm_rng(spec.seed, 0, sim::Stream::kLandmarks);
  std::vector<Vec3> landmarks;
  for (int view : {0, n_frames / 2, n_frames - 1}) {
    Mat3 R;
    Vec3 p;
    camera(view, R, p);
    for (int i = 0; i < spec.landmarks_per_view; ++i) {
      const Vec3 b(lm_rng.uniform(-0.75, 0.75), lm_rng.uniform(-0.48, 0.48), 1.0);
      landmarks.push_back(p + R * (b * lm_rng.uniform(spec.min_depth_m, spec.max_depth_m)));
    }
  }
  sim::Rng px(spec.seed, 0, sim::Stream::kPixelNoise);
  for (int k = 0; k < n_frames; ++k) {
    Mat3 R;
    Vec3 p;
    camera(k, R, p);
    std::vector<PointObservation> o;
    for (std::size_t i = 0; i < landmarks.size(); ++i) {
      const Vec3 q = R.transpose() * (landmarks[i] - p);
      const Vec2 n = px.normal2(w.filter.pixel_sigma_norm);
      if (q.z() < 0.3) continue;
      const Vec2 uv = q.head<2>() / q.z();
      if (std::abs(uv.x()) > 376.0 / spec.focal_px || std::abs(uv.y()) > 240.0 / spec.focal_px) continue;
      o.push_back(PointObservation{i + 1, uv + n});
    }
    w.obs.push_back(o);
  }
  return w;
}

}  // namespace plv::test
