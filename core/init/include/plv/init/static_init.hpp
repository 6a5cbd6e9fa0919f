#pragma once
// Filter initialization (docs/replay.md, "Initialization").
//
// Static: the platform stands still for a window of W seconds (StandstillDetector, standstill.hpp: IMU
// sample spread and image disparity under their bounds). Then, with the window means w_mean and f_mean:
//   gravity alignment: R_G_I is the smallest rotation that takes f_mean / |f_mean| to +z of G (at rest
//   the specific force is -g, i.e. points up); yaw is unobservable and set by that choice;
//   gyro bias: b_g = w_mean (Earth rate, 7e-5 rad/s, is below the sensor's noise);
//   v = 0, p = 0 (the global-position and yaw gauge), b_a = 0 with its prior.
// P0 is diagonal in the filter's error order [th, v, p, b_g, b_a] (StaticInitConfig's sigmas).
//
// From ground truth (evaluation only): the full state at the first frame and a small P0.
//
// Eigen only, fixed capacity, no heap.
#include <cstdint>

#include "plv/estimator/imu.hpp"
#include "plv/estimator/state.hpp"
#include "plv/init/standstill.hpp"

namespace plv::init {

struct StaticInitConfig {
  StandstillConfig standstill;       ///< window W and the standstill bounds
  double sigma_tilt_rad = 0.02;      ///< P0: roll / pitch (accel bias and vibration)
  double sigma_yaw_rad = 0.01;       ///< P0: yaw (a gauge; small)
  double sigma_velocity_m_s = 0.02;  ///< P0
  double sigma_position_m = 1e-4;    ///< P0 (a gauge)
  double sigma_gyro_bias_rad_s = 0.005;
  double sigma_accel_bias_m_s2 = 0.1;
};

enum class StaticInitStatus : std::uint8_t {
  kOk,
  kNotEnoughData,  ///< the window is not yet covered by IMU samples and frames
  kImuMoving,      ///< the IMU spread is over a bound
  kImageMoving,    ///< a frame's disparity is over the bound
  kBadGravity,     ///< |f_mean| is far from g
};

const char* to_string(StaticInitStatus s);

struct StaticInitResult {
  StaticInitStatus status = StaticInitStatus::kNotEnoughData;
  ImuState x0;  ///< at t_init (R_G_I, b_g; v = p = b_a = 0)
  Mat<15, 15> P0 = Mat<15, 15>::Zero();
  Vec3 gyro_std = Vec3::Zero(), accel_std = Vec3::Zero();  ///< the window's spreads
  double max_disparity_px = 0.0;                           ///< the window's largest frame disparity
};

class StaticInitializer {
 public:
  explicit StaticInitializer(const StaticInitConfig& cfg = {}) : cfg_(cfg), det_(cfg.standstill) {}

  void add_imu(const ImuSample& s) { det_.add_imu(s); }
  /// One frame's disparity (median pixel motion of its tracks from the previous frame).
  void add_frame(TimeNs t_ns, double disparity_px) { det_.add_frame(t_ns, disparity_px); }

  /// Try to initialize at t_init (usually the newest frame; the window is [t_init - W, t_init]).
  StaticInitResult try_initialize(TimeNs t_init, double gravity_m_s2 = 9.81) const;

 private:
  StaticInitConfig cfg_;
  StandstillDetector det_;
};

/// P0 for a start from the ground truth: diagonal with these sigmas in [th, v, p, b_g, b_a].
Mat<15, 15> groundtruth_prior(double sigma_th_rad, double sigma_v_m_s, double sigma_p_m, double sigma_bg_rad_s,
                              double sigma_ba_m_s2);

}  // namespace plv::init
