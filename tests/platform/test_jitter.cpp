// Jitter measurement and the clock: coarse sanity only (counts, ordering of percentiles, no negative
// latency). The figures themselves are measured by apps/platform_check and reported in docs/platform.md.
#include "plv/platform/jitter.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "plv/platform/clock.hpp"

namespace {
using namespace plv::platform;

TEST(Clock, IsMonotonicNanoseconds) {
  const plv::TimeNs a = Clock::now();
  const plv::TimeNs b = now_ns();
  EXPECT_GE(b, a);
  EXPECT_GT(a, 0);
  static_assert(Clock::kId == CLOCK_MONOTONIC);
}

TEST(Clock, TimespecRoundTrip) {
  for (plv::TimeNs t : {plv::TimeNs{0}, plv::TimeNs{1}, plv::TimeNs{999'999'999}, plv::TimeNs{1'000'000'000},
                        plv::TimeNs{123'456'789'012}, plv::TimeNs{-1}, plv::TimeNs{-1'500'000'000}}) {
    const timespec ts = to_timespec(t);
    EXPECT_GE(ts.tv_nsec, 0);
    EXPECT_LT(ts.tv_nsec, 1'000'000'000);
    EXPECT_EQ(to_ns(ts), t);
  }
}

TEST(Jitter, MeasuresEveryLoopWithoutRealTimeSetup) {
  auto r = std::make_unique<JitterResult>();
  JitterConfig c;
  c.loops = 200;  // 0.2 s
  measure_jitter(c, *r);
  const LatencySummary s = r->wake_latency.summary();
  EXPECT_EQ(s.count, 200u);
  EXPECT_EQ(r->loop.ticks, 200u);
  EXPECT_GE(s.min, 0);
  EXPECT_LE(s.min, s.p50);
  EXPECT_LE(s.p50, s.p99);
  EXPECT_LE(s.p99, s.p999);
  EXPECT_LE(s.p999, s.max);
  EXPECT_LE(r->loop.overruns, r->loop.ticks);
  EXPECT_TRUE(r->rt.all_applied());  // nothing was requested
  EXPECT_EQ(r->rt.priority.status, StepStatus::kSkipped);
}

TEST(Jitter, RunsWhetherOrNotRealTimePriorityIsGranted) {
  auto r = std::make_unique<JitterResult>();
  JitterConfig c;
  c.loops = 100;
  c.interval_ns = 500'000;
  c.rt.fifo_priority = 10;
  measure_jitter(c, *r);
  EXPECT_EQ(r->wake_latency.count(), 100u);
  const StepStatus st = r->rt.priority.status;
  EXPECT_TRUE(st == StepStatus::kApplied || st == StepStatus::kRefused) << r->rt.priority.detail;
}

}  // namespace
