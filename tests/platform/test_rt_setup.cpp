// Real-time setup: every requested step is reported, a report of "applied" is checked against the
// thread's actual state, refusal without privileges is reported as such (in a child process that
// drops root and its rlimits) and the program keeps running. Works with or without privileges.
#include "plv/platform/rt_setup.hpp"

#include <grp.h>
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <string>
#include <thread>

#include "plv/platform/fixed_rate_loop.hpp"

namespace {
using namespace plv::platform;

bool sanitized() {
#if defined(PLV_SANITIZE_ADDRESS) || defined(PLV_SANITIZE_THREAD)
  return true;
#else
  return false;
#endif
}
bool emulated() {
#if defined(PLV_UNDER_EMULATOR)
  return true;
#else
  return false;
#endif
}

void expect_reported(const StepReport& r, const char* step) {
  EXPECT_NE(r.status, StepStatus::kSkipped) << step << " was requested";
  EXPECT_GT(std::strlen(r.detail), 0u) << step;
  if (r.status == StepStatus::kRefused || r.status == StepStatus::kFailed) {
    EXPECT_NE(r.error, 0) << step;
  }
}

TEST(RtSetup, NothingRequestedMeansEverythingSkipped) {
  const RtReport r = apply_rt_setup(RtConfig{});
  EXPECT_TRUE(r.all_applied());
  for (const StepReport* s : {&r.lock_memory, &r.prefault_heap, &r.affinity, &r.priority, &r.prefault_stack})
    EXPECT_EQ(s->status, StepStatus::kSkipped);
}

// Run on a separate thread so the test process's main thread keeps its normal scheduling.
TEST(RtSetup, AppliedStepsMatchTheThreadState) {
  RtReport r;
  int policy = -1, prio = -1;
  bool pinned_to_0 = false;
  std::thread t([&] {
    RtConfig c;
    c.fifo_priority = 10;
    c.cpu = 0;
    c.prefault_stack_bytes = 256 * 1024;
    c.prefault_heap_bytes = 1024 * 1024;
    r = apply_rt_setup(c);
    sched_param sp{};
    pthread_getschedparam(pthread_self(), &policy, &sp);
    prio = sp.sched_priority;
    cpu_set_t set;
    CPU_ZERO(&set);
    if (pthread_getaffinity_np(pthread_self(), sizeof set, &set) == 0)
      pinned_to_0 = CPU_COUNT(&set) == 1 && CPU_ISSET(0, &set);
  });
  t.join();
  expect_reported(r.priority, "priority");
  expect_reported(r.affinity, "affinity");
  expect_reported(r.prefault_stack, "stack");
  expect_reported(r.prefault_heap, "heap");
  EXPECT_EQ(r.lock_memory.status, StepStatus::kSkipped);
  if (r.priority.status == StepStatus::kApplied) {
    EXPECT_EQ(policy, SCHED_FIFO);
    EXPECT_EQ(prio, 10);
  } else {
    EXPECT_EQ(r.priority.status, StepStatus::kRefused) << r.priority.detail;
    EXPECT_NE(policy, SCHED_FIFO);
  }
  if (r.affinity.status == StepStatus::kApplied) {
    EXPECT_TRUE(pinned_to_0);
  }
  EXPECT_EQ(r.prefault_stack.status, StepStatus::kApplied) << r.prefault_stack.detail;
  if (!sanitized()) {
    EXPECT_EQ(r.prefault_heap.status, StepStatus::kApplied) << r.prefault_heap.detail;
  }
  std::printf("as uid %d:\n", static_cast<int>(geteuid()));
  r.print(stdout);
}

TEST(RtSetup, InvalidRequestsFailWithAReason) {
  RtReport r;
  std::thread t([&] {
    RtConfig c;
    c.cpu = 4000;
    c.fifo_priority = 200;
    c.prefault_stack_bytes = std::size_t{1} << 34;  // 16 GiB: more than any thread stack
    r = apply_rt_setup(c);
  });
  t.join();
  EXPECT_EQ(r.affinity.status, StepStatus::kFailed);
  EXPECT_EQ(r.priority.status, StepStatus::kFailed);
  EXPECT_EQ(r.prefault_stack.status, StepStatus::kFailed);
  EXPECT_FALSE(r.all_applied());
  EXPECT_NE(std::string(r.priority.detail).find("outside"), std::string::npos) << r.priority.detail;
  EXPECT_NE(std::string(r.prefault_stack.detail).find("stack"), std::string::npos) << r.prefault_stack.detail;
}

// Exit codes of the child below.
constexpr int kChildCannotDrop = 77;
constexpr int kBitSchedRefused = 1, kBitMlockRefused = 2, kBitLoopRan = 4, kBitNotFifo = 8;

TEST(RtSetup, RefusalWithoutPrivilegeIsReportedAndTheProgramContinues) {
  std::fflush(nullptr);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // Child: become an unprivileged user with no real-time or memlock allowance.
    if (geteuid() == 0) {
      if (setgroups(0, nullptr) != 0 || setgid(65534) != 0 || setuid(65534) != 0) _exit(kChildCannotDrop);
    }
    const rlimit zero{0, 0};
    if (setrlimit(RLIMIT_RTPRIO, &zero) != 0 || setrlimit(RLIMIT_MEMLOCK, &zero) != 0) _exit(kChildCannotDrop);
    RtConfig c;
    c.fifo_priority = 10;
    c.lock_memory = true;
    const RtReport r = apply_rt_setup(c);
    int code = 0;
    if (r.priority.status == StepStatus::kRefused && r.priority.error == EPERM &&
        std::strstr(r.priority.detail, "CAP_SYS_NICE") != nullptr)
      code |= kBitSchedRefused;
    if (r.lock_memory.status == StepStatus::kRefused && std::strstr(r.lock_memory.detail, "CAP_IPC_LOCK") != nullptr)
      code |= kBitMlockRefused;
    if (sanitized() && r.lock_memory.status == StepStatus::kFailed &&
        std::strstr(r.lock_memory.detail, "sanitizer") != nullptr)
      code |= kBitMlockRefused;  // not attempted, and said so
    int policy = -1;
    sched_param sp{};
    pthread_getschedparam(pthread_self(), &policy, &sp);
    if (policy != SCHED_FIFO) code |= kBitNotFifo;
    // ...and the program still runs: a short fixed-rate loop on normal scheduling.
    LoopConfig lc;
    lc.rate_hz = 1000.0;
    FixedRateLoop loop(lc);
    const std::atomic<bool> stop{false};
    loop.run([](const Tick&) {}, stop, 3);
    if (loop.stats().ticks == 3) code |= kBitLoopRan;
    _exit(code);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  const int code = WEXITSTATUS(status);
  if (code == kChildCannotDrop) GTEST_SKIP() << "cannot drop privileges here";
  EXPECT_TRUE(code & kBitSchedRefused) << "SCHED_FIFO must be reported as refused";
  EXPECT_TRUE(code & kBitMlockRefused) << "mlockall must be reported as refused";
  EXPECT_TRUE(code & kBitNotFifo) << "a refused step must leave the thread unchanged";
  EXPECT_TRUE(code & kBitLoopRan) << "the program must keep running after refusals";
}

long vm_locked_kib() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmLck:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

// mlockall on the real process (in a child, so the test process is not locked). Sanitizers reserve
// terabytes of shadow memory and qemu-user a large code buffer, which mlockall would try to lock.
TEST(RtSetup, LockMemoryWhenAllowedLocksPages) {
  if (sanitized() || emulated()) GTEST_SKIP() << "mlockall of a sanitizer's / emulator's address space";
  std::fflush(nullptr);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    RtConfig c;
    c.lock_memory = true;
    c.prefault_heap_bytes = 4 << 20;
    const RtReport r = apply_rt_setup(c);
    if (r.lock_memory.status == StepStatus::kApplied) _exit(vm_locked_kib() > 0 ? 0 : 1);
    if (r.lock_memory.status == StepStatus::kRefused && r.lock_memory.detail[0] != '\0') _exit(2);
    _exit(3);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  const int code = WEXITSTATUS(status);
  EXPECT_NE(code, 1) << "reported applied but /proc/self/status shows no locked memory";
  EXPECT_NE(code, 3) << "neither applied nor refused with a reason";
  if (code == 2) std::printf("mlockall refused here (no privilege)\n");
}

TEST(RtSetup, ReportPrintsEveryStep) {
  RtConfig c;
  c.prefault_stack_bytes = 64 * 1024;
  RtReport r;
  std::thread t([&] { r = apply_rt_setup(c); });
  t.join();
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  r.print(f);
  std::rewind(f);
  char buf[2048] = {};
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  const std::string s(buf, n);
  for (const char* name : {"mlockall", "heap prefault", "cpu affinity", "SCHED_FIFO", "stack prefault"})
    EXPECT_NE(s.find(name), std::string::npos) << name;
  EXPECT_NE(s.find("not requested"), std::string::npos);
  EXPECT_NE(s.find("applied"), std::string::npos);
}

}  // namespace
