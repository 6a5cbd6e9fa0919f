// FixedRateLoop: the deadline grid, overrun and missed-deadline accounting and wake-latency recording,
// all with a scripted clock (deterministic, no timing assumptions); plus one coarse sanity check on the
// real clock that only uses guarantees (an absolute sleep never returns early).
#include "plv/platform/fixed_rate_loop.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <vector>

namespace {
using namespace plv::platform;
using plv::kNsPerMs;
using plv::TimeNs;

constexpr TimeNs kMs = kNsPerMs;

// Scripted time: sleep_until jumps to the deadline (plus an optional wake-up delay); the test advances
// time to model the body's duration.
class FakeTime final : public TimeSource {
 public:
  TimeNs t = 0;
  TimeNs wake_delay = 0;
  std::vector<TimeNs> sleeps;
  TimeNs now() noexcept override { return t; }
  void sleep_until(TimeNs d) noexcept override {
    sleeps.push_back(d);
    if (t < d) t = d;
    t += wake_delay;
  }
};

TEST(FixedRateLoop, DefaultRateIs200Hz) {
  FakeTime ft;
  FixedRateLoop loop(LoopConfig{}, ft);
  EXPECT_TRUE(loop.config_valid());
  EXPECT_EQ(loop.period_ns(), 5 * kMs);
}

TEST(FixedRateLoop, RateIsConfigurableAndInvalidRatesAreFlagged) {
  FakeTime ft;
  LoopConfig c;
  c.rate_hz = 1000.0;
  EXPECT_EQ(FixedRateLoop(c, ft).period_ns(), kMs);
  c.rate_hz = 30.0;
  EXPECT_EQ(FixedRateLoop(c, ft).period_ns(), 33'333'333);
  c.period_ns = 2'500'000;  // overrides rate_hz
  EXPECT_EQ(FixedRateLoop(c, ft).period_ns(), 2'500'000);
  for (double bad : {0.0, -5.0, 2e6, std::nan("")}) {
    LoopConfig b;
    b.rate_hz = bad;
    FixedRateLoop loop(b, ft);
    EXPECT_FALSE(loop.config_valid()) << bad;
    EXPECT_EQ(loop.period_ns(), 5 * kMs) << "falls back to the default rate";
  }
  LoopConfig tiny;
  tiny.period_ns = 10;  // below 1 us
  EXPECT_FALSE(FixedRateLoop(tiny, ft).config_valid());
}

TEST(FixedRateLoop, SleepsToAnAbsoluteGridIndependentOfBodyDuration) {
  FakeTime ft;
  ft.t = 1'000;
  FixedRateLoop loop(LoopConfig{}, ft);
  loop.start();
  for (int k = 0; k < 10; ++k) {
    const Tick t = loop.wait_next();
    EXPECT_EQ(t.index, static_cast<std::uint64_t>(k));
    EXPECT_EQ(t.deadline_ns, 1'000 + (k + 1) * 5 * kMs);
    EXPECT_EQ(t.wake_latency_ns(), 0);
    ft.t += (k % 4) * kMs;  // body takes 0..3 ms: the grid does not drift
    loop.end_tick();
  }
  ASSERT_EQ(ft.sleeps.size(), 10u);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(ft.sleeps[k], 1'000 + (k + 1) * 5 * kMs);
  const LoopStats s = loop.stats();
  EXPECT_EQ(s.ticks, 10u);
  EXPECT_EQ(s.overruns, 0u);
  EXPECT_EQ(s.missed_deadlines, 0u);
  EXPECT_EQ(s.max_tick_ns, 3 * kMs);
}

TEST(FixedRateLoop, OverrunSkipsMissedDeadlinesAndKeepsThePhase) {
  FakeTime ft;  // t = 0: deadlines at 5, 10, 15, ... ms
  FixedRateLoop loop(LoopConfig{}, ft);
  loop.start();
  struct Step {
    TimeNs body;
    std::uint64_t expect_index;
    TimeNs expect_deadline;
  };
  const Step steps[] = {
      {1 * kMs, 0, 5 * kMs},       // ends at 6: fine
      {12 * kMs, 1, 10 * kMs},     // ends at 22: deadlines 15 and 20 pass -> overrun, 2 missed
      {1 * kMs, 4, 25 * kMs},      // resumes on the grid at 25
      {5 * kMs, 5, 30 * kMs},      // ends exactly at the next deadline (35): not an overrun
      {5 * kMs + 1, 6, 35 * kMs},  // ends 1 ns after 40 -> overrun, 1 missed
      {0, 8, 45 * kMs},
  };
  for (const Step& st : steps) {
    const Tick t = loop.wait_next();
    EXPECT_EQ(t.index, st.expect_index);
    EXPECT_EQ(t.deadline_ns, st.expect_deadline);
    ft.t += st.body;
    loop.end_tick();
  }
  const LoopStats s = loop.stats();
  EXPECT_EQ(s.ticks, 6u);
  EXPECT_EQ(s.overruns, 2u);
  EXPECT_EQ(s.missed_deadlines, 3u);
  EXPECT_EQ(s.max_tick_ns, 12 * kMs);
  const std::vector<TimeNs> expect_sleeps = {5 * kMs, 10 * kMs, 25 * kMs, 30 * kMs, 35 * kMs, 45 * kMs};
  EXPECT_EQ(ft.sleeps, expect_sleeps);
}

TEST(FixedRateLoop, LateWakeUpIsMeasuredAndCanCauseAnOverrun) {
  FakeTime ft;
  ft.wake_delay = 7 * kMs;  // the OS wakes us 7 ms late, longer than the 5 ms period
  LatencyHistogram h;
  FixedRateLoop loop(LoopConfig{}, ft, &h);
  for (int k = 0; k < 4; ++k) {
    const Tick t = loop.wait_next();
    EXPECT_EQ(t.wake_latency_ns(), 7 * kMs);
    loop.end_tick();
  }
  const LoopStats s = loop.stats();
  EXPECT_EQ(s.ticks, 4u);
  EXPECT_EQ(s.overruns, 4u);  // each tick ends 7 ms after its deadline, after the next one
  EXPECT_EQ(s.missed_deadlines, 4u);
  EXPECT_EQ(s.max_wake_latency_ns, 7 * kMs);
  EXPECT_EQ(h.count(), 4u);
  EXPECT_EQ(h.min(), 7 * kMs);
  EXPECT_EQ(h.max(), 7 * kMs);
}

TEST(FixedRateLoop, WakeLatencyIsRecordedEveryTick) {
  FakeTime ft;
  ft.wake_delay = 50'000;
  LatencyHistogram h;
  FixedRateLoop loop(LoopConfig{}, ft, &h);
  const std::atomic<bool> stop{false};
  loop.run([](const Tick&) {}, stop, 100);
  EXPECT_EQ(h.count(), 100u);
  EXPECT_EQ(h.quantile(0.5), 50'000);
  EXPECT_EQ(loop.stats().overruns, 0u);
}

TEST(FixedRateLoop, RunStopsOnFlagOrTickLimit) {
  FakeTime ft;
  FixedRateLoop loop(LoopConfig{}, ft);
  std::atomic<bool> stop{false};
  int calls = 0;
  loop.run(
      [&](const Tick& t) {
        ++calls;
        if (t.index == 2) stop.store(true);
      },
      stop);
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(loop.stats().ticks, 3u);
  stop.store(false);
  loop.run([&](const Tick&) { ++calls; }, stop, 7);
  EXPECT_EQ(calls, 10);
}

// Real clock, coarse: only what clock_nanosleep(TIMER_ABSTIME) guarantees (never early, grid strictly
// increasing, total duration at least ticks * period). No upper bounds: this VM's wake-ups can be ms late.
TEST(FixedRateLoop, RealClockNeverWakesEarly) {
  LoopConfig c;
  c.rate_hz = 1000.0;
  LatencyHistogram h;
  FixedRateLoop loop(c, system_time_source(), &h);
  const TimeNs t0 = Clock::now();
  loop.start();
  TimeNs prev_deadline = t0;
  for (int k = 0; k < 20; ++k) {
    const Tick t = loop.wait_next();
    EXPECT_GE(t.wake_ns, t.deadline_ns);
    EXPECT_GT(t.deadline_ns, prev_deadline);
    prev_deadline = t.deadline_ns;
    loop.end_tick();
  }
  EXPECT_GE(Clock::now() - t0, 20 * kMs);
  EXPECT_EQ(loop.stats().ticks, 20u);
  EXPECT_EQ(h.count(), 20u);
  EXPECT_GE(h.min(), 0);
  EXPECT_EQ(h.negative(), 0u);
}

}  // namespace
