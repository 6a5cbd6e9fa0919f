#pragma once
// The real-time setup plv_latency and plv_live share (docs/platform.md, "RT setup"): the process-wide
// part (memory locked, heap prefaulted) and the threads' priorities and CPUs of the threaded pipeline.
#include <cstdio>

#include "plv/platform/pipeline.hpp"
#include "plv/platform/rt_setup.hpp"

namespace plv::app {

/// Heap prefaulted by the process setup (the value plv_latency and plv_live have used since the RT setup
/// was added; the engine's records and the pipeline's pools are allocated after it, from that heap).
inline constexpr std::size_t kPrefaultHeapBytes = 64u << 20;

/// --rt, process-wide, before anything else is allocated (so everything touched later is locked):
/// mlockall and a kPrefaultHeapBytes heap prefault. Prints what was granted or refused to out; the run
/// goes on either way.
void apply_process_rt_setup(std::FILE* out);

/// The threads' policy: rt: SCHED_FIFO IMU 80, estimator 75, camera 70, front end 60 (the jitter thread
/// 75); pin: IMU + estimator (+ jitter) on CPU 1, camera + front end on CPU 0.
void apply_thread_policy(bool rt, bool pin, plv::platform::PipelineConfig* cfg, plv::platform::RtConfig* jitter);

}  // namespace plv::app
