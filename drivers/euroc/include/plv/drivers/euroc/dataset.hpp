#pragma once
// Reader for the ASL / EuRoC folder layout (mav0/): cam0 image list (data.csv, CRLF or LF) and
// sensor.yaml, imu0/data.csv (gyro + accel) and sensor.yaml, the ground-truth state
// (state_groundtruth_estimate0/data.csv) and body.yaml. Timestamps are int64 ns of the dataset's clock.
// EuRoC's body frame B is the IMU frame I; the ground-truth world R is our G.
//
// Bad rows never stop a reader: a malformed, non-finite or out-of-order row is dropped and counted in a
// ReadLog with "<file>:<line>: <reason>", and holes in the timing (missing frames, IMU gaps) are counted
// there too. A reader fails (false, *error) only when its file cannot be opened or holds no usable row.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "plv/camera/camera_model.hpp"
#include "plv/drivers/euroc/read_log.hpp"
#include "plv/drivers/euroc/sensor_yaml.hpp"
#include "plv/eval/trajectory.hpp"
#include "plv/platform/sensor_source.hpp"

namespace plv::drivers::euroc {

struct ImageEntry {
  std::int64_t t_ns = 0;
  std::string path;  ///< <cam0>/data/<file>
  int line = 0;      ///< row of cam0/data.csv (1-based), the frame's sequence number
};

/// One row of state_groundtruth_estimate0/data.csv (pose-only files leave v and the biases zero).
struct GroundTruthState {
  std::int64_t t_ns = 0;
  Eigen::Vector3d p_I_in_G = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_G_I = Eigen::Quaterniond::Identity();  ///< R_G_I
  Eigen::Vector3d v_I_in_G = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();  ///< gyro bias [rad/s]
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();  ///< accelerometer bias [m/s^2]
};

/// <cam0_dir>/data.csv. Rows whose timestamp does not increase are dropped; a step over 1.5 times the
/// median frame period is a gap (ReadLog::gaps, ::missing_frames).
bool read_image_list(const std::string& cam0_dir, std::vector<ImageEntry>* out, ReadLog* log, std::string* error);

/// A ground-truth CSV (timestamp, p xyz, q wxyz[, v xyz, b_g xyz, b_a xyz]).
bool read_groundtruth(const std::string& csv_path, std::vector<GroundTruthState>* out, ReadLog* log,
                      std::string* error);

/// imu0/data.csv (timestamp, w xyz, a xyz) as the sensor boundary's samples (plv::platform::ImuSample,
/// in the IMU frame), each with sequence = its row of the CSV (1-based): the replay's IMU source emits
/// that sequence and messages cite it as <file>:<line>. Out-of-order and repeated stamps are dropped; a
/// step over 2.5 nominal periods (1 / rate_hz; rate_hz <= 0: the median step) is a counted gap.
bool read_imu(const std::string& csv_path, double rate_hz, std::vector<plv::platform::ImuSample>* out, ReadLog* log,
              std::string* error);

/// The CSV row (1-based) of a sample read_imu() produced.
inline int csv_line(const plv::platform::ImuSample& s) { return static_cast<int>(s.sequence); }

/// The ground-truth poses as a plv::eval trajectory (for plv::eval::interpolate and the metrics).
plv::eval::Trajectory to_trajectory(const std::vector<GroundTruthState>& gt);

/// Ground-truth state at t: position, velocity and biases linear, rotation slerp (plv::eval::interpolate);
/// false outside the ground truth or across a gap over max_gap_ns.
bool interpolate_state(const std::vector<GroundTruthState>& gt, std::int64_t t_ns, std::int64_t max_gap_ns,
                       GroundTruthState* out);

/// R_Ia_Ib: rotation of the IMU from t_a to t_b, integrating the piecewise constant rates minus b_g;
/// false if [t_a, t_b] is not covered.
bool integrate_gyro(const std::vector<plv::platform::ImuSample>& imu, std::int64_t t_a, std::int64_t t_b,
                    const Eigen::Vector3d& b_g, Eigen::Matrix3d* R_Ia_Ib);

/// One ASL sequence folder (mav0). Images are listed, not decoded (the camera source decodes them).
struct EurocSequence {
  std::string mav0_dir;
  plv::CameraModel cam;      ///< cam0/sensor.yaml
  ImuCalibration imu_calib;  ///< imu0/sensor.yaml
  BodyInfo body;             ///< body.yaml (optional)
  std::vector<ImageEntry> images;
  std::vector<plv::platform::ImuSample> imu;  ///< imu0/data.csv (read_imu: sequence = CSV row)
  std::vector<GroundTruthState> gt;           ///< empty when the folder has no ground truth
  plv::eval::Trajectory gt_poses;             ///< the same as a trajectory
  ReadLog log;                                ///< drops and gaps of all files

  /// Load everything under mav0_dir (a folder holding cam0/, imu0/, ...; a dataset folder holding mav0/
  /// is accepted too). False with *error naming the file that failed.
  bool load(const std::string& dir, std::string* error);
  /// Camera pose at image k from the ground truth: R_G_C and p_C_in_G.
  bool camera_pose(std::size_t k, Eigen::Matrix3d* R_G_C, Eigen::Vector3d* p_C_in_G) const;
  /// Gyro rotation prior for image k (k >= 1): R_Ck_Ck-1 = R_C_I R_Ik_Ik-1 R_I_C, with the gyro bias
  /// from the ground truth at t_k-1 (as a running filter would supply its bias estimate; the EuRoC gyro
  /// bias, ~0.08 rad/s, is 0.23 degrees per frame at 20 Hz).
  bool gyro_prior(std::size_t k, Eigen::Matrix3d* R_cur_prev) const;
};

/// Ground-truth samples further apart than this are a gap that interpolation does not bridge.
inline constexpr std::int64_t kMaxGroundTruthGapNs = 200'000'000;

}  // namespace plv::drivers::euroc
