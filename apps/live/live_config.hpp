#pragma once
// plv_live's configuration file, read with yaml-cpp (plv/yaml/yaml_file.hpp): sections camera, imu,
// record, run of "key: value" (quotes, '#' inside values, a UTF-8 BOM are fine). Unknown sections or
// keys, duplicate keys, lists or mappings where a value belongs, malformed YAML and out-of-range
// values are errors naming file:line and the key; a directory or unreadable file says so.
#include <map>
#include <string>

#include "plv/drivers/adis16448.hpp"
#include "plv/drivers/can_imu_source.hpp"
#include "plv/drivers/spidev_transport.hpp"
#include "plv/drivers/v4l2_camera.hpp"

namespace plv::live {

enum class ImuKind { kCan, kAdis16448 };

struct LiveConfig {
  drivers::V4l2Config camera;
  std::string camera_calibration;  ///< Kalibr/EuRoC-style cam0 sensor.yaml, copied into the recording
  ImuKind imu = ImuKind::kCan;
  drivers::CanImuConfig can;
  drivers::SpidevConfig spi;
  drivers::Adis16448Config adis;
  std::string imu_calibration;  ///< imu0 sensor.yaml
  std::string record_path;      ///< empty: do not record
  double duration_s = 10.0;
  // The estimator (plv_live without --record-only; docs/drivers.md, "plv_live").
  std::string variant = "plv-iekf";      ///< run.variant: a plv::sim variant name (checked by the program)
  double rate_hz = 200.0;                ///< run.rate_hz: estimator loop rate
  std::string out_dir = "plv_live_out";  ///< run.out: trajectory.tum, poses.tum, latency.csv, summary.json
};

/// Parses `text` (from `name`, used in messages). Returns false with *error on any problem.
bool parse_live_config(const std::string& text, const std::string& name, LiveConfig* out, std::string* error);
bool load_live_config(const std::string& path, LiveConfig* out, std::string* error);

}  // namespace plv::live
