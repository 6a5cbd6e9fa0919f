#pragma once
// Reader for EuRoC / Kalibr camera sensor.yaml files (cam0/sensor.yaml): resolution, intrinsics,
// camera_model (pinhole), distortion_model (radial-tangential | equidistant), distortion_coefficients
// and T_BS (camera to body = IMU, 4x4 row-major; optional rows/cols must be 4). Parsed with yaml-cpp
// (plv/yaml/yaml_file.hpp: UTF-8 BOM, quotes and '#' in values, one document, no control
// characters, no duplicate keys); other keys are ignored. Checked: resolution two integers in
// 1..65536, intrinsics 4 finite numbers with fu, fv > 0, distortion_coefficients 4 finite numbers,
// T_BS.data 16 finite numbers forming a rigid transform. Every error names the file, the line and
// the reason ("EOF" for a missing key); no input makes it crash or throw. A Kalibr camchain-imucam.yaml
// (top-level key cam0) is read too, its camera cam0 (kalibr_camchain.hpp).
#include <string>
#include <string_view>

#include "plv/camera/camera_model.hpp"

namespace plv::frontend {

/// Parse the text of a sensor.yaml; `name` is used in error messages. On failure returns false,
/// leaves *out unchanged and sets *error (if given) to "name:line: reason".
bool parse_camera_yaml(std::string_view text, std::string_view name, CameraModel* out, std::string* error);

/// Read and parse a file.
bool load_camera_yaml(const std::string& path, CameraModel* out, std::string* error);

}  // namespace plv::frontend
