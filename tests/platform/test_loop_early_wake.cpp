// FixedRateLoop::wait_next_or: waking between deadlines on a Wakeup. With a scripted clock whose sleeps
// end at scripted event times: an early wake is not a tick (no index, no wake-latency sample, no
// overrun accounting), the grid is unchanged, a loop without events wakes only on the grid, and a
// caller busy past the deadline gets a late start, not a wake-latency sample. On the real clock: a
// notify ends the futex sleep long before a far deadline.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <thread>
#include <vector>

#include "plv/platform/fixed_rate_loop.hpp"
#include "plv/platform/wakeup.hpp"

namespace {
using namespace plv::platform;  // NOLINT(google-build-using-namespace)
using plv::kNsPerMs;
using plv::kNsPerS;
using plv::TimeNs;

constexpr TimeNs kMs = kNsPerMs;

// sleep_until_or ends at the next scripted event before the deadline (notifying the Wakeup, as a
// producer would), otherwise at the deadline. sleeps records every sleep's deadline.
class EventTime final : public TimeSource {
 public:
  TimeNs t = 0;
  std::vector<TimeNs> events;  // ascending
  std::vector<TimeNs> sleeps;
  std::size_t next_event = 0;
  TimeNs now() noexcept override { return t; }
  void sleep_until(TimeNs d) noexcept override {
    sleeps.push_back(d);
    if (t < d) t = d;
  }
  void sleep_until_or(TimeNs d, Wakeup& wake, std::uint32_t ticket) noexcept override {
    if (wake.ticket() != ticket) return;  // the event happened before the sleep
    sleeps.push_back(d);
    if (next_event < events.size() && events[next_event] < d) {
      t = std::max(t, events[next_event++]);
      wake.notify();
      return;
    }
    if (t < d) t = d;
  }
};

TEST(LoopEarlyWake, AnEventBeforeTheDeadlineIsNoTickAndNoLatencySample) {
  EventTime et;
  et.events = {2 * kMs, 3 * kMs, 12 * kMs};
  Wakeup wake;
  LatencyHistogram h;
  FixedRateLoop loop(LoopConfig{}, et, &h);  // deadlines 5, 10, 15 ms
  loop.start();
  std::vector<TimeNs> early_at;
  std::vector<Tick> ticks;
  while (ticks.size() < 3) {
    Tick tick;
    if (!loop.wait_next_or(wake, wake.ticket(), &tick)) {
      early_at.push_back(et.t);
      continue;
    }
    ticks.push_back(tick);
    et.t += kMs / 2;  // the tick body
    loop.end_tick();
  }
  EXPECT_EQ(early_at, (std::vector<TimeNs>{2 * kMs, 3 * kMs, 12 * kMs}));
  for (std::size_t k = 0; k < ticks.size(); ++k) {
    EXPECT_EQ(ticks[k].index, k);
    EXPECT_EQ(ticks[k].deadline_ns, static_cast<TimeNs>(k + 1) * 5 * kMs);
    EXPECT_EQ(ticks[k].wake_latency_ns(), 0);
  }
  // Every sleep aimed at a grid deadline, also the ones an event cut short.
  EXPECT_EQ(et.sleeps, (std::vector<TimeNs>{5 * kMs, 5 * kMs, 5 * kMs, 10 * kMs, 15 * kMs, 15 * kMs}));
  const LoopStats s = loop.stats();
  EXPECT_EQ(s.ticks, 3u);
  EXPECT_EQ(s.early_wakes, 3u);
  EXPECT_EQ(s.late_starts, 0u);
  EXPECT_EQ(s.overruns, 0u);
  EXPECT_EQ(h.count(), 3u) << "only the three deadline wake-ups are latency samples";
}

TEST(LoopEarlyWake, WithoutEventsTheLoopWakesOnlyOnTheGrid) {
  EventTime et;
  et.t = 1'000;
  Wakeup wake;
  LatencyHistogram h;
  FixedRateLoop loop(LoopConfig{}, et, &h);
  for (int k = 0; k < 10; ++k) {
    Tick tick;
    ASSERT_TRUE(loop.wait_next_or(wake, wake.ticket(), &tick));
    EXPECT_EQ(tick.index, static_cast<std::uint64_t>(k));
    EXPECT_EQ(tick.deadline_ns, 1'000 + (k + 1) * 5 * kMs);
    et.t += (k % 3) * kMs;
    loop.end_tick();
  }
  const LoopStats s = loop.stats();
  EXPECT_EQ(s.ticks, 10u);
  EXPECT_EQ(s.early_wakes, 0u);
  EXPECT_EQ(et.sleeps.size(), 10u);
  EXPECT_EQ(h.count(), 10u);
}

TEST(LoopEarlyWake, AnEventAfterTheTicketReturnsWithoutSleeping) {
  EventTime et;
  Wakeup wake;
  FixedRateLoop loop(LoopConfig{}, et);
  loop.start();
  const std::uint32_t ticket = wake.ticket();
  wake.notify();  // e.g. a packet pushed between taking the ticket and going to sleep
  Tick tick;
  EXPECT_FALSE(loop.wait_next_or(wake, ticket, &tick));
  EXPECT_EQ(et.t, 0) << "no sleep";
  EXPECT_TRUE(et.sleeps.empty());
  EXPECT_EQ(loop.stats().early_wakes, 1u);
}

TEST(LoopEarlyWake, BusyPastTheDeadlineIsALateStartAndOverrunsStillCount) {
  EventTime et;
  et.events = {4 * kMs, 9 * kMs};
  Wakeup wake;
  LatencyHistogram h;
  FixedRateLoop loop(LoopConfig{}, et, &h);  // deadlines 5, 10, 15, 20 ms
  loop.start();
  Tick tick;
  ASSERT_FALSE(loop.wait_next_or(wake, wake.ticket(), &tick));  // event at 4 ms
  et.t = 7 * kMs;                                               // handling it takes until 7 ms
  ASSERT_TRUE(loop.wait_next_or(wake, wake.ticket(), &tick));   // deadline 5 passed: at once
  EXPECT_EQ(tick.index, 0u);
  EXPECT_EQ(tick.deadline_ns, 5 * kMs);
  EXPECT_EQ(tick.wake_ns, 7 * kMs);
  et.t = 8 * kMs;
  loop.end_tick();                                              // ends before the next deadline (10): no overrun
  ASSERT_FALSE(loop.wait_next_or(wake, wake.ticket(), &tick));  // event at 9 ms
  et.t = 16 * kMs;                                              // busy past 10 and 15
  ASSERT_TRUE(loop.wait_next_or(wake, wake.ticket(), &tick));
  EXPECT_EQ(tick.index, 1u);
  EXPECT_EQ(tick.deadline_ns, 10 * kMs);
  loop.end_tick();  // ends at 16: deadline 15 passed -> one overrun, one missed
  ASSERT_TRUE(loop.wait_next_or(wake, wake.ticket(), &tick));
  EXPECT_EQ(tick.index, 3u);
  EXPECT_EQ(tick.deadline_ns, 20 * kMs);
  loop.end_tick();
  const LoopStats s = loop.stats();
  EXPECT_EQ(s.late_starts, 2u);
  EXPECT_EQ(s.early_wakes, 2u);
  EXPECT_EQ(s.overruns, 1u);
  EXPECT_EQ(s.missed_deadlines, 1u);
  EXPECT_EQ(s.max_tick_ns, 6 * kMs);
  EXPECT_EQ(h.count(), 1u) << "late starts are not timer wake-up samples; only the sleep to 20 ms is";
}

TEST(LoopEarlyWake, RealClockNotifyEndsTheSleepBeforeAFarDeadline) {
  Wakeup wake;
  LoopConfig c;
  c.period_ns = 30 * kNsPerS;  // a deadline no test run reaches
  FixedRateLoop loop(c, system_time_source());
  loop.start();
  const TimeNs t0 = Clock::now();
  const std::uint32_t ticket = wake.ticket();
  std::thread producer([&wake] {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    wake.notify();
  });
  Tick tick;
  const bool due = loop.wait_next_or(wake, ticket, &tick);
  producer.join();
  EXPECT_FALSE(due);
  EXPECT_LT(Clock::now() - t0, 30 * kNsPerS);
  EXPECT_EQ(loop.stats().early_wakes, 1u);
  EXPECT_EQ(loop.stats().ticks, 0u);
}

TEST(LoopEarlyWake, RealClockWithoutNotifyNeverWakesBeforeTheDeadline) {
  Wakeup wake;
  LoopConfig c;
  c.rate_hz = 1000.0;
  FixedRateLoop loop(c, system_time_source());
  for (int k = 0; k < 20; ++k) {
    Tick tick;
    ASSERT_TRUE(loop.wait_next_or(wake, wake.ticket(), &tick));
    EXPECT_GE(tick.wake_ns, tick.deadline_ns);
    loop.end_tick();
  }
  EXPECT_EQ(loop.stats().early_wakes, 0u);
}

}  // namespace
