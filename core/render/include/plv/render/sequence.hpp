#pragma once
// A rendered sequence in the ASL / EuRoC layout (docs/render.md):
//   DIR/mav0/body.yaml
//   DIR/mav0/cam0/{sensor.yaml, data.csv (CRLF, as EuRoC), data/<t_ns>.png}   752x480 mono8, 20 Hz
//   DIR/mav0/imu0/{sensor.yaml, data.csv}                                     200 Hz, ADIS16448 model
//   DIR/mav0/state_groundtruth_estimate0/{sensor.yaml, data.csv}              exact, at the IMU stamps
//   DIR/plv_render.yaml                                                       how it was made
// Everything is a pure function of the configuration (seed included): reruns give identical bytes,
// whatever the thread count.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "plv/camera/euroc_cam0.hpp"
#include "plv/estimator/imu.hpp"
#include "plv/estimator/types.hpp"
#include "plv/render/room_trajectory.hpp"
#include "plv/sim/imu_sim.hpp"

namespace plv::render {

struct SequenceConfig {
  double seconds = 30.0;                     ///< frames at t0 + k / 20 s for k < round(20 seconds)
  std::uint64_t seed = 1;                    ///< trajectory phases, textures, IMU and pixel noise, biases
  TimeNs t0_ns = 1'700'000'000'000'000'000;  ///< first frame and first IMU sample (EuRoC-like epoch stamps)
  RoomTrajectoryConfig trajectory;           ///< 1 s at rest, then a 1.5 s smooth start
  CameraModel camera = euroc_cam0();
  double camera_rate_hz = 20.0;  ///< EuRoC cam0
  double imu_rate_hz = 200.0;    ///< EuRoC imu0
  ImuNoise imu_noise;            ///< EuRoC ADIS16448 (mav0/imu0/sensor.yaml)
  bool imu_white_noise = true;
  bool imu_bias_walk = true;
  double gyro_bias0_max = 0.03;    ///< [rad/s] initial gyro bias, uniform in +-max per axis
  double accel_bias0_max = 0.1;    ///< [m/s^2] initial accelerometer bias, uniform in +-max per axis
  float pixel_noise_sigma = 1.5F;  ///< [grey levels]
  int threads = 0;                 ///< render threads; 0: std::thread::hardware_concurrency()
  bool overwrite = false;          ///< replace an existing DIR/mav0
};

/// The non-image content of a sequence: IMU samples, the true state at each IMU stamp, frame stamps.
struct SequenceData {
  std::vector<ImuSample> imu;
  std::vector<sim::ImuBias> bias;           ///< true biases at each IMU sample
  std::vector<sim::TrajectoryState> truth;  ///< at each IMU sample
  std::vector<TimeNs> frame_t_ns;
  int imu_per_frame = 10;  ///< frame k is at IMU sample k * imu_per_frame
};

/// Number of frames of `seconds` at `rate_hz` (round(seconds rate), at least 1).
int frame_count(double seconds, double rate_hz);

/// Build the IMU, truth and stamps. False with *error for an invalid configuration.
bool make_sequence_data(const SequenceConfig& cfg, SequenceData* out, std::string* error);

/// Check a configuration: false with a message naming the bad field.
bool validate(const SequenceConfig& cfg, std::string* error);

struct SequenceStats {
  int frames = 0;
  int imu_samples = 0;
  int threads = 0;
  double wall_s = 0.0;         ///< everything, files included
  double images_wall_s = 0.0;  ///< rendering and writing the PNGs
  /// Per frame, thread CPU time [ms] (insensitive to other processes): rendering, PNG encode + write.
  std::vector<double> render_cpu_ms, png_cpu_ms;
};

/// Write the whole folder under out_dir. False with *error (naming the file or field) on failure.
bool write_sequence(const std::string& out_dir, const SequenceConfig& cfg, SequenceStats* stats, std::string* error);

/// Camera pose at a true IMU state: R_G_C = R_G_I R_I_C, p_C_in_G = p_I_in_G + R_G_I p_C_in_I.
void camera_pose(const CameraModel& cam, const sim::TrajectoryState& s, Mat3* R_G_C, Vec3* p_C_in_G);

}  // namespace plv::render
