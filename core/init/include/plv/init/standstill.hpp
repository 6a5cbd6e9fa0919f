#pragma once
// Standstill detection from the IMU and the images (docs/replay.md, "Initialization" and "Zero-velocity
// update"). Used by the static initializer (static_init.hpp) and, while the filter runs, to decide when
// a zero-velocity update applies.
//
// Over a window [t - W, t]: the per-axis standard deviation of the gyro and accel samples (which still
// sees rotor vibration on a landed MAV) stays under its bounds, AND every frame's image disparity (median
// pixel motion of the point tracks since the previous frame) stays under its bound, with at least
// min_frames frames in the window. The window's means and spreads are reported either way.
//
// Eigen only, fixed capacity, no heap.
#include <array>
#include <cstdint>

#include "plv/estimator/imu.hpp"
#include "plv/estimator/types.hpp"

namespace plv::init {

struct StandstillConfig {
  double window_s = 1.0;             ///< window W
  double max_gyro_std_rad_s = 0.15;  ///< per-axis sample spread bound (rotor vibration passes)
  double max_accel_std_m_s2 = 2.0;   ///< per-axis sample spread bound
  double max_disparity_px = 1.0;     ///< median track motion between consecutive frames
  int min_frames = 5;                ///< frames with a disparity inside the window
};

enum class StandstillStatus : std::uint8_t {
  kStill,
  kNotEnoughData,  ///< the window is not yet covered by IMU samples and frames
  kImuMoving,      ///< the IMU spread is over a bound
  kImageMoving,    ///< a frame's disparity is over the bound
};

const char* to_string(StandstillStatus s);

struct StandstillResult {
  StandstillStatus status = StandstillStatus::kNotEnoughData;
  Vec3 gyro_mean = Vec3::Zero(), accel_mean = Vec3::Zero();  ///< the window's means
  Vec3 gyro_std = Vec3::Zero(), accel_std = Vec3::Zero();    ///< the window's per-axis spreads
  double max_disparity_px = 0.0;                             ///< the window's largest frame disparity
  int imu_samples = 0, frames = 0;                           ///< in the window
};

class StandstillDetector {
 public:
  static constexpr int kImuCapacity = 2048;  ///< > W x rate (1 s x 200 Hz); older samples are forgotten
  static constexpr int kFrameCapacity = 256;

  explicit StandstillDetector(const StandstillConfig& cfg = {}) : cfg_(cfg) {}

  const StandstillConfig& config() const { return cfg_; }

  /// Samples not after the newest one, and non-finite ones, are ignored.
  void add_imu(const ImuSample& s);
  /// One frame's disparity (median pixel motion of its tracks from the previous frame); non-finite
  /// counts as moving.
  void add_frame(TimeNs t_ns, double disparity_px);

  /// The test over [t - W, t] (samples and frames after t are not used).
  StandstillResult test(TimeNs t) const;

 private:
  StandstillConfig cfg_;
  std::array<ImuSample, kImuCapacity> imu_{};
  int imu_head_ = 0, imu_count_ = 0;
  std::array<TimeNs, kFrameCapacity> frame_t_{};
  std::array<double, kFrameCapacity> frame_disp_{};
  int frame_head_ = 0, frame_count_ = 0;
};

}  // namespace plv::init
