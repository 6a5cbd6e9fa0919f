#include "plv/platform/thread.hpp"

#include "step_report.hpp"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdarg>
#include <cstring>

namespace plv::platform {

namespace {

using detail::set_step;

std::size_t page_round(std::size_t n) {
  const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  return (n + page - 1) / page * page;
}

// Attributes for one creation attempt; `fifo` and `pin` say which optional parts to include.
bool make_attr(const ThreadConfig& cfg, bool fifo, bool pin, pthread_attr_t* attr, ThreadReport* rep) {
  if (pthread_attr_init(attr) != 0) return false;
  if (cfg.stack_bytes > 0) {
    const std::size_t bytes = page_round(std::max<std::size_t>(cfg.stack_bytes, PTHREAD_STACK_MIN));
    const int rc = pthread_attr_setstacksize(attr, bytes);
    if (rc != 0) {
      rep->stack.error = rc;
      set_step(rep->stack, StepStatus::kFailed, "pthread_attr_setstacksize(%zu): %s; default stack", bytes,
               std::strerror(rc));
    }
  }
  if (fifo) {
    sched_param sp{};
    sp.sched_priority = cfg.fifo_priority;
    pthread_attr_setinheritsched(attr, PTHREAD_EXPLICIT_SCHED);
    pthread_attr_setschedpolicy(attr, SCHED_FIFO);
    pthread_attr_setschedparam(attr, &sp);
  }
  if (pin) {
    cpu_set_t set_of_one;
    CPU_ZERO(&set_of_one);
    CPU_SET(static_cast<std::size_t>(cfg.cpu), &set_of_one);
    pthread_attr_setaffinity_np(attr, sizeof set_of_one, &set_of_one);
  }
  return true;
}

}  // namespace

void ThreadReport::print(std::FILE* out) const {
  const struct {
    const char* what;
    const StepReport* r;
  } rows[] = {{"stack", &stack}, {"priority", &priority}, {"affinity", &affinity}, {"name", &name}};
  for (const auto& row : rows) {
    std::fprintf(out, "  %-15s %-8s %s\n", row.what, to_string(row.r->status), row.r->detail);
  }
}

RtThread::~RtThread() { join(); }

void* RtThread::trampoline(void* self) {
  auto* t = static_cast<RtThread*>(self);
  // Name and query itself before the body runs, so the report is exact and the body already sees its
  // final name; then let start() return.
  t->name_rc_ = pthread_setname_np(pthread_self(), t->name_);
  pthread_attr_t actual;
  if (pthread_getattr_np(pthread_self(), &actual) == 0) {
    pthread_attr_getstacksize(&actual, &t->stack_got_);
    pthread_attr_destroy(&actual);
  }
  sched_param sp{};
  pthread_getschedparam(pthread_self(), &t->policy_got_, &sp);
  t->priority_got_ = sp.sched_priority;
  t->ready_.store(true, std::memory_order_release);
  t->ready_wake_.notify();
  t->body_(t->arg_);
  return nullptr;
}

void RtThread::join() noexcept {
  if (!running_) return;
  pthread_join(tid_, nullptr);
  running_ = false;
}

ThreadReport RtThread::start(const ThreadConfig& cfg, Body body, void* arg) noexcept {
  ThreadReport rep;
  if (running_ || body == nullptr) {
    set_step(rep.stack, StepStatus::kFailed, running_ ? "thread already started" : "no body given");
    return rep;
  }
  bool fifo = cfg.fifo_priority != 0;
  if (fifo && (cfg.fifo_priority < sched_get_priority_min(SCHED_FIFO) ||
               cfg.fifo_priority > sched_get_priority_max(SCHED_FIFO))) {
    rep.priority.error = EINVAL;
    set_step(rep.priority, StepStatus::kFailed, "SCHED_FIFO priority %d outside [%d, %d]; normal scheduling",
             cfg.fifo_priority, sched_get_priority_min(SCHED_FIFO), sched_get_priority_max(SCHED_FIFO));
    fifo = false;
  }
  bool pin = cfg.cpu >= 0;
  const long cpus = sysconf(_SC_NPROCESSORS_CONF);
  if (pin && (cfg.cpu >= CPU_SETSIZE || cfg.cpu >= cpus)) {
    rep.affinity.error = EINVAL;
    set_step(rep.affinity, StepStatus::kFailed, "CPU %d does not exist (%ld configured); not pinned", cfg.cpu, cpus);
    pin = false;
  }

  body_ = body;
  arg_ = arg;
  std::strncpy(name_, cfg.name != nullptr ? cfg.name : "plv", sizeof name_ - 1);
  ready_.store(false, std::memory_order_relaxed);
  int rc = 0;
  for (;;) {  // at most three attempts: as requested, without FIFO (refused), without pinning
    pthread_attr_t attr;
    if (!make_attr(cfg, fifo, pin, &attr, &rep)) {
      rc = ENOMEM;
      break;
    }
    rc = pthread_create(&tid_, &attr, &RtThread::trampoline, this);
    pthread_attr_destroy(&attr);
    if (rc == 0) break;
    if (fifo && (rc == EPERM || rc == EACCES)) {
      rep.priority.error = rc;
      set_step(rep.priority, StepStatus::kRefused,
               "SCHED_FIFO %d: %s (needs root, CAP_SYS_NICE or RLIMIT_RTPRIO >= %d); normal scheduling",
               cfg.fifo_priority, std::strerror(rc), cfg.fifo_priority);
      fifo = false;
      continue;
    }
    if (pin && rc == EINVAL) {
      rep.affinity.error = rc;
      set_step(rep.affinity, StepStatus::kFailed, "CPU %d: %s; not pinned", cfg.cpu, std::strerror(rc));
      pin = false;
      continue;
    }
    break;
  }
  if (rc != 0) {
    rep.stack.error = rc;
    set_step(rep.stack, StepStatus::kFailed, "pthread_create: %s", std::strerror(rc));
    return rep;
  }
  running_ = true;
  rep.started = true;

  // Sleep (not spin: a higher-priority caller on the same CPU would starve the new thread) until the
  // thread has run its first few instructions.
  for (;;) {
    const std::uint32_t ticket = ready_wake_.ticket();
    if (ready_.load(std::memory_order_acquire)) break;
    ready_wake_.wait(ticket, kNsPerMs);
  }

  // Report what the thread really got.
  if (cfg.stack_bytes > 0 && rep.stack.status != StepStatus::kFailed) {
    set_step(rep.stack, stack_got_ >= cfg.stack_bytes ? StepStatus::kApplied : StepStatus::kFailed, "%zu bytes",
             stack_got_);
  }
  if (fifo) {
    if (policy_got_ == SCHED_FIFO && priority_got_ == cfg.fifo_priority) {
      set_step(rep.priority, StepStatus::kApplied, "SCHED_FIFO %d", cfg.fifo_priority);
    } else {
      set_step(rep.priority, StepStatus::kFailed, "asked SCHED_FIFO %d, thread has policy %d priority %d",
               cfg.fifo_priority, policy_got_, priority_got_);
    }
  }
  if (pin) set_step(rep.affinity, StepStatus::kApplied, "CPU %d", cfg.cpu);
  if (name_rc_ == 0) {
    set_step(rep.name, StepStatus::kApplied, "%s", name_);
  } else {
    rep.name.error = name_rc_;
    set_step(rep.name, StepStatus::kFailed, "pthread_setname_np: %s", std::strerror(name_rc_));
  }
  return rep;
}

}  // namespace plv::platform
