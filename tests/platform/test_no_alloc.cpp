// The hot paths allocate nothing after construction: with plv::alloc_counter linked, global operator
// new / delete (and, outside sanitizer builds, malloc & co.) are counting versions, and ring, latest-value
// channels, image pool, histogram and fixed-rate loop are exercised while counting.
#include <gtest/gtest.h>

#include <memory>
#include <thread>
#include <vector>

#include "plv/platform/alloc_counter.hpp"
#include "plv/platform/buffer_pool.hpp"
#include "plv/platform/fixed_rate_loop.hpp"
#include "plv/platform/histogram.hpp"
#include "plv/platform/latest_value.hpp"
#include "plv/platform/spsc_ring.hpp"

namespace {
using namespace plv::platform;

// A scripted clock without any container, so the loop can run while allocations are counted.
class StepTime final : public TimeSource {
 public:
  plv::TimeNs t = 0;
  plv::TimeNs now() noexcept override { return t; }
  void sleep_until(plv::TimeNs d) noexcept override {
    if (t < d) t = d;
    t += 1'000;
  }
};

struct Pose {
  double v[12];
};

TEST(PlatformNoAlloc, HotPathsDoNotAllocate) {
  // Construction may allocate (the pool's buffers); nothing after it may.
  auto ring = std::make_unique<SpscRing<std::uint64_t, 1024>>();
  auto seq = std::make_unique<SeqLockValue<Pose>>();
  auto tb = std::make_unique<TripleBuffer<Pose>>();
  auto pool = std::make_unique<ImagePool<4>>(640 * 480);
  auto h = std::make_unique<LatencyHistogram>();
  auto h2 = std::make_unique<LatencyHistogram>();
  StepTime st;
  FixedRateLoop loop(LoopConfig{}, st, h.get());

  alloc_counter::start();
  std::uint64_t sink = 0;
  for (std::uint64_t i = 0; i < 5000; ++i) {
    if (!ring->try_push(i)) ++sink;
    std::uint64_t out[16];
    if (i % 8 == 7) sink += ring->pop_batch(out, 16);
    Pose p{};
    p.v[0] = static_cast<double>(i);
    seq->store(p);
    if (seq->load(p)) sink += static_cast<std::uint64_t>(p.v[0]);
    tb->write(p);
    if (tb->read(p)) ++sink;
    const std::int32_t idx = pool->acquire();
    if (idx >= 0) {
      pool->data(idx)[0] = static_cast<std::uint8_t>(i);
      FrameInfo fi;
      fi.index = idx;
      fi.sequence = i;
      if (pool->publish(fi)) {
        FrameInfo got;
        if (pool->try_take(got)) sink += pool->release(got.index) ? 1 : 0;
      }
    }
    h2->record(static_cast<std::int64_t>(i * 997));
    const Tick t = loop.wait_next();
    sink += t.index;
    loop.end_tick();
  }
  h2->merge(*h);
  const LatencySummary s = h2->summary();
  sink += static_cast<std::uint64_t>(s.p99) + loop.stats().ticks + ring->stats().overflows;
  const long allocations = alloc_counter::stop();

  EXPECT_EQ(allocations, 0) << "heap allocation on a hot path";
  EXPECT_GT(sink, 0u);
  EXPECT_EQ(h->count(), 5000u);
  EXPECT_EQ(pool->stats().released, 5000u);
}

TEST(PlatformNoAlloc, ThreadTotalCountsOnlyTheCallingThread) {
  // Another thread's allocations are not in this thread's count; its own are.
  const long before = alloc_counter::thread_total();
  long other = 0;
  std::thread t([&other] {
    std::vector<std::unique_ptr<int>> kept;  // kept, so the allocations cannot be elided
    kept.reserve(100);
    const long t0 = alloc_counter::thread_total();
    for (int i = 0; i < 100; ++i) kept.push_back(std::make_unique<int>(i));
    other = alloc_counter::thread_total() - t0;
  });
  t.join();
  const long mid = alloc_counter::thread_total();
  EXPECT_GE(other, 100);
  EXPECT_LE(other, 200);  // operator new, and malloc under it where hooked
  std::vector<std::unique_ptr<int>> v;
  v.reserve(10);
  for (int i = 0; i < 10; ++i) v.push_back(std::make_unique<int>(i));
  const long after = alloc_counter::thread_total();
  EXPECT_GE(after - mid, 11);  // the reserve and the ten ints
  // Creating and joining the thread allocates on this thread (its stack), but not 100 times.
  EXPECT_LT(mid - before, 100);
}

}  // namespace
