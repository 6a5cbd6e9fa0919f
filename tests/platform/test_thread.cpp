// RtThread: the body runs on a thread with the requested stack size, name and (where permitted)
// SCHED_FIFO priority and affinity; invalid requests are reported and the thread still runs.
#include "plv/platform/thread.hpp"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

namespace {
using plv::platform::RtThread;
using plv::platform::StepStatus;
using plv::platform::ThreadConfig;

struct Seen {
  std::atomic<int> runs{0};
  std::size_t stack = 0;
  int policy = -1;
  int priority = -1;
  int cpu = -1;
  char name[16] = {};
  void operator()() {
    pthread_attr_t a;
    if (pthread_getattr_np(pthread_self(), &a) == 0) {
      pthread_attr_getstacksize(&a, &stack);
      pthread_attr_destroy(&a);
    }
    sched_param sp{};
    pthread_getschedparam(pthread_self(), &policy, &sp);
    priority = sp.sched_priority;
    cpu = sched_getcpu();
    pthread_getname_np(pthread_self(), name, sizeof name);
    ++runs;
  }
};

TEST(RtThread, StackSizeAndNameAreApplied) {
  Seen seen;
  RtThread t;
  const auto rep = t.start(ThreadConfig{"plv-test-stack-long-name", 256 * 1024, 0, -1}, seen);
  ASSERT_TRUE(rep.started);
  t.join();
  EXPECT_EQ(seen.runs.load(), 1);
  EXPECT_EQ(rep.stack.status, StepStatus::kApplied) << rep.stack.detail;
  EXPECT_GE(seen.stack, 256u * 1024u);
  EXPECT_LT(seen.stack, 512u * 1024u);
  EXPECT_STREQ(seen.name, "plv-test-stack-");  // 15 characters: Linux's limit
  EXPECT_EQ(seen.policy, SCHED_OTHER);
  EXPECT_EQ(rep.priority.status, StepStatus::kSkipped);
}

TEST(RtThread, FifoPriorityAppliedOrRefusedButAlwaysRuns) {
  Seen seen;
  RtThread t;
  const auto rep = t.start(ThreadConfig{"plv-fifo", 0, 10, -1}, seen);
  ASSERT_TRUE(rep.started);
  t.join();
  EXPECT_EQ(seen.runs.load(), 1);
  if (rep.priority.status == StepStatus::kApplied) {
    EXPECT_EQ(seen.policy, SCHED_FIFO);
    EXPECT_EQ(seen.priority, 10);
  } else {
    // Not permitted here (no root / capability, or a sanitizer runtime): reported, normal scheduling.
    EXPECT_EQ(rep.priority.status, StepStatus::kRefused) << rep.priority.detail;
    EXPECT_EQ(seen.policy, SCHED_OTHER);
    EXPECT_NE(std::strstr(rep.priority.detail, "normal scheduling"), nullptr);
  }
}

TEST(RtThread, InvalidPriorityIsReportedAndThreadRuns) {
  Seen seen;
  RtThread t;
  const auto rep = t.start(ThreadConfig{"plv-badprio", 0, 1000, -1}, seen);
  ASSERT_TRUE(rep.started);
  t.join();
  EXPECT_EQ(seen.runs.load(), 1);
  EXPECT_EQ(rep.priority.status, StepStatus::kFailed);
  EXPECT_NE(std::strstr(rep.priority.detail, "outside"), nullptr) << rep.priority.detail;
  EXPECT_EQ(seen.policy, SCHED_OTHER);
}

TEST(RtThread, AffinityPinsOrReportsMissingCpu) {
  {
    Seen seen;
    RtThread t;
    const auto rep = t.start(ThreadConfig{"plv-pin0", 0, 0, 0}, seen);
    ASSERT_TRUE(rep.started);
    t.join();
    EXPECT_EQ(rep.affinity.status, StepStatus::kApplied) << rep.affinity.detail;
    EXPECT_EQ(seen.cpu, 0);
  }
  {
    Seen seen;
    RtThread t;
    const auto rep = t.start(ThreadConfig{"plv-pin-none", 0, 0, 4096}, seen);
    ASSERT_TRUE(rep.started);
    t.join();
    EXPECT_EQ(seen.runs.load(), 1);
    EXPECT_EQ(rep.affinity.status, StepStatus::kFailed);
    EXPECT_NE(std::strstr(rep.affinity.detail, "does not exist"), nullptr) << rep.affinity.detail;
  }
}

TEST(RtThread, SecondStartIsRejected) {
  Seen seen;
  RtThread t;
  ASSERT_TRUE(t.start(ThreadConfig{}, seen).started);
  const auto again = t.start(ThreadConfig{}, seen);
  EXPECT_FALSE(again.started);
  EXPECT_EQ(again.stack.status, StepStatus::kFailed);
  t.join();
  EXPECT_EQ(seen.runs.load(), 1);
}

TEST(RtThread, DestructorJoins) {
  Seen seen;
  {
    RtThread t;
    ASSERT_TRUE(t.start(ThreadConfig{}, seen).started);
  }
  EXPECT_EQ(seen.runs.load(), 1);
}
}  // namespace
