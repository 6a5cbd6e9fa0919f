// LatencyHistogram: bucket geometry, quantiles against a sorted reference within the stated bound
// |q_hat - q| <= q * kMaxRelativeError (1/256), merge == histogram of the union, exact min/max/count,
// saturation and negative values.
#include "plv/platform/histogram.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace {
using plv::platform::LatencyHistogram;
using H = LatencyHistogram;

// The nearest-rank reference: the value of rank ceil(q n) (>= 1) in sorted order.
std::int64_t reference_quantile(const std::vector<std::int64_t>& sorted, double q) {
  if (q <= 0.0) return sorted.front();
  if (q >= 1.0) return sorted.back();
  auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  rank = std::clamp<std::size_t>(rank, 1, sorted.size());
  return sorted[rank - 1];
}

const double kQuantiles[] = {0.0, 0.001, 0.01, 0.1, 0.25, 0.5, 0.75, 0.9, 0.99, 0.999, 0.9999, 1.0};

void expect_quantiles_within_bound(const H& h, std::vector<std::int64_t> values, const char* what) {
  std::sort(values.begin(), values.end());
  ASSERT_EQ(h.count(), values.size());
  EXPECT_EQ(h.min(), values.front()) << what;
  EXPECT_EQ(h.max(), values.back()) << what;
  for (double q : kQuantiles) {
    const auto ref = static_cast<double>(reference_quantile(values, q));
    const auto got = static_cast<double>(h.quantile(q));
    EXPECT_LE(std::abs(got - ref), ref * H::kMaxRelativeError) << what << " q=" << q << " ref=" << ref;
  }
}

TEST(LatencyHistogram, SmallValuesAreExact) {
  H h;
  std::vector<std::int64_t> v;
  for (std::int64_t x = 0; x < 256; ++x) {
    h.record(x);
    v.push_back(x);
  }
  for (double q : kQuantiles) EXPECT_EQ(h.quantile(q), reference_quantile(v, q)) << q;
}

TEST(LatencyHistogram, BucketGeometry) {
  EXPECT_EQ(H::kBucketCount, 3840u);
  EXPECT_DOUBLE_EQ(H::kMaxRelativeError, 1.0 / 256.0);
  std::mt19937_64 rng(7);
  std::vector<std::int64_t> probes;
  for (std::int64_t x = 0; x < 70'000; ++x) probes.push_back(x);
  for (int b = 8; b < H::kMaxBits; ++b) {
    for (std::int64_t d : {-1, 0, 1}) probes.push_back((std::int64_t{1} << b) + d);
  }
  std::uniform_int_distribution<std::int64_t> any(0, H::kMaxTrackable);
  for (int i = 0; i < 100'000; ++i) probes.push_back(any(rng));
  probes.push_back(H::kMaxTrackable);
  std::sort(probes.begin(), probes.end());
  std::size_t prev = 0;
  for (std::int64_t x : probes) {
    const std::size_t i = H::bucket_index(x);
    ASSERT_LT(i, H::kBucketCount);
    const std::int64_t lo = H::bucket_lower(i), w = H::bucket_width(i);
    ASSERT_LE(lo, x);
    ASSERT_LT(x, lo + w);
    ASSERT_GE(i, prev) << "index must be monotonic in the value";
    ASSERT_EQ(H::bucket_index(lo), i);
    // width <= lower / 2^M: the midpoint is within lower / 2^(M+1) of any member
    if (w > 1) {
      ASSERT_LE(static_cast<double>(w) / 2.0, static_cast<double>(lo) * H::kMaxRelativeError);
    }
    prev = i;
  }
  EXPECT_EQ(H::bucket_index(H::kMaxTrackable), H::kBucketCount - 1);
}

TEST(LatencyHistogram, QuantilesMatchSortedReferenceWithinBound) {
  std::mt19937_64 rng(12345);
  const std::size_t n = 200'000;
  {  // uniform over 0..2 ms
    H h;
    std::vector<std::int64_t> v;
    std::uniform_int_distribution<std::int64_t> d(0, 2'000'000);
    for (std::size_t i = 0; i < n; ++i) v.push_back(d(rng));
    for (auto x : v) h.record(x);
    expect_quantiles_within_bound(h, v, "uniform");
  }
  {  // VM-like wake-up latency: log-normal around 60 us, plus rare multi-ms spikes
    H h;
    std::vector<std::int64_t> v;
    std::lognormal_distribution<double> body(std::log(60'000.0), 0.6);
    std::uniform_real_distribution<double> u(0, 1);
    std::uniform_int_distribution<std::int64_t> spike(1'000'000, 9'000'000);
    for (std::size_t i = 0; i < n; ++i) v.push_back(u(rng) < 0.002 ? spike(rng) : std::llround(body(rng)));
    for (auto x : v) h.record(x);
    expect_quantiles_within_bound(h, v, "lognormal+spikes");
  }
  {  // values spread over many decades (1 ns .. 10 s)
    H h;
    std::vector<std::int64_t> v;
    std::uniform_real_distribution<double> e(0.0, 10.0);
    for (std::size_t i = 0; i < n; ++i) v.push_back(std::llround(std::pow(10.0, e(rng))));
    for (auto x : v) h.record(x);
    expect_quantiles_within_bound(h, v, "log-uniform");
  }
}

TEST(LatencyHistogram, CountMinMaxMeanAreExact) {
  H h;
  for (std::int64_t x : {5'000, 100, 77'777, 3}) h.record(x);
  EXPECT_EQ(h.count(), 4u);
  EXPECT_EQ(h.min(), 3);
  EXPECT_EQ(h.max(), 77'777);
  EXPECT_DOUBLE_EQ(h.mean(), (5'000 + 100 + 77'777 + 3) / 4.0);
  const auto s = h.summary();
  EXPECT_EQ(s.count, 4u);
  EXPECT_EQ(s.min, 3);
  EXPECT_EQ(s.max, 77'777);
  EXPECT_EQ(s.p50, h.quantile(0.5));
  EXPECT_EQ(s.p99, h.quantile(0.99));
  EXPECT_EQ(s.p999, h.quantile(0.999));
}

TEST(LatencyHistogram, MergeEqualsHistogramOfTheUnion) {
  std::mt19937_64 rng(99);
  std::lognormal_distribution<double> d(std::log(50'000.0), 1.0);
  H a, b, all;
  std::vector<std::int64_t> v;
  for (int i = 0; i < 50'000; ++i) {
    const std::int64_t x = std::llround(d(rng));
    (i % 3 == 0 ? a : b).record(x);
    all.record(x);
    v.push_back(x);
  }
  H merged = a;
  merged.merge(b);
  EXPECT_EQ(merged.count(), all.count());
  EXPECT_EQ(merged.min(), all.min());
  EXPECT_EQ(merged.max(), all.max());
  EXPECT_NEAR(merged.mean(), all.mean(), 1e-6 * all.mean());
  for (double q : kQuantiles) EXPECT_EQ(merged.quantile(q), all.quantile(q)) << q;
  expect_quantiles_within_bound(merged, v, "merged");
  H empty;
  merged.merge(empty);
  EXPECT_EQ(merged.count(), all.count());
  empty.merge(a);
  EXPECT_EQ(empty.min(), a.min());
  EXPECT_EQ(empty.max(), a.max());
}

TEST(LatencyHistogram, SaturationAndNegativeValuesAreCountedNotLost) {
  H h;
  h.record(-5);
  h.record(1'000);
  h.record(std::int64_t{1'000'000'000'000});  // 1000 s, above kMaxTrackable
  EXPECT_EQ(h.count(), 3u);
  EXPECT_EQ(h.negative(), 1u);
  EXPECT_EQ(h.saturated(), 1u);
  EXPECT_EQ(h.min(), 0);
  EXPECT_EQ(h.max(), 1'000'000'000'000);
  EXPECT_EQ(h.quantile(1.0), 1'000'000'000'000);
  EXPECT_EQ(h.summary().saturated, 1u);
}

TEST(LatencyHistogram, EmptyAndReset) {
  H h;
  EXPECT_EQ(h.quantile(0.5), 0);
  EXPECT_EQ(h.summary().count, 0u);
  h.record(10);
  h.reset();
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.max(), 0);
  h.record(20);
  EXPECT_EQ(h.min(), 20);
}

TEST(LatencyHistogram, PrintsATableRow) {
  H h;
  for (int i = 1; i <= 1000; ++i) h.record(i * 1000);
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  plv::platform::print_latency_header(f);
  plv::platform::print_latency_row(f, "ramp", h.summary());
  std::rewind(f);
  char buf[512] = {};
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  const std::string s(buf, n);
  EXPECT_NE(s.find("p99.9"), std::string::npos) << s;
  EXPECT_NE(s.find("ramp"), std::string::npos) << s;
  EXPECT_NE(s.find("1000.00"), std::string::npos) << s;  // max = 1000 us
}

}  // namespace
