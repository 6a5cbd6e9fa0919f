#pragma once
// Optional real-time setup of the calling thread / process. Every step is optional, independent and
// reported: Applied, Refused (no privilege: not root, no capability, rlimit too low), Failed (any
// other error, e.g. the CPU does not exist), or Skipped (not requested). A refused or failed step never
// stops the program: it keeps running with normal scheduling, and the report says what is missing.
//
// Steps, in order:
//   1. mlockall(MCL_CURRENT | MCL_FUTURE)          - process-wide; needs CAP_IPC_LOCK or RLIMIT_MEMLOCK
//   2. heap prefault: mallopt(no trim, no mmap), then allocate, touch and free prefault_heap_bytes, so
//      later malloc()s reuse resident (and, after 1., locked) pages
//   3. CPU affinity of the calling thread           - pthread_setaffinity_np
//   4. SCHED_FIFO priority of the calling thread    - needs CAP_SYS_NICE or RLIMIT_RTPRIO >= priority
//   5. stack prefault: touch prefault_stack_bytes of the calling thread's stack below the current frame
// Call it at the start of the thread that must be real-time (steps 3-5 are per thread).
#include <cstddef>
#include <cstdio>

namespace plv::platform {

struct RtConfig {
  bool lock_memory = false;              ///< mlockall(MCL_CURRENT | MCL_FUTURE)
  std::size_t prefault_heap_bytes = 0;   ///< 0: skip
  int cpu = -1;                          ///< pin the calling thread to this CPU; -1: skip
  int fifo_priority = 0;                 ///< SCHED_FIFO priority 1..99 for the calling thread; 0: skip
  std::size_t prefault_stack_bytes = 0;  ///< 0: skip
};

enum class StepStatus { kSkipped, kApplied, kRefused, kFailed };
const char* to_string(StepStatus s) noexcept;

struct StepReport {
  StepStatus status = StepStatus::kSkipped;
  int error = 0;          ///< errno of the refusing / failing call, 0 otherwise
  char detail[160] = {};  ///< human-readable: what was done, or why not and what would allow it
};

struct RtReport {
  StepReport lock_memory;
  StepReport prefault_heap;
  StepReport affinity;
  StepReport priority;
  StepReport prefault_stack;

  /// true if no requested step was refused or failed.
  bool all_applied() const noexcept;
  /// One line per step: "  mlockall        applied   locked current and future pages".
  void print(std::FILE* out) const;
};

/// Applies the requested steps to the calling thread / process; never throws, never aborts.
RtReport apply_rt_setup(const RtConfig& config) noexcept;

}  // namespace plv::platform
