#include "plv/platform/histogram.hpp"

#include <cmath>

namespace plv::platform {

void LatencyHistogram::merge(const LatencyHistogram& other) noexcept {
  if (other.count_ == 0) return;
  for (std::size_t i = 0; i < kBucketCount; ++i) counts_[i] += other.counts_[i];
  if (count_ == 0 || other.min_ < min_) min_ = other.min_;
  if (count_ == 0 || other.max_ > max_) max_ = other.max_;
  count_ += other.count_;
  sum_ += other.sum_;
  saturated_ += other.saturated_;
  negative_ += other.negative_;
}

void LatencyHistogram::reset() noexcept { *this = LatencyHistogram{}; }

std::int64_t LatencyHistogram::bucket_lower(std::size_t i) noexcept {
  constexpr std::size_t kExact = std::size_t{1} << (kSubBucketBits + 1);
  if (i < kExact) return static_cast<std::int64_t>(i);
  const int shift = static_cast<int>(i >> kSubBucketBits) - 1;
  const std::size_t mantissa = i - (static_cast<std::size_t>(shift) << kSubBucketBits);
  return static_cast<std::int64_t>(mantissa) << shift;
}

std::int64_t LatencyHistogram::bucket_width(std::size_t i) noexcept {
  constexpr std::size_t kExact = std::size_t{1} << (kSubBucketBits + 1);
  if (i < kExact) return 1;
  const int shift = static_cast<int>(i >> kSubBucketBits) - 1;
  return std::int64_t{1} << shift;
}

std::int64_t LatencyHistogram::quantile(double q) const noexcept {
  if (count_ == 0) return 0;
  if (!(q > 0.0)) return min_;  // also catches NaN
  if (q >= 1.0) return max_;
  auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_)));
  if (rank < 1) rank = 1;
  if (rank > count_) rank = count_;
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < kBucketCount; ++i) {
    seen += counts_[i];
    if (seen >= rank) {
      std::int64_t v = bucket_lower(i) + bucket_width(i) / 2;
      if (v < min_) v = min_;
      if (v > max_) v = max_;
      return v;
    }
  }
  return max_;
}

LatencySummary LatencyHistogram::summary() const noexcept {
  LatencySummary s;
  s.count = count_;
  s.min = min();
  s.p50 = quantile(0.50);
  s.p99 = quantile(0.99);
  s.p999 = quantile(0.999);
  s.max = max();
  s.mean = mean();
  s.saturated = saturated_;
  return s;
}

void print_latency_header(std::FILE* out, int name_width) {
  std::fprintf(out, "%-*s %10s %10s %10s %10s %10s %10s %10s\n", name_width, "[us]", "count", "min", "p50", "p99",
               "p99.9", "max", "mean");
}

void print_latency_row(std::FILE* out, const char* name, const LatencySummary& s, int name_width) {
  auto us = [](std::int64_t ns) { return static_cast<double>(ns) / 1e3; };
  std::fprintf(out, "%-*s %10llu %10.2f %10.2f %10.2f %10.2f %10.2f %10.2f\n", name_width, name,
               static_cast<unsigned long long>(s.count), us(s.min), us(s.p50), us(s.p99), us(s.p999), us(s.max),
               s.mean / 1e3);
}

}  // namespace plv::platform
