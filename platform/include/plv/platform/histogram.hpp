#pragma once
// Fixed-memory latency histogram with log-linear buckets (the HdrHistogram layout, simplified).
//
// Values are int64 nanoseconds. With M = kSubBucketBits = 7:
//   - values below 2^(M+1) = 256 have a bucket each (exact);
//   - above, a value whose highest set bit is h falls in a bucket of width 2^(h-M), i.e. every
//     power-of-two range [2^h, 2^(h+1)) is split into 2^M = 128 equal buckets.
// A bucket's width is at most 2^-M of its lower bound, and quantiles report the bucket midpoint
// (clamped to the exact min/max), so a reported quantile q_hat of an exact value x satisfies
//   |q_hat - x| <= x * 2^-(M+1) = x / 256   (relative error <= 0.39 %).
// Values >= 2^kMaxBits ns (68.7 s) land in the top bucket and are counted as saturated; negative
// values (a clock that went backwards would produce them) are recorded as 0 and counted.
//
// record() is O(1), allocation-free, lock-free and not thread-safe: one histogram per recording thread,
// merged (merge()) when the threads are quiescent. The object is ~30 KiB; keep it in static storage or
// in an owner allocated at start-up, not on a small real-time thread stack.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>

namespace plv::platform {

struct LatencySummary {
  std::uint64_t count = 0;
  std::int64_t min = 0;
  std::int64_t p50 = 0;
  std::int64_t p99 = 0;
  std::int64_t p999 = 0;
  std::int64_t max = 0;
  double mean = 0.0;
  std::uint64_t saturated = 0;
};

class LatencyHistogram {
 public:
  static constexpr int kSubBucketBits = 7;
  static constexpr int kMaxBits = 36;
  static constexpr std::int64_t kMaxTrackable = (std::int64_t{1} << kMaxBits) - 1;
  static constexpr std::size_t kBucketCount = static_cast<std::size_t>(kMaxBits - kSubBucketBits + 1) << kSubBucketBits;
  /// Bound on |reported quantile - exact quantile| / exact quantile, for exact values <= kMaxTrackable.
  static constexpr double kMaxRelativeError = 1.0 / static_cast<double>(1 << (kSubBucketBits + 1));

  LatencyHistogram() = default;

  void record(std::int64_t value_ns) noexcept {
    if (value_ns < 0) {
      ++negative_;
      value_ns = 0;
    }
    if (count_ == 0 || value_ns < min_) min_ = value_ns;
    if (count_ == 0 || value_ns > max_) max_ = value_ns;
    if (value_ns > kMaxTrackable) ++saturated_;
    ++counts_[bucket_index(value_ns)];
    ++count_;
    sum_ += static_cast<double>(value_ns);
  }

  /// Adds other's samples (other is left unchanged).
  void merge(const LatencyHistogram& other) noexcept;
  void reset() noexcept;

  std::uint64_t count() const noexcept { return count_; }
  std::int64_t min() const noexcept { return count_ ? min_ : 0; }
  std::int64_t max() const noexcept { return count_ ? max_ : 0; }
  double mean() const noexcept { return count_ ? sum_ / static_cast<double>(count_) : 0.0; }
  std::uint64_t saturated() const noexcept { return saturated_; }
  std::uint64_t negative() const noexcept { return negative_; }

  /// Nearest-rank quantile, q in [0, 1]: the value of rank ceil(q * count) (rank >= 1) in sorted order,
  /// to within kMaxRelativeError. q <= 0 gives min(), q >= 1 gives max(); 0 for an empty histogram.
  std::int64_t quantile(double q) const noexcept;
  LatencySummary summary() const noexcept;

  static std::size_t bucket_index(std::int64_t v) noexcept {
    if (v < 0) v = 0;
    if (v > kMaxTrackable) v = kMaxTrackable;
    const auto u = static_cast<std::uint64_t>(v);
    if (u < (std::uint64_t{1} << (kSubBucketBits + 1))) return static_cast<std::size_t>(u);
    const int h = 63 - __builtin_clzll(u);
    const int shift = h - kSubBucketBits;
    return (static_cast<std::size_t>(shift) << kSubBucketBits) + static_cast<std::size_t>(u >> shift);
  }
  static std::int64_t bucket_lower(std::size_t i) noexcept;
  static std::int64_t bucket_width(std::size_t i) noexcept;

 private:
  std::array<std::uint64_t, kBucketCount> counts_{};
  std::uint64_t count_ = 0;
  std::int64_t min_ = 0;
  std::int64_t max_ = 0;
  double sum_ = 0.0;
  std::uint64_t saturated_ = 0;
  std::uint64_t negative_ = 0;
};

/// Prints the table header "name  count  min  p50  p99  p99.9  max  mean" (values in microseconds).
void print_latency_header(std::FILE* out, int name_width = 40);
/// Prints one table row for s, values in microseconds with 2 decimals.
void print_latency_row(std::FILE* out, const char* name, const LatencySummary& s, int name_width = 40);

}  // namespace plv::platform
