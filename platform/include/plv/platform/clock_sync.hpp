#pragma once
// Device clock -> host CLOCK_MONOTONIC (docs/drivers.md, "Clock synchronisation").
//
// A sensor stamps each sample with its own clock (a wrapping tick counter); the host stamps the
// sample when it arrives. One-way, so the arrival is the device time mapped to the host plus a
// transport delay that is never negative:
//     h_i = a + (1 + s) d_i + delay_i,   delay_i >= delay_min.
// Writing y_i = h_i - d_i, every point (d_i, y_i) lies on or above the line y = a + s d + delay_min.
// The minimum-delay estimate is the line below all points that is closest to them in the L1 sense
// (Moon, Skelly & Towsley, "Estimation and removal of clock skew from network delay measurements",
// INFOCOM 1999): it is the edge of the points' lower convex hull that spans the mean device time.
// Delay spikes only lift points, so they never move the line. A point far *below* the line (a bogus
// stamp) is rejected and counted; several in a row mean the device clock stepped (reset) and the
// estimator restarts.
//
// To cover many seconds with a fixed window, points are decimated: of each bucket of bucket_ns of
// device time only the point with the smallest y (least delay) enters the window. No allocation:
// the window lives inside the object.
#include <array>
#include <cstddef>
#include <cstdint>

#include "plv/platform/clock.hpp"

namespace plv::platform {

/// Extends a wrapping `bits`-bit device counter to a monotonic int64 count.
class CounterUnwrapper {
 public:
  /// bits in [2, 62].
  explicit CounterUnwrapper(int bits);

  /// Unwrapped value of `raw` (only its low `bits` bits are used). Without a hint a forward step of
  /// less than half the range is taken as forward, a larger one as a backward step (counted).
  std::int64_t unwrap(std::uint64_t raw);
  /// As unwrap(raw), but `expected_elapsed` (ticks since the previous call, e.g. from the host clock)
  /// picks the number of whole wraps, so gaps longer than one wrap period are resolved too.
  std::int64_t unwrap(std::uint64_t raw, std::int64_t expected_elapsed);

  void reset() { have_last_ = false; }
  std::uint64_t backward_steps() const { return backward_steps_; }
  std::int64_t modulus() const { return modulus_; }

 private:
  std::int64_t modulus_;
  std::uint64_t mask_;
  bool have_last_ = false;
  std::uint64_t last_raw_ = 0;
  std::int64_t last_value_ = 0;
  std::uint64_t backward_steps_ = 0;
};

struct ClockSyncConfig {
  std::size_t window = 256;                ///< hull points kept (<= ClockSync::kMaxWindow)
  TimeNs bucket_ns = 50 * kNsPerMs;        ///< device time per decimation bucket (0: keep every point)
  TimeNs min_span_ns = 2 * kNsPerS;        ///< device-time span before the skew is estimated
  double max_abs_skew = 1e-3;              ///< a fitted |skew| above this is rejected (1000 ppm)
  TimeNs outlier_below_ns = 2 * kNsPerMs;  ///< a point this far below the line is an outlier
  std::uint32_t reset_after_outliers = 8;  ///< device time backwards this many times in a row: reset
  std::uint32_t confirm_below_after = 3;   ///< this many points in a row far below the line: accepted
  std::uint32_t outlier_min_points = 16;   ///< no outlier test before this many points
  TimeNs known_min_delay_ns = 0;           ///< the transport's minimum delay, if known (subtracted)
};

struct ClockSyncStats {
  std::uint64_t accepted = 0;       ///< points used
  std::uint64_t outliers = 0;       ///< points far below the line (rejected)
  std::uint64_t floor_shifts = 0;   ///< runs of points below the line accepted as a new delay floor
  std::uint64_t non_monotonic = 0;  ///< device time not after the previous point (rejected)
  std::uint64_t resets = 0;         ///< restarts after a device clock step
  std::uint64_t skew_rejected = 0;  ///< fits whose skew exceeded max_abs_skew
};

/// Minimum-delay (lower convex hull) one-way clock synchronisation.
class ClockSync {
 public:
  static constexpr std::size_t kMaxWindow = 1024;

  explicit ClockSync(const ClockSyncConfig& config = {});

  /// Add one (device time, host arrival time) pair, both in ns. Returns false if the point was rejected
  /// (outlier or non-monotonic device time; counted in stats()).
  bool add(TimeNs device_ns, TimeNs host_ns);

  /// True once any point was accepted (an offset exists).
  bool has_offset() const { return have_model_; }
  /// True once the skew is estimated (points span min_span_ns).
  bool skew_estimated() const { return skew_estimated_; }

  /// Host time of an event the device stamped device_ns: the minimum-delay line minus
  /// known_min_delay_ns. Only meaningful when has_offset().
  TimeNs to_host(TimeNs device_ns) const;
  /// Fitted skew s (host per device minus one); 100 ppm is 1e-4.
  double skew() const { return skew_; }

  const ClockSyncStats& stats() const { return stats_; }
  /// Why the last add() returned false: an outlier (the device time itself may be fine: the arrival
  /// was implausibly early) or a device time that did not increase.
  enum class Rejection : std::uint8_t { kNone, kOutlier, kNonMonotonic };
  Rejection last_rejection() const { return last_rejection_; }
  void reset();

 private:
  struct Point {
    TimeNs d = 0;
    TimeNs y = 0;  // h - d
  };
  TimeNs line_host(TimeNs device_ns) const;  // host time on the minimum-delay line
  void push_window(const Point& p);
  void refit();
  std::size_t fit_count() const { return count_ + (have_pending_ ? 1 : 0); }
  const Point& fit_point(std::size_t i) const;

  ClockSyncConfig cfg_;
  ClockSyncStats stats_;
  std::array<Point, kMaxWindow> window_{};  // ring, oldest at head_
  std::array<std::uint32_t, kMaxWindow + 1> hull_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  bool have_pending_ = false;
  Point pending_{};  // least-delay point of the current bucket
  TimeNs bucket_start_ = 0;
  bool have_last_ = false;
  TimeNs last_d_ = 0;
  std::uint32_t below_run_ = 0;
  std::uint32_t backward_run_ = 0;
  Rejection last_rejection_ = Rejection::kNone;
  std::uint64_t accepted_since_reset_ = 0;

  bool have_model_ = false;
  bool skew_estimated_ = false;
  TimeNs ref_d_ = 0;  // model: host = ref_d_ + ref_y_ + (d - ref_d_) + skew_ (d - ref_d_)
  TimeNs ref_y_ = 0;
  double skew_ = 0.0;
};

}  // namespace plv::platform
