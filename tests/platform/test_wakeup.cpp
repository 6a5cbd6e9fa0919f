// Wakeup (futex event count) and pop_wait: timeouts, a notify before the wait is not lost, and a
// producer/consumer stress in which the consumer only ever sleeps (never spins) and still receives every
// element in order, with no lost wake-up (a lost wake-up would stall the test into its timeout).
#include "plv/platform/wakeup.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>

#include "plv/platform/spsc_ring.hpp"
#include "stress_scale.hpp"

namespace {
using plv::kNsPerMs;
using plv::TimeNs;
using plv::platform::Clock;
using plv::platform::pop_wait;
using plv::platform::SpscRing;
using plv::platform::Wakeup;

TEST(Wakeup, WaitTimesOutWithoutEvent) {
  Wakeup w;
  const auto t = w.ticket();
  const TimeNs t0 = Clock::now();
  EXPECT_FALSE(w.wait(t, 20 * kNsPerMs));
  EXPECT_GE(Clock::now() - t0, 19 * kNsPerMs);
}

TEST(Wakeup, NotifyAfterTicketIsNotLost) {
  Wakeup w;
  const auto t = w.ticket();
  w.notify();  // before the wait: the wait must return at once
  const TimeNs t0 = Clock::now();
  EXPECT_TRUE(w.wait(t, 5'000 * kNsPerMs));
  EXPECT_LT(Clock::now() - t0, 1'000 * kNsPerMs);
  EXPECT_EQ(w.wakes_sent(), 0u);  // nobody slept, so no system call was made
}

TEST(Wakeup, ZeroTimeoutDoesNotSleep) {
  Wakeup w;
  EXPECT_FALSE(w.wait(w.ticket(), 0));
}

TEST(Wakeup, SleepingConsumerIsWoken) {
  Wakeup w;
  std::atomic<bool> woke{false};
  std::thread consumer([&] {
    const auto t = w.ticket();
    woke = w.wait(t, 10'000 * kNsPerMs);
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  w.notify();
  consumer.join();
  EXPECT_TRUE(woke.load());
}

// wait_until: the absolute CLOCK_MONOTONIC deadline (FUTEX_WAIT_BITSET) is never returned before
// without an event; a deadline already passed or an event already counted returns at once.
TEST(Wakeup, WaitUntilReturnsAtTheAbsoluteDeadline) {
  Wakeup w;
  const TimeNs deadline = Clock::now() + 20 * kNsPerMs;
  EXPECT_FALSE(w.wait_until(w.ticket(), deadline));
  EXPECT_GE(Clock::now(), deadline);
}

TEST(Wakeup, WaitUntilPastDeadlineOrPendingEventDoesNotSleep) {
  Wakeup w;
  const TimeNs t0 = Clock::now();
  EXPECT_FALSE(w.wait_until(w.ticket(), t0 - kNsPerMs));
  const auto t = w.ticket();
  w.notify();
  EXPECT_TRUE(w.wait_until(t, t0 + 5'000 * kNsPerMs));
  EXPECT_LT(Clock::now() - t0, 1'000 * kNsPerMs);
}

TEST(Wakeup, WaitUntilSleeperIsWoken) {
  Wakeup w;
  std::atomic<bool> woke{false}, done{false};
  const TimeNs deadline = Clock::now() + 10'000 * kNsPerMs;
  std::thread consumer([&] {
    woke = w.wait_until(w.ticket(), deadline);
    done = true;
  });
  while (!done) {  // notify until it returns: a ticket taken after one notify is woken by the next
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    w.notify();
  }
  consumer.join();
  EXPECT_TRUE(woke.load());
  EXPECT_LT(Clock::now(), deadline);
}

TEST(PopWait, TimesOutOnEmptyRing) {
  SpscRing<int, 4> ring;
  Wakeup w;
  int v = 0;
  EXPECT_FALSE(pop_wait(ring, w, &v, 10 * kNsPerMs));
}

TEST(PopWait, EveryElementArrivesInOrderThroughSleeps) {
  constexpr std::uint64_t kItems = 20'000 * plv::platform::test::kStressScale;
  auto ring = std::make_unique<SpscRing<std::uint64_t, 64>>();
  Wakeup w;
  std::uint64_t received = 0;
  bool in_order = true;
  std::thread consumer([&] {
    std::uint64_t v = 0;
    while (received < kItems) {
      // A generous timeout: a lost wake-up shows as a 10 s stall per element, which fails below.
      if (!pop_wait(*ring, w, &v, 10'000 * kNsPerMs)) break;
      in_order = in_order && v == received;
      ++received;
    }
  });
  std::uint64_t sent = 0;
  while (sent < kItems) {
    if (ring->try_push(sent)) {
      w.notify();
      ++sent;
      if (sent % 256 == 0) std::this_thread::yield();  // let the consumer drain and fall asleep
    }
  }
  consumer.join();
  EXPECT_EQ(received, kItems);
  EXPECT_TRUE(in_order);
  EXPECT_GT(w.wakes_sent(), 0u);  // the consumer did sleep at least once
}
}  // namespace
