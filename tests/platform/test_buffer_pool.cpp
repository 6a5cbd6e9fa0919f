// ImagePool: buffers are distinct, aligned and fixed; a frame is handed over by index and read from
// the same memory it was written to (no copy); exhaustion and misuse are rejected and counted; and a
// concurrent producer/consumer hand-over keeps every frame's pixels intact (ThreadSanitizer checks
// that the index rings order the pixel writes before the reads).
#include "plv/platform/buffer_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <cstring>
#include <set>
#include <thread>

#include "stress_scale.hpp"

namespace {
using plv::platform::FrameInfo;
using plv::platform::ImagePool;
using plv::platform::test::kStressScale;

constexpr std::size_t kW = 64, kH = 48, kBytes = kW * kH;

TEST(ImagePool, BuffersAreDistinctAlignedAndExhaustionIsCounted) {
  ImagePool<4> pool(kBytes + 3);  // odd size: buffers are still 64-byte aligned
  std::set<std::int32_t> seen;
  for (int i = 0; i < 4; ++i) {
    const std::int32_t idx = pool.acquire();
    ASSERT_GE(idx, 0);
    EXPECT_TRUE(seen.insert(idx).second);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(pool.data(idx)) % 64, 0u);
  }
  for (std::int32_t a : seen) {
    for (std::int32_t b : seen) {
      if (a < b) {
        EXPECT_GE(static_cast<std::size_t>(pool.data(b) - pool.data(a)), kBytes + 3);
      }
    }
  }
  EXPECT_EQ(pool.acquire(), -1);
  EXPECT_EQ(pool.acquire(), -1);
  EXPECT_EQ(pool.stats().starved, 2u);
  EXPECT_EQ(pool.stats().acquired, 4u);
}

TEST(ImagePool, FrameIsReadFromTheMemoryItWasWrittenTo) {
  ImagePool<3> pool(kBytes);
  const std::int32_t idx = pool.acquire();
  ASSERT_GE(idx, 0);
  std::uint8_t* written = pool.data(idx);
  for (std::size_t i = 0; i < kBytes; ++i) written[i] = static_cast<std::uint8_t>(i * 7);
  FrameInfo info;
  info.index = idx;
  info.width = kW;
  info.height = kH;
  info.stride = kW;
  info.bytes = kBytes;
  info.sequence = 11;
  info.t_ns = 123456789;
  ASSERT_TRUE(pool.publish(info));
  FrameInfo got;
  ASSERT_TRUE(pool.try_take(got));
  EXPECT_EQ(got.index, idx);
  EXPECT_EQ(got.sequence, 11u);
  EXPECT_EQ(got.t_ns, 123456789);
  const ImagePool<3>& cpool = pool;
  EXPECT_EQ(cpool.data(got.index), written) << "the consumer must see the producer's buffer, not a copy";
  for (std::size_t i = 0; i < kBytes; ++i) ASSERT_EQ(cpool.data(got.index)[i], static_cast<std::uint8_t>(i * 7));
  EXPECT_FALSE(pool.try_take(got));
  ASSERT_TRUE(pool.release(idx));
  const auto s = pool.stats();
  EXPECT_EQ(s.published, 1u);
  EXPECT_EQ(s.taken, 1u);
  EXPECT_EQ(s.released, 1u);
  EXPECT_EQ(s.misuse, 0u);
}

TEST(ImagePool, FramesArriveInPublishOrderAndBuffersCirculate) {
  ImagePool<2> pool(kBytes);
  for (std::uint64_t k = 0; k < 50; ++k) {  // many cycles through two buffers
    const std::int32_t idx = pool.acquire();
    ASSERT_GE(idx, 0) << "a released buffer must come back";
    FrameInfo info;
    info.index = idx;
    info.sequence = k;
    ASSERT_TRUE(pool.publish(info));
    if (k % 2 == 1) {  // consumer takes two at a time
      FrameInfo a, b;
      ASSERT_TRUE(pool.try_take(a));
      ASSERT_TRUE(pool.try_take(b));
      EXPECT_EQ(a.sequence + 1, b.sequence);
      EXPECT_NE(a.index, b.index);
      ASSERT_TRUE(pool.release(a.index));
      ASSERT_TRUE(pool.release(b.index));
    }
  }
  EXPECT_EQ(pool.stats().starved, 0u);
}

TEST(ImagePool, MisuseIsRejectedAndCounted) {
  ImagePool<2> pool(kBytes);
  FrameInfo bogus;
  bogus.index = 1;  // not acquired
  EXPECT_FALSE(pool.publish(bogus));
  bogus.index = 7;  // out of range
  EXPECT_FALSE(pool.publish(bogus));
  EXPECT_FALSE(pool.release(-1));
  const std::int32_t idx = pool.acquire();
  ASSERT_GE(idx, 0);
  EXPECT_FALSE(pool.release(idx)) << "the producer's buffer is not the consumer's to release";
  FrameInfo info;
  info.index = idx;
  ASSERT_TRUE(pool.publish(info));
  EXPECT_FALSE(pool.publish(info)) << "published twice";
  EXPECT_FALSE(pool.release(idx)) << "released before it was taken";
  FrameInfo got;
  ASSERT_TRUE(pool.try_take(got));
  ASSERT_TRUE(pool.release(got.index));
  EXPECT_FALSE(pool.release(got.index)) << "double release";
  const auto s = pool.stats();
  EXPECT_EQ(s.misuse, 7u);
  EXPECT_EQ(s.published, 1u);
  EXPECT_EQ(s.released, 1u);
  // the pool still works: both buffers can be acquired again
  EXPECT_GE(pool.acquire(), 0);
  EXPECT_GE(pool.acquire(), 0);
  EXPECT_EQ(pool.acquire(), -1);
}

std::uint8_t pixel(std::uint64_t seq, std::size_t i) { return static_cast<std::uint8_t>(seq * 31 + i); }

// A camera-like producer that never waits (a frame without a free buffer is dropped and counted)
// and a front-end-like consumer that checks every pixel of every frame it gets.
TEST(ImagePoolStress, ConcurrentHandOverKeepsFramesIntact) {
  const std::uint64_t frames = 2'000 * kStressScale;
  ImagePool<4> pool(kBytes);
  std::atomic<bool> done{false};
  std::uint64_t dropped_by_producer = 0;
  std::thread producer([&] {
    for (std::uint64_t seq = 0; seq < frames; ++seq) {
      const std::int32_t idx = pool.acquire();
      if (idx < 0) {
        ++dropped_by_producer;
        std::this_thread::yield();
        continue;
      }
      std::uint8_t* d = pool.data(idx);
      for (std::size_t i = 0; i < kBytes; ++i) d[i] = pixel(seq, i);
      FrameInfo info;
      info.index = idx;
      info.sequence = seq;
      info.bytes = kBytes;
      if (!pool.publish(info)) std::abort();
    }
    done.store(true, std::memory_order_release);
  });
  std::uint64_t taken = 0, bad_pixels = 0, out_of_order = 0;
  std::int64_t last = -1;
  for (;;) {
    const bool finished = done.load(std::memory_order_acquire);
    FrameInfo info;
    if (!pool.try_take(info)) {
      if (finished) break;
      std::this_thread::yield();
      continue;
    }
    const std::uint8_t* d = static_cast<const ImagePool<4>&>(pool).data(info.index);
    for (std::size_t i = 0; i < kBytes; ++i)
      if (d[i] != pixel(info.sequence, i)) ++bad_pixels;
    if (static_cast<std::int64_t>(info.sequence) <= last) ++out_of_order;
    last = static_cast<std::int64_t>(info.sequence);
    ++taken;
    if (!pool.release(info.index)) std::abort();
  }
  producer.join();
  const auto s = pool.stats();
  EXPECT_EQ(bad_pixels, 0u);
  EXPECT_EQ(out_of_order, 0u);
  EXPECT_EQ(taken + dropped_by_producer, frames);
  EXPECT_EQ(s.starved, dropped_by_producer);
  EXPECT_EQ(s.published, taken);
  EXPECT_EQ(s.released, taken);
  EXPECT_EQ(s.misuse, 0u);
}

}  // namespace
