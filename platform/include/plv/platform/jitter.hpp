#pragma once
// cyclictest-style timer wake-up jitter: a dedicated thread sleeps to absolute deadlines
// (clock_nanosleep CLOCK_MONOTONIC TIMER_ABSTIME, via FixedRateLoop) every interval and records
// wake-up time minus deadline. The thread optionally applies a real-time setup first (rt_setup.hpp);
// its report is returned so the caller can say under which scheduling the figures were taken.
#include <cstdint>

#include "plv/platform/clock.hpp"
#include "plv/platform/fixed_rate_loop.hpp"
#include "plv/platform/histogram.hpp"
#include "plv/platform/rt_setup.hpp"

namespace plv::platform {

struct JitterConfig {
  TimeNs interval_ns = 1'000'000;  ///< 1 ms, cyclictest's default (>= 1 us)
  std::uint64_t loops = 1000;
  RtConfig rt{};  ///< applied inside the measuring thread
};

struct JitterResult {
  LatencyHistogram wake_latency;  ///< wake-up minus deadline, ns
  LoopStats loop;                 ///< overruns: wake-ups later than the following deadline
  RtReport rt;
};

/// Runs the measurement on a new thread and waits for it (loops * interval of wall time). out is
/// reset first; it is large (histogram), so pass a static or heap-allocated result.
void measure_jitter(const JitterConfig& config, JitterResult& out);

}  // namespace plv::platform
