#pragma once
// The project's one timestamp type and its unit conversions (docs/conventions.md, "Time"). Standard
// library only: the estimator (Eigen) and the platform (POSIX) both include it.
#include <cstdint>

namespace plv {

/// Timestamps are int64 nanoseconds of the sensor clock "plv time": on the robot the host
/// CLOCK_MONOTONIC (plv/platform/clock.hpp); in replay and simulation the dataset's own time base.
using TimeNs = std::int64_t;

/// Integer durations.
inline constexpr TimeNs kNsPerUs = 1'000;
inline constexpr TimeNs kNsPerMs = 1'000'000;
inline constexpr TimeNs kNsPerS = 1'000'000'000;

/// Seconds per nanosecond, 1 / kNsPerS (the nearest double to 1e-9, the same value as the literal).
inline constexpr double kNsToS = 1.0 / static_cast<double>(kNsPerS);
static_assert(kNsToS == 1e-9 && static_cast<double>(kNsPerS) == 1e9, "conversions must stay bit-identical");

/// Nanoseconds -> seconds, for numerical code (durations in seconds appear only there).
inline constexpr double ns_to_s(TimeNs t) { return static_cast<double>(t) * kNsToS; }
/// Seconds -> nanoseconds, rounded to the nearest (half away from zero).
inline constexpr TimeNs s_to_ns(double s) {
  return static_cast<TimeNs>(s * static_cast<double>(kNsPerS) + (s >= 0 ? 0.5 : -0.5));
}

}  // namespace plv
