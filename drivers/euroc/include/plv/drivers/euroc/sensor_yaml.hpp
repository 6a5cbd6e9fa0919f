#pragma once
// The IMU's and the body's YAML files of an ASL folder (imu0/sensor.yaml, body.yaml). The camera's
// sensor.yaml is read by plv::frontend::load_camera_yaml (intrinsics, distortion, T_BS).
//
// Parsed with yaml-cpp (plv/yaml/yaml_file.hpp: OpenCV's "%YAML:1.0" line, a UTF-8 BOM, quotes, '#'
// inside values, one document, no control characters, no duplicate keys). imu0: the four noise
// figures and rate_hz must be positive finite numbers; T_BS (optional) a mapping with rows/cols 4 if
// given and data 16 finite numbers forming a rigid transform. body: an optional text 'comment'.
// Other keys are ignored. Every error is "<name>:<line>: <reason>" ("<name>: <reason>" for a missing
// key); no input makes the parser crash or throw.
#include <Eigen/Core>
#include <string>
#include <string_view>

namespace plv::drivers::euroc {

/// imu0/sensor.yaml: Kalibr's continuous-time noise model and the IMU's pose in the body frame.
struct ImuCalibration {
  double gyro_noise_density = 0.0;                      ///< [rad/s/sqrt(Hz)]
  double gyro_random_walk = 0.0;                        ///< [rad/s^2/sqrt(Hz)]
  double accel_noise_density = 0.0;                     ///< [m/s^2/sqrt(Hz)]
  double accel_random_walk = 0.0;                       ///< [m/s^3/sqrt(Hz)]
  double rate_hz = 0.0;                                 ///< nominal sample rate
  Eigen::Matrix4d T_B_S = Eigen::Matrix4d::Identity();  ///< IMU (S) to body (B); EuRoC: identity
};

/// body.yaml: only a free-text comment in EuRoC.
struct BodyInfo {
  std::string comment;
};

bool parse_imu_yaml(std::string_view text, std::string_view name, ImuCalibration* out, std::string* error);
bool load_imu_yaml(const std::string& path, ImuCalibration* out, std::string* error);

bool parse_body_yaml(std::string_view text, std::string_view name, BodyInfo* out, std::string* error);
bool load_body_yaml(const std::string& path, BodyInfo* out, std::string* error);

}  // namespace plv::drivers::euroc
