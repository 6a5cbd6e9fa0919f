// SpscRing: FIFO order, wrap-around, overflow policy (reject newest, count, report), batch pop, and a
// concurrent producer/consumer stress in which every element carries a sequence number and a check
// word: no loss except counted overflow, no duplication, no reordering, no torn or stale slot.
#include "plv/platform/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "stress_scale.hpp"

namespace {
using plv::platform::SpscRing;
using plv::platform::test::kStressScale;

struct Item {
  std::uint64_t seq = 0;
  std::uint64_t check = 0;  // derived from seq: a torn or stale slot fails the comparison
};
constexpr std::uint64_t check_of(std::uint64_t s) { return s * 0x9E3779B97F4A7C15ULL ^ 0xA5A5A5A5A5A5A5A5ULL; }
Item make(std::uint64_t s) { return Item{s, check_of(s)}; }

TEST(SpscRing, EmptyRingPopsNothing) {
  SpscRing<int, 4> r;
  int v = -1;
  EXPECT_FALSE(r.try_pop(v));
  EXPECT_EQ(r.pop_batch(&v, 1), 0u);
  EXPECT_EQ(r.size_approx(), 0u);
  EXPECT_EQ(r.stats().pushed, 0u);
  EXPECT_EQ(r.overflow_count(), 0u);
}

TEST(SpscRing, FifoOrderAcrossManyWrapArounds) {
  SpscRing<std::uint64_t, 8> r;
  std::uint64_t next_in = 0, next_out = 0;
  for (int round = 0; round < 200; ++round) {
    const int n = 1 + round % 8;  // 1..8 elements per round, so the indices wrap at every offset
    for (int i = 0; i < n; ++i) ASSERT_TRUE(r.try_push(next_in++));
    EXPECT_EQ(r.size_approx(), static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      std::uint64_t v = 0;
      ASSERT_TRUE(r.try_pop(v));
      ASSERT_EQ(v, next_out++);
    }
  }
  EXPECT_EQ(r.stats().pushed, next_in);
  EXPECT_EQ(r.stats().popped, next_out);
  EXPECT_EQ(r.overflow_count(), 0u);
}

TEST(SpscRing, FullRingRejectsNewestCountsAndKeepsOldest) {
  SpscRing<int, 8> r;
  for (int i = 0; i < 8; ++i) ASSERT_TRUE(r.try_push(i));
  EXPECT_EQ(r.size_approx(), 8u);
  EXPECT_FALSE(r.try_push(100));
  EXPECT_FALSE(r.try_push(101));
  EXPECT_FALSE(r.try_push_with([](int& slot) { slot = 102; }));
  EXPECT_EQ(r.overflow_count(), 3u);
  EXPECT_EQ(r.stats().overflows, 3u);
  EXPECT_EQ(r.stats().pushed, 8u);
  int v = -1;
  ASSERT_TRUE(r.try_pop(v));
  EXPECT_EQ(v, 0);             // the oldest data survived the overflow attempts
  ASSERT_TRUE(r.try_push(8));  // one slot free again
  EXPECT_FALSE(r.try_push(9));
  EXPECT_EQ(r.overflow_count(), 4u);
  for (int expect = 1; expect <= 8; ++expect) {
    ASSERT_TRUE(r.try_pop(v));
    EXPECT_EQ(v, expect);
  }
  EXPECT_FALSE(r.try_pop(v));
}

TEST(SpscRing, PopBatchTakesAtMostMaxInOrder) {
  SpscRing<int, 16> r;
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(r.try_push(i));
  int out[16] = {};
  EXPECT_EQ(r.pop_batch(out, 4), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(out[i], i);
  EXPECT_EQ(r.pop_batch(out, 16), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(out[i], 4 + i);
  EXPECT_EQ(r.pop_batch(out, 16), 0u);
  EXPECT_EQ(r.stats().popped, 10u);
}

TEST(SpscRing, ConsumeBatchAndPushWithWorkInPlace) {
  SpscRing<Item, 8> r;
  for (std::uint64_t i = 0; i < 5; ++i) ASSERT_TRUE(r.try_push_with([&](Item& slot) { slot = make(i); }));
  std::uint64_t expect = 0;
  const std::size_t n = r.consume_batch(
      [&](Item& it) {
        EXPECT_EQ(it.seq, expect);
        EXPECT_EQ(it.check, check_of(expect));
        ++expect;
      },
      3);
  EXPECT_EQ(n, 3u);
  EXPECT_EQ(r.size_approx(), 2u);
}

TEST(SpscRing, IndicesAreOnSeparateCacheLines) {
  // head, the producer's cache, tail, the consumer's cache and the slots: five separate 128-byte ranges.
  EXPECT_GE(alignof(SpscRing<int, 4>), plv::platform::kFalseSharingRange);
  EXPECT_GE(sizeof(SpscRing<int, 4>), 5 * plv::platform::kFalseSharingRange);
}

// The producer retries until each push succeeds: the consumer must see every sequence number exactly
// once, in order, and the overflow counter must equal the producer's own count of rejected attempts.
TEST(SpscRingStress, LosslessWhenProducerRetries) {
  const std::uint64_t n = 100'000 * kStressScale;
  auto ring_owner = std::make_unique<SpscRing<Item, 256>>();
  auto& ring = *ring_owner;
  std::uint64_t rejected = 0;
  std::thread producer([&] {
    for (std::uint64_t s = 0; s < n; ++s) {
      while (!ring.try_push(make(s))) {
        ++rejected;
        std::this_thread::yield();
      }
    }
  });
  std::uint64_t expect = 0;
  std::uint64_t errors = 0;
  Item batch[64];
  while (expect < n) {
    const std::size_t got = ring.pop_batch(batch, 64);
    if (got == 0) std::this_thread::yield();
    for (std::size_t i = 0; i < got; ++i) {
      if (batch[i].seq != expect || batch[i].check != check_of(expect)) ++errors;
      expect = batch[i].seq + 1;
    }
  }
  producer.join();
  EXPECT_EQ(errors, 0u);
  EXPECT_EQ(expect, n);
  Item extra;
  EXPECT_FALSE(ring.try_pop(extra)) << "duplicate or spurious element after the last one";
  EXPECT_EQ(ring.overflow_count(), rejected);
}

// The producer tries each element once (a sensor thread that must not wait): every element is either
// delivered exactly once, in order, or rejected and counted; the two sets partition the sequence.
TEST(SpscRingStress, LossyProducerCountsEveryDrop) {
  const std::uint64_t n = 100'000 * kStressScale;
  auto ring_owner = std::make_unique<SpscRing<Item, 64>>();
  auto& ring = *ring_owner;
  std::vector<std::uint8_t> dropped(n, 0), received(n, 0);
  std::atomic<bool> done{false};
  std::thread producer([&] {
    for (std::uint64_t s = 0; s < n; ++s) {
      if (!ring.try_push(make(s))) dropped[s] = 1;
      if ((s & 31) == 0) std::this_thread::yield();
    }
    done.store(true, std::memory_order_release);
  });
  std::uint64_t errors = 0, last = 0, count = 0;
  bool first = true;
  auto take = [&](Item& it) {
    if (it.seq >= n || it.check != check_of(it.seq) || (!first && it.seq <= last)) {
      ++errors;
      return;
    }
    received[it.seq] = 1;
    last = it.seq;
    first = false;
    ++count;
  };
  for (;;) {
    const bool finished = done.load(std::memory_order_acquire);
    const std::size_t got = ring.consume_batch(take, 32);
    if (got == 0) {
      if (finished) break;  // producer done and ring drained after it finished
      std::this_thread::yield();
    }
  }
  producer.join();
  std::uint64_t drops = 0, both_or_neither = 0;
  for (std::uint64_t s = 0; s < n; ++s) {
    drops += dropped[s];
    if (dropped[s] == received[s]) ++both_or_neither;
  }
  EXPECT_EQ(errors, 0u);
  EXPECT_EQ(both_or_neither, 0u) << "an element was lost without being counted, or delivered and counted";
  EXPECT_EQ(ring.overflow_count(), drops);
  EXPECT_EQ(count + drops, n);
  EXPECT_EQ(ring.stats().pushed, count);
  EXPECT_EQ(ring.stats().popped, count);
  std::printf("lossy stress: %llu of %llu delivered, %llu rejected and counted\n",
              static_cast<unsigned long long>(count), static_cast<unsigned long long>(n),
              static_cast<unsigned long long>(drops));
}

}  // namespace
