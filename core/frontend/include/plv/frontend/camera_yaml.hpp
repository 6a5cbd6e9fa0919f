#pragma once
// Reader for EuRoC / Kalibr camera sensor.yaml files (cam0/sensor.yaml): resolution, intrinsics,
// camera_model (pinhole), distortion_model (radial-tangential | equidistant), distortion_coefficients
// and T_BS (camera to body = IMU, 4x4 row-major). Only the YAML subset these files use is accepted:
// "key: scalar", "key: [flow, list]" (which may span lines), and one level of nested block mapping.
// Every error names the file, the line and the reason; no input makes it crash or throw.
#include <string>
#include <string_view>

#include "plv/frontend/camera_model.hpp"

namespace plv::frontend {

/// Parse the text of a sensor.yaml; `name` is used in error messages. On failure returns false,
/// leaves *out unchanged and sets *error (if given) to "name:line: reason".
bool parse_camera_yaml(std::string_view text, std::string_view name, CameraModel* out, std::string* error);

/// Read and parse a file.
bool load_camera_yaml(const std::string& path, CameraModel* out, std::string* error);

}  // namespace plv::frontend
