// Latest-value channels (seqlock and triple buffer): empty state, round trip, and a concurrent writer
// with readers that check every value they read for tearing (all fields derive from one counter) and
// for going backwards in time.
#include "plv/platform/latest_value.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "stress_scale.hpp"

namespace {
using plv::platform::SeqLockValue;
using plv::platform::TripleBuffer;
using plv::platform::test::kStressScale;

// A pose-like payload (timestamp, position, quaternion, covariance diagonal): 15 words.
struct Pose {
  std::int64_t t_ns = 0;
  double p[3] = {};
  double q[4] = {};
  double sigma[6] = {};
  std::uint64_t seq = 0;
};
Pose make_pose(std::uint64_t k) {
  Pose p;
  p.t_ns = static_cast<std::int64_t>(k) * 5'000'000;
  for (int i = 0; i < 3; ++i) p.p[i] = static_cast<double>(k) + 0.25 * i;
  for (int i = 0; i < 4; ++i) p.q[i] = static_cast<double>(k) * 2.0 + i;
  for (int i = 0; i < 6; ++i) p.sigma[i] = static_cast<double>(k) * 3.0 - i;
  p.seq = k;
  return p;
}
// true if every field is the one make_pose(p.seq) would produce
bool consistent(const Pose& p) {
  const Pose ref = make_pose(p.seq);
  if (p.t_ns != ref.t_ns) return false;
  for (int i = 0; i < 3; ++i)
    if (p.p[i] != ref.p[i]) return false;
  for (int i = 0; i < 4; ++i)
    if (p.q[i] != ref.q[i]) return false;
  for (int i = 0; i < 6; ++i)
    if (p.sigma[i] != ref.sigma[i]) return false;
  return true;
}

TEST(SeqLockValue, EmptyThenRoundTrip) {
  SeqLockValue<Pose> v;
  Pose out;
  EXPECT_FALSE(v.load(out));
  EXPECT_FALSE(v.try_load(out));
  EXPECT_EQ(v.version(), 0u);
  v.store(make_pose(7));
  ASSERT_TRUE(v.load(out));
  EXPECT_EQ(out.seq, 7u);
  EXPECT_TRUE(consistent(out));
  v.store(make_pose(8));
  ASSERT_TRUE(v.try_load(out));
  EXPECT_EQ(out.seq, 8u);
  EXPECT_EQ(v.version(), 2u);
}

TEST(SeqLockValue, OddSizedPayload) {
  struct Odd {
    char c[13];
  };
  SeqLockValue<Odd> v;
  Odd in{};
  for (int i = 0; i < 13; ++i) in.c[i] = static_cast<char>('a' + i);
  v.store(in);
  Odd out{};
  ASSERT_TRUE(v.load(out));
  for (int i = 0; i < 13; ++i) EXPECT_EQ(out.c[i], 'a' + i);
}

TEST(SeqLockValueStress, ReadersNeverSeeTornOrOlderValues) {
  const std::uint64_t n = 20'000 * kStressScale;
  SeqLockValue<Pose> v;
  std::atomic<bool> done{false};
  constexpr int kReaders = 2;
  std::uint64_t torn[kReaders] = {}, backwards[kReaders] = {}, reads[kReaders] = {}, last[kReaders] = {};
  std::vector<std::thread> readers;
  readers.reserve(kReaders);
  for (int r = 0; r < kReaders; ++r) {
    readers.emplace_back([&, r] {
      Pose p;
      while (!done.load(std::memory_order_acquire) || last[r] < n) {
        if (!v.load(p)) continue;
        ++reads[r];
        if (!consistent(p)) ++torn[r];
        if (p.seq < last[r]) ++backwards[r];
        last[r] = p.seq;
        if ((reads[r] & 255) == 0) std::this_thread::yield();
      }
    });
  }
  for (std::uint64_t k = 1; k <= n; ++k) {
    v.store(make_pose(k));
    if ((k & 1023) == 0) std::this_thread::yield();
  }
  done.store(true, std::memory_order_release);
  for (auto& t : readers) t.join();
  for (int r = 0; r < kReaders; ++r) {
    EXPECT_EQ(torn[r], 0u) << "reader " << r;
    EXPECT_EQ(backwards[r], 0u) << "reader " << r;
    EXPECT_EQ(last[r], n) << "reader " << r << " did not end on the latest value";
    EXPECT_GT(reads[r], 0u);
  }
  EXPECT_EQ(v.version(), n);
}

TEST(TripleBuffer, EmptyThenLatestWins) {
  TripleBuffer<Pose> b;
  Pose out;
  EXPECT_FALSE(b.read(out));
  EXPECT_FALSE(b.update());
  b.write(make_pose(1));
  b.write(make_pose(2));
  b.write(make_pose(3));  // the reader only ever needs the newest
  ASSERT_TRUE(b.read(out));
  EXPECT_EQ(out.seq, 3u);
  EXPECT_FALSE(b.update()) << "nothing new was published";
  ASSERT_TRUE(b.read(out));  // the last value stays readable
  EXPECT_EQ(out.seq, 3u);
}

TEST(TripleBuffer, WriterFillsInPlace) {
  TripleBuffer<Pose> b;
  b.write_buffer() = make_pose(5);
  b.write_buffer().p[0] = 42.0;  // same slot until publish()
  b.publish();
  ASSERT_TRUE(b.update());
  EXPECT_EQ(b.read_buffer().seq, 5u);
  EXPECT_EQ(b.read_buffer().p[0], 42.0);
  // the three slots are distinct: writer's next buffer is not the reader's
  EXPECT_NE(&b.write_buffer(), &b.read_buffer());
}

TEST(TripleBufferStress, ReaderNeverSeesTornOrOlderValues) {
  const std::uint64_t n = 20'000 * kStressScale;
  TripleBuffer<Pose> b;
  std::atomic<bool> done{false};
  std::uint64_t torn = 0, backwards = 0, reads = 0, last = 0;
  std::thread reader([&] {
    Pose p;
    while (!done.load(std::memory_order_acquire) || last < n) {
      if (!b.read(p)) continue;
      ++reads;
      if (!consistent(p)) ++torn;
      if (p.seq < last) ++backwards;
      last = p.seq;
      if ((reads & 255) == 0) std::this_thread::yield();
    }
  });
  for (std::uint64_t k = 1; k <= n; ++k) {
    // fill field by field in place: a reader sharing this slot would see a half-written pose
    Pose& w = b.write_buffer();
    const Pose src = make_pose(k);
    w.t_ns = src.t_ns;
    for (int i = 0; i < 3; ++i) w.p[i] = src.p[i];
    for (int i = 0; i < 4; ++i) w.q[i] = src.q[i];
    for (int i = 0; i < 6; ++i) w.sigma[i] = src.sigma[i];
    w.seq = k;
    b.publish();
    if ((k & 1023) == 0) std::this_thread::yield();
  }
  done.store(true, std::memory_order_release);
  reader.join();
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(backwards, 0u);
  EXPECT_EQ(last, n);
  EXPECT_GT(reads, 0u);
}

}  // namespace
