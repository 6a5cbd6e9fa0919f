#include "plv/platform/rt_setup.hpp"

#include "step_report.hpp"

#include <alloca.h>
#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstdarg>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <initializer_list>

namespace plv::platform {

const char* to_string(StepStatus s) noexcept {
  switch (s) {
    case StepStatus::kSkipped: return "skipped";
    case StepStatus::kApplied: return "applied";
    case StepStatus::kRefused: return "REFUSED";
    case StepStatus::kFailed: return "FAILED";
  }
  return "?";
}

namespace {

using detail::set_step;

bool is_permission_error(int e) { return e == EPERM || e == EACCES; }

void do_lock_memory(StepReport& r) {
#if defined(PLV_SANITIZE_ADDRESS) || defined(PLV_SANITIZE_THREAD)
  // The sanitizer runtimes intercept mlockall and return 0 without locking anything: say so instead of
  // reporting a lock that did not happen.
  r.error = ENOSYS;
  set_step(r, StepStatus::kFailed, "not attempted: sanitizer build (the runtime turns mlockall into a no-op)");
  return;
#endif
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    set_step(r, StepStatus::kApplied, "current and future pages locked in RAM");
    return;
  }
  r.error = errno;
  if (is_permission_error(r.error) || r.error == ENOMEM) {
    // ENOMEM for an unprivileged caller means the mapped size exceeds RLIMIT_MEMLOCK.
    set_step(r, StepStatus::kRefused, "mlockall: %s (needs root, CAP_IPC_LOCK or a larger RLIMIT_MEMLOCK)",
             std::strerror(r.error));
  } else {
    set_step(r, StepStatus::kFailed, "mlockall: %s", std::strerror(r.error));
  }
}

void do_prefault_heap(StepReport& r, std::size_t bytes) {
  // Keep freed memory in the heap (no trimming back to the OS) and serve large requests from it too
  // (no per-allocation mmap), so the touched pages stay resident for later allocations.
  const bool trim_off = mallopt(M_TRIM_THRESHOLD, -1) == 1;
  const bool mmap_off = mallopt(M_MMAP_MAX, 0) == 1;
  auto* p = static_cast<volatile unsigned char*>(std::malloc(bytes));
  if (p == nullptr) {
    r.error = ENOMEM;
    set_step(r, StepStatus::kFailed, "malloc(%zu) failed", bytes);
    return;
  }
  const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  for (std::size_t i = 0; i < bytes; i += page) p[i] = 0;
  std::free(const_cast<unsigned char*>(p));
#if defined(PLV_SANITIZE_ADDRESS) || defined(PLV_SANITIZE_THREAD)
  constexpr bool kOwnAllocator = true;  // the sanitizer's allocator serves malloc, not glibc's
#else
  constexpr bool kOwnAllocator = false;
#endif
  if (trim_off && mmap_off && !kOwnAllocator) {
    set_step(r, StepStatus::kApplied, "%zu KiB touched; heap trimming and mmap allocation disabled", bytes / 1024);
  } else {
    // e.g. under a sanitizer, whose allocator ignores mallopt: the pages were touched once but may be
    // returned to the OS.
    r.error = ENOTSUP;
    set_step(r, StepStatus::kFailed, "%zu KiB touched, but the allocator does not honour mallopt (sanitizer build?)",
             bytes / 1024);
  }
}

void do_affinity(StepReport& r, int cpu) {
  const long ncpu = sysconf(_SC_NPROCESSORS_CONF);
  if (cpu >= CPU_SETSIZE || (ncpu > 0 && cpu >= ncpu)) {
    r.error = EINVAL;
    set_step(r, StepStatus::kFailed, "CPU %d does not exist (%ld configured)", cpu, ncpu);
    return;
  }
  cpu_set_t set_cpus;
  CPU_ZERO(&set_cpus);
  CPU_SET(static_cast<std::size_t>(cpu), &set_cpus);
  const int e = pthread_setaffinity_np(pthread_self(), sizeof set_cpus, &set_cpus);
  r.error = e;
  if (e == 0) {
    set_step(r, StepStatus::kApplied, "thread pinned to CPU %d", cpu);
  } else if (is_permission_error(e)) {
    set_step(r, StepStatus::kRefused, "pthread_setaffinity_np: %s", std::strerror(e));
  } else {
    set_step(r, StepStatus::kFailed, "pthread_setaffinity_np(CPU %d): %s (not in this process's cpuset?)", cpu,
             std::strerror(e));
  }
}

void do_priority(StepReport& r, int prio) {
  const int lo = sched_get_priority_min(SCHED_FIFO);
  const int hi = sched_get_priority_max(SCHED_FIFO);
  if (prio < lo || prio > hi) {
    r.error = EINVAL;
    set_step(r, StepStatus::kFailed, "SCHED_FIFO priority %d outside [%d, %d]", prio, lo, hi);
    return;
  }
  sched_param sp{};
  sp.sched_priority = prio;
  const int e = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  r.error = e;
  if (e == 0) {
    set_step(r, StepStatus::kApplied, "thread runs SCHED_FIFO at priority %d", prio);
  } else if (is_permission_error(e)) {
    set_step(r, StepStatus::kRefused,
             "pthread_setschedparam(SCHED_FIFO, %d): %s (needs root, CAP_SYS_NICE or RLIMIT_RTPRIO >= %d); "
             "running with normal scheduling",
             prio, std::strerror(e), prio);
  } else {
    set_step(r, StepStatus::kFailed, "pthread_setschedparam(SCHED_FIFO, %d): %s", prio, std::strerror(e));
  }
}

// Touches `bytes` of stack below the caller's frame, one write per page, then returns (the pages stay
// mapped: the kernel never shrinks a stack). noinline so that the alloca is really below the caller.
__attribute__((noinline)) void touch_stack(std::size_t bytes, std::size_t page) {
  auto* p = static_cast<volatile unsigned char*>(alloca(bytes));
  for (std::size_t i = 0; i < bytes; i += page) p[i] = 0;
  p[bytes - 1] = 0;
}

void do_prefault_stack(StepReport& r, std::size_t bytes) {
  pthread_attr_t attr;
  std::size_t stack_size = 0;
  if (pthread_getattr_np(pthread_self(), &attr) == 0) {
    void* addr = nullptr;
    pthread_attr_getstack(&attr, &addr, &stack_size);
    pthread_attr_destroy(&attr);
  }
  // Leave room for the frames already in use and for the guard page's neighbourhood.
  constexpr std::size_t kMargin = 64 * 1024;
  if (stack_size != 0 && bytes + kMargin > stack_size) {
    r.error = EINVAL;
    set_step(r, StepStatus::kFailed, "%zu KiB requested but the thread's stack is only %zu KiB (keep %zu KiB spare)",
             bytes / 1024, stack_size / 1024, kMargin / 1024);
    return;
  }
  touch_stack(bytes, static_cast<std::size_t>(sysconf(_SC_PAGESIZE)));
  set_step(r, StepStatus::kApplied, "%zu KiB of stack touched (stack size %zu KiB)", bytes / 1024, stack_size / 1024);
}

}  // namespace

bool RtReport::all_applied() const noexcept {
  for (const StepReport* s : {&lock_memory, &prefault_heap, &affinity, &priority, &prefault_stack}) {
    if (s->status == StepStatus::kRefused || s->status == StepStatus::kFailed) return false;
  }
  return true;
}

void RtReport::print(std::FILE* out) const {
  const struct {
    const char* name;
    const StepReport* r;
  } rows[] = {{"mlockall", &lock_memory},
              {"heap prefault", &prefault_heap},
              {"cpu affinity", &affinity},
              {"SCHED_FIFO", &priority},
              {"stack prefault", &prefault_stack}};
  for (const auto& row : rows) {
    std::fprintf(out, "  %-15s %-8s %s\n", row.name, to_string(row.r->status),
                 row.r->status == StepStatus::kSkipped ? "(not requested)" : row.r->detail);
  }
}

RtReport apply_rt_setup(const RtConfig& c) noexcept {
  RtReport r;
  if (c.lock_memory) do_lock_memory(r.lock_memory);
  if (c.prefault_heap_bytes > 0) do_prefault_heap(r.prefault_heap, c.prefault_heap_bytes);
  if (c.cpu >= 0) do_affinity(r.affinity, c.cpu);
  if (c.fifo_priority != 0) do_priority(r.priority, c.fifo_priority);
  if (c.prefault_stack_bytes > 0) do_prefault_stack(r.prefault_stack, c.prefault_stack_bytes);
  return r;
}

}  // namespace plv::platform
