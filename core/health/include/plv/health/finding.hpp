#pragma once
// One finding of the health checks (docs/health.md): what went wrong, how bad, where, how often.
// Plain fixed-size data: recording one never allocates.
#include <cstdint>

#include "plv/estimator/types.hpp"

namespace plv::health {

/// A refusal means the run's output cannot be trusted (the caller stops or marks the run not ok); a
/// warning is counted and reported, and the run goes on.
enum class Severity : std::uint8_t { kWarning, kRefusal };

/// What was found. Stable names (to_string) are used in console and JSON output.
enum class Code : std::uint8_t {
  // Streams (stream_checks.hpp, imu_monitor.hpp, camera_stamp_monitor.hpp, coverage.hpp)
  kImuEmpty,              ///< no IMU sample at all
  kCameraEmpty,           ///< no camera frame at all
  kImuNonFinite,          ///< NaN / inf in a sample
  kImuTimeNotIncreasing,  ///< a stamp not after the previous one
  kImuOutOfRange,         ///< a component beyond the sensor's full scale
  kImuGap,                ///< consecutive samples further apart than k nominal periods
  kImuRateMismatch,       ///< measured IMU rate differs from the declared rate_hz
  kImuTimestampUnits,     ///< IMU period implausible: stamps not in ns
  kAccelMagnitude,        ///< mean |accel| over a window away from g (but physically possible)
  kAccelUnits,            ///< mean |accel| over a window impossible for a real platform (g instead of m/s^2)
  kGyroUnits,             ///< sustained gyro rate impossible for the platform (deg/s instead of rad/s)
  kGyroVisionMismatch,    ///< gyro rotation over frame intervals disagrees with the visual rotation
  kCameraTimeNotIncreasing,
  kCameraGap,             ///< missing frames
  kCameraRateMismatch,    ///< measured frame rate differs from the declared one
  kCameraTimestampUnits,  ///< frame period implausible: stamps not in ns
  kImuStartsAfterCamera,  ///< frames before the first IMU sample (they cannot be propagated)
  kImuEndsBeforeCamera,   ///< frames after the last IMU sample
  kClockDomain,           ///< IMU and camera stamps do not overlap: different clocks
  kRowsDropped,           ///< rows a file reader dropped (malformed, non-finite, out of order), per file and reason
  kImageBuffer,           ///< null data, stride < row bytes, unsupported pixel size
  kImageSizeMismatch,     ///< image size differs from the calibration's resolution
  kImageTooSmall,         ///< below the tracker's minimum
  kCameraFrozen,          ///< consecutive identical frames
  kImageBlack,            ///< nearly every pixel at the black level
  kImageSaturated,        ///< nearly every pixel saturated
  // Calibration (calibration_checks.hpp)
  kCalibNonFinite,
  kCalibImageTooSmall,
  kCalibFocal,               ///< focal length implausible for the resolution
  kCalibAspect,              ///< fx / fy far from 1
  kCalibPrincipalPoint,      ///< principal point outside the image
  kCalibPrincipalOffCentre,  ///< principal point far from the image centre
  kCalibDistortion,          ///< distortion not monotonic over the image / coefficients out of bounds
  kCalibRotation,            ///< R_I_C not a rotation
  kCalibLeverArm,            ///< |p_C_in_I| beyond the bound
  kCalibImuBodyTransform,    ///< the IMU's T_BS is not identity
  // Health (health_monitor.hpp): a run entering degraded / lost, by reason
  kHealthDegraded,
  kHealthLost,
  // Engine (core/vio engine_health.hpp)
  kImuBufferOverflow,  ///< an engine IMU buffer was full: the oldest samples were forgotten
  kCount
};

const char* to_string(Code c);
const char* to_string(Severity s);

/// "No time": a finding without a position in time (calibration, whole-file statistics).
inline constexpr TimeNs kNoTime = INT64_MIN;

struct Finding {
  static constexpr int kSourceSize = 64;
  static constexpr int kMessageSize = 320;

  Code code = Code::kCount;
  Severity severity = Severity::kWarning;
  char source[kSourceSize] = {};    ///< file or stream name ("imu0/data.csv", "live imu")
  char message[kMessageSize] = {};  ///< first occurrence: what, where, expected, found
  std::uint64_t count = 0;          ///< occurrences (deduplicated by code + source + severity)
  TimeNs first_t_ns = kNoTime;      ///< first / last occurrence with a time (kNoTime: none had one)
  TimeNs last_t_ns = kNoTime;
};

}  // namespace plv::health
