#pragma once
// Readers for the EuRoC ASL folder layout used by tests and programs: the cam0 image list
// (data.csv, CRLF line ends) and the ground-truth state (state_groundtruth_estimate0/data.csv),
// interpolated at camera stamps. Timestamps are int64 ns. EuRoC's body frame B is the IMU frame I.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "plv/frontend/camera_model.hpp"

namespace plv::frontend {

struct ImageEntry {
  std::int64_t t_ns = 0;
  std::string path;  ///< absolute or relative to the working directory: <cam0>/data/<file>
};

struct GroundTruthPose {
  std::int64_t t_ns = 0;
  Eigen::Vector3d p_I_in_G = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_G_I = Eigen::Quaterniond::Identity();  ///< R_G_I
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();              ///< gyro bias [rad/s] (columns 11..13)
};

struct GyroSample {
  std::int64_t t_ns = 0;
  Eigen::Vector3d w = Eigen::Vector3d::Zero();  ///< [rad/s] in the IMU frame
};

/// Read <cam0_dir>/data.csv. Returns false with *error on a missing file or a malformed line.
bool read_image_list(const std::string& cam0_dir, std::vector<ImageEntry>* out, std::string* error);

/// Read a ground-truth CSV (timestamp, p xyz, q wxyz, v xyz, b_g xyz, ...). Returns false with *error on failure.
bool read_groundtruth(const std::string& csv_path, std::vector<GroundTruthPose>* out, std::string* error);

/// Read the gyro columns of imu0/data.csv.
bool read_gyro(const std::string& csv_path, std::vector<GyroSample>* out, std::string* error);

/// R_Ia_Ib: rotation of the IMU from t_a to t_b by integrating the (piecewise constant) rates minus
/// the bias b_g; false if [t_a, t_b] is not covered.
bool integrate_gyro(const std::vector<GyroSample>& imu, std::int64_t t_a, std::int64_t t_b, const Eigen::Vector3d& b_g,
                    Eigen::Matrix3d* R_Ia_Ib);

/// Pose at t (linear in position, slerp in rotation) from a time-sorted list; false if t is outside.
bool interpolate_pose(const std::vector<GroundTruthPose>& gt, std::int64_t t_ns, GroundTruthPose* out);

/// One EuRoC sequence folder (mav0): camera model from cam0/sensor.yaml, image list, ground truth and
/// gyro. Images are not read here (the library does not depend on imgcodecs).
struct EurocSequence {
  CameraModel cam;
  std::vector<ImageEntry> images;
  std::vector<GroundTruthPose> gt;
  std::vector<GyroSample> gyro;

  /// Load everything under mav0_dir; false with *error naming the file that failed.
  bool load(const std::string& mav0_dir, std::string* error);
  /// Camera pose at image k from the ground truth: R_G_C and p_C_in_G.
  bool camera_pose(std::size_t k, Eigen::Matrix3d* R_G_C, Eigen::Vector3d* p_C_in_G) const;
  /// Gyro rotation prior for image k (k >= 1): R_Ck_Ck-1 = R_C_I R_Ik_Ik-1 R_I_C, with the gyro bias
  /// taken from the ground truth at t_k-1 (as a running filter would supply its bias estimate; the
  /// EuRoC gyro bias, ~0.08 rad/s, is 0.23 degrees per frame at 20 Hz).
  bool gyro_prior(std::size_t k, Eigen::Matrix3d* R_cur_prev) const;
};

}  // namespace plv::frontend
