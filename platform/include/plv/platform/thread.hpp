#pragma once
// Threads created with their real-time attributes (docs/platform.md): stack size, SCHED_FIFO priority
// and CPU affinity are set at creation through pthread attributes (PTHREAD_EXPLICIT_SCHED), so the
// thread never runs a single instruction with the wrong policy or on a too-small default stack.
//
// Refusal is reported, never fatal: if creation with the requested scheduling is refused (not root, no
// CAP_SYS_NICE, RLIMIT_RTPRIO too low), the thread is created again with normal scheduling and the
// report says so (the same StepReport as apply_rt_setup). A thread name (<= 15 characters, Linux's
// limit) is set for top/perf/gdb. The body runs once; join() waits for it. No allocation.
#include <pthread.h>

#include <atomic>
#include <cstddef>
#include <cstdio>

#include "plv/platform/rt_setup.hpp"
#include "plv/platform/wakeup.hpp"

namespace plv::platform {

struct ThreadConfig {
  const char* name = "plv";     ///< truncated to 15 characters
  std::size_t stack_bytes = 0;  ///< 0: the system default; otherwise >= PTHREAD_STACK_MIN, page-rounded
  int fifo_priority = 0;        ///< SCHED_FIFO 1..99; 0: normal scheduling (SCHED_OTHER)
  int cpu = -1;                 ///< pin to this CPU; -1: any
};

struct ThreadReport {
  StepReport stack;     ///< applied: the size the new thread really has (pthread_getattr_np)
  StepReport priority;  ///< applied / refused (then created with SCHED_OTHER) / failed
  StepReport affinity;  ///< applied / failed (e.g. no such CPU; then created unpinned)
  StepReport name;
  bool started = false;  ///< false only if even the fallback creation failed (see `stack`)
  void print(std::FILE* out) const;
};

class RtThread {
 public:
  using Body = void (*)(void* arg);

  RtThread() = default;
  RtThread(const RtThread&) = delete;
  RtThread& operator=(const RtThread&) = delete;
  ~RtThread();  ///< joins a thread that is still running

  /// Starts body(arg) on a new thread with cfg; returns what was applied. At most one start per object.
  ThreadReport start(const ThreadConfig& cfg, Body body, void* arg) noexcept;
  /// Same, for a callable f() the caller keeps alive until join().
  template <typename F>
  ThreadReport start(const ThreadConfig& cfg, F& f) noexcept {
    return start(
        cfg, [](void* p) { (*static_cast<F*>(p))(); }, &f);
  }
  /// Waits for the body to return; no-op if not started or already joined.
  void join() noexcept;
  bool joinable() const noexcept { return running_; }

 private:
  static void* trampoline(void* self);

  pthread_t tid_{};
  Body body_ = nullptr;
  void* arg_ = nullptr;
  bool running_ = false;
  char name_[16] = {};
  // Written by the new thread before ready_ is released, read by start() after acquiring it.
  std::atomic<bool> ready_{false};
  Wakeup ready_wake_;
  int name_rc_ = 0;
  std::size_t stack_got_ = 0;
  int policy_got_ = 0;
  int priority_got_ = 0;
};

}  // namespace plv::platform
