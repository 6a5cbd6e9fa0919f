#pragma once
// The one calibration loader of the programs (plv_replay, plv_latency, plv_live): a camera model and an
// IMU calibration (Kalibr/EuRoC sensor.yaml) are checked by plv::health::check_calibration (docs/health.md
// "Calibration") before anything runs. Refusals are findings in the caller's registry; the caller stops.
//
// The IMU's T_BS (IMU to body) is refused when it is not the identity, in every program and with the same
// message: plv's body frame is the IMU frame (the filter, the ground truth and the camera's T_BS all refer
// to it). Applying it would have to re-express the camera extrinsics and the ground truth in the IMU
// frame, consistently in replay, metrics and live; refusing is the one rule that cannot be half-applied.
#include <string>

#include "plv/camera/camera_model.hpp"
#include "plv/drivers/euroc/sensor_yaml.hpp"
#include "plv/health/calibration_checks.hpp"
#include "plv/health/registry.hpp"
#include "plv/vio/calibration.hpp"

namespace plv::replay {

/// What check_calibration reads, from the two loaded parts. imu_T_BS_applied is always false (see above).
/// `source` must outlive the returned value (it names the files in the findings).
plv::health::CalibrationInput calibration_input(const plv::CameraModel& cam,
                                                const plv::drivers::euroc::ImuCalibration& imu, const char* source);

/// check_calibration over cam + imu, findings into reg (source names the files). True if no refusal.
bool check_loaded_calibration(const plv::CameraModel& cam, const plv::drivers::euroc::ImuCalibration& imu,
                              const std::string& source, plv::health::Registry& reg);

/// "<parent>/<name>" of a path: short enough for a finding's source, long enough to tell cam0 from imu0.
std::string short_source(const std::string& path);

/// Loads cam_yaml and imu_yaml, checks them (check_loaded_calibration, findings into reg) and fills
/// *calib. False with *error on a file that cannot be read or parsed, or when a check refused (then
/// *error says so and the refusals are in reg).
bool load_calibration(const std::string& cam_yaml, const std::string& imu_yaml, plv::vio::Calibration* calib,
                      plv::health::Registry& reg, std::string* error);

}  // namespace plv::replay
