#pragma once
// The project's one clock for timestamps: int64 nanoseconds of CLOCK_MONOTONIC ("plv time" on the
// robot, docs/conventions.md). Everything in platform/ that reads or sleeps on time uses this clock.
#include <time.h>

#include "plv/time.hpp"  // TimeNs, kNsPerUs / kNsPerMs / kNsPerS

namespace plv::platform {

constexpr TimeNs to_ns(const timespec& ts) noexcept {
  return static_cast<TimeNs>(ts.tv_sec) * kNsPerS + static_cast<TimeNs>(ts.tv_nsec);
}

constexpr timespec to_timespec(TimeNs t) noexcept {
  timespec ts{};
  TimeNs sec = t / kNsPerS;
  TimeNs nsec = t % kNsPerS;
  if (nsec < 0) {  // keep tv_nsec in [0, 1e9) for negative times
    nsec += kNsPerS;
    --sec;
  }
  ts.tv_sec = static_cast<time_t>(sec);
  ts.tv_nsec = static_cast<long>(nsec);
  return ts;
}

/// The named clock: CLOCK_MONOTONIC in int64 ns. Never jumps (unaffected by settimeofday / NTP steps),
/// and is the clock clock_nanosleep(TIMER_ABSTIME) sleeps on in FixedRateLoop and the jitter test.
struct Clock {
  static constexpr clockid_t kId = CLOCK_MONOTONIC;
  static TimeNs now() noexcept {
    timespec ts{};
    clock_gettime(kId, &ts);
    return to_ns(ts);
  }
};

inline TimeNs now_ns() noexcept { return Clock::now(); }

}  // namespace plv::platform
