#include "plv/health/finding.hpp"

namespace plv::health {

const char* to_string(Code c) {
  switch (c) {
    case Code::kImuEmpty: return "imu_empty";
    case Code::kCameraEmpty: return "camera_empty";
    case Code::kImuNonFinite: return "imu_non_finite";
    case Code::kImuTimeNotIncreasing: return "imu_time_not_increasing";
    case Code::kImuOutOfRange: return "imu_out_of_range";
    case Code::kImuGap: return "imu_gap";
    case Code::kImuRateMismatch: return "imu_rate_mismatch";
    case Code::kImuTimestampUnits: return "imu_timestamp_units";
    case Code::kAccelMagnitude: return "accel_magnitude";
    case Code::kAccelUnits: return "accel_units";
    case Code::kGyroUnits: return "gyro_units";
    case Code::kGyroVisionMismatch: return "gyro_vision_mismatch";
    case Code::kCameraTimeNotIncreasing: return "camera_time_not_increasing";
    case Code::kCameraGap: return "camera_gap";
    case Code::kCameraRateMismatch: return "camera_rate_mismatch";
    case Code::kCameraTimestampUnits: return "camera_timestamp_units";
    case Code::kImuStartsAfterCamera: return "imu_starts_after_camera";
    case Code::kImuEndsBeforeCamera: return "imu_ends_before_camera";
    case Code::kClockDomain: return "clock_domain";
    case Code::kRowsDropped: return "rows_dropped";
    case Code::kImageBuffer: return "image_buffer";
    case Code::kImageSizeMismatch: return "image_size_mismatch";
    case Code::kImageTooSmall: return "image_too_small";
    case Code::kCameraFrozen: return "camera_frozen";
    case Code::kImageBlack: return "image_black";
    case Code::kImageSaturated: return "image_saturated";
    case Code::kCalibNonFinite: return "calib_non_finite";
    case Code::kCalibImageTooSmall: return "calib_image_too_small";
    case Code::kCalibFocal: return "calib_focal";
    case Code::kCalibAspect: return "calib_aspect";
    case Code::kCalibPrincipalPoint: return "calib_principal_point";
    case Code::kCalibPrincipalOffCentre: return "calib_principal_off_centre";
    case Code::kCalibDistortion: return "calib_distortion";
    case Code::kCalibRotation: return "calib_rotation";
    case Code::kCalibLeverArm: return "calib_lever_arm";
    case Code::kCalibImuBodyTransform: return "calib_imu_body_transform";
    case Code::kHealthDegraded: return "health_degraded";
    case Code::kHealthLost: return "health_lost";
    case Code::kImuBufferOverflow: return "imu_buffer_overflow";
    case Code::kCount: break;
  }
  return "unknown";
}

const char* to_string(Severity s) { return s == Severity::kRefusal ? "refusal" : "warning"; }

}  // namespace plv::health
