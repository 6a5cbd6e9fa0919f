#pragma once
// Reader for Kalibr's camera-IMU calibration output (camchain-imucam.yaml): a mapping of cameras
// cam0, cam1, ... each with camera_model, intrinsics [fu, fv, pu, pv], distortion_model,
// distortion_coeffs, resolution [w, h], T_cam_imu (4x4 as a list of 4 rows) and timeshift_cam_imu.
// Parsed with yaml-cpp (plv/yaml/yaml_file.hpp). Kalibr's T_cam_imu maps IMU-frame points into the
// camera frame (T_C_I); the model stores its inverse T_I_C (R_I_C, p_C_in_I).
//
// Checked (each error is "name:line: reason"): the camera key exists; camera_model pinhole;
// distortion_model radtan (= radial-tangential), equidistant or none (zero coefficients); 4
// distortion coefficients (none: absent or 4 zeros); intrinsics 4 finite numbers with fu, fv > 0;
// resolution two integers in 1..65536; T_cam_imu 4 rows of 4 finite numbers forming a rigid transform
// (last row [0 0 0 1] within 1e-9, R^T R = I within 1e-4, det +1; projected onto SO(3)).
// timeshift_cam_imu (t_imu = t_cam + shift): PLV takes camera and IMU stamps as synchronised and does
// not apply an offset, so |shift| over kMaxTimeshiftS (1 ms) is refused (the stamps must be corrected
// first). The bound: an unmodelled offset dt moves the image by about focal * rate * dt; with EuRoC's
// 458 px focal length, 1 ms is 0.09 px at 0.2 rad/s and 0.46 px at 1 rad/s, under the filter's 1 px
// measurement sigma; Kalibr's estimates for hardware-triggered camera-IMU modules are of that order or
// below while software-stamped USB cameras are often off by several ms, which is refused).
#include <string>
#include <string_view>

#include "plv/camera/camera_model.hpp"

namespace plv::frontend {

/// Largest |timeshift_cam_imu| accepted [s] (see above).
inline constexpr double kMaxTimeshiftS = 1e-3;

/// True when `text` parses as a YAML mapping with a top-level key `cam0` (the camchain layout), so
/// callers can tell a camchain from an EuRoC sensor.yaml.
bool looks_like_kalibr_camchain(std::string_view text);

/// Parses camera `camera` (e.g. "cam0") of a camchain text; `name` is used in messages. On failure
/// returns false, leaves *out unchanged and sets *error.
bool parse_kalibr_camchain(std::string_view text, std::string_view name, const std::string& camera, CameraModel* out,
                           std::string* error);

}  // namespace plv::frontend
