#include "plv/platform/clock_sync.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace plv::platform {

namespace {
std::int64_t floor_div(std::int64_t a, std::int64_t b) {  // b > 0
  std::int64_t q = a / b;
  if ((a % b) < 0) --q;
  return q;
}
}  // namespace

CounterUnwrapper::CounterUnwrapper(int bits) {
  const int b = std::clamp(bits, 2, 62);
  modulus_ = std::int64_t{1} << b;
  mask_ = static_cast<std::uint64_t>(modulus_) - 1U;
}

std::int64_t CounterUnwrapper::unwrap(std::uint64_t raw) {
  const std::uint64_t r = raw & mask_;
  if (!have_last_) {
    have_last_ = true;
    last_raw_ = r;
    last_value_ = static_cast<std::int64_t>(r);
    return last_value_;
  }
  const auto delta = static_cast<std::int64_t>((r - last_raw_) & mask_);
  if (delta <= static_cast<std::int64_t>(mask_ / 2U)) {
    last_value_ += delta;
  } else {
    last_value_ -= modulus_ - delta;
    ++backward_steps_;
  }
  last_raw_ = r;
  return last_value_;
}

std::int64_t CounterUnwrapper::unwrap(std::uint64_t raw, std::int64_t expected_elapsed) {
  if (!have_last_) return unwrap(raw);
  const std::uint64_t r = raw & mask_;
  const auto delta = static_cast<std::int64_t>((r - last_raw_) & mask_);
  // Whole wraps k so that delta + k * modulus is closest to the expected elapsed count.
  const std::int64_t limit = std::numeric_limits<std::int64_t>::max() / 4;
  const std::int64_t expected = std::clamp(expected_elapsed, -limit, limit);
  const std::int64_t k = floor_div(expected - delta + modulus_ / 2, modulus_);
  const std::int64_t step = delta + k * modulus_;
  if (step < 0) ++backward_steps_;
  last_value_ += step;
  last_raw_ = r;
  return last_value_;
}

ClockSync::ClockSync(const ClockSyncConfig& config) : cfg_(config) {
  cfg_.window = std::clamp<std::size_t>(cfg_.window, 2, kMaxWindow);
  cfg_.bucket_ns = std::max<TimeNs>(cfg_.bucket_ns, 0);
  cfg_.max_abs_skew = std::fabs(cfg_.max_abs_skew);
  cfg_.reset_after_outliers = std::max<std::uint32_t>(cfg_.reset_after_outliers, 1);
  cfg_.confirm_below_after = std::max<std::uint32_t>(cfg_.confirm_below_after, 1);
}

void ClockSync::reset() {
  head_ = 0;
  count_ = 0;
  have_pending_ = false;
  have_last_ = false;
  below_run_ = 0;
  backward_run_ = 0;
  accepted_since_reset_ = 0;
  have_model_ = false;
  skew_estimated_ = false;
  skew_ = 0.0;
}

TimeNs ClockSync::line_host(TimeNs device_ns) const {
  const TimeNs dx = device_ns - ref_d_;
  return device_ns + ref_y_ + static_cast<TimeNs>(std::llround(skew_ * static_cast<double>(dx)));
}

TimeNs ClockSync::to_host(TimeNs device_ns) const { return line_host(device_ns) - cfg_.known_min_delay_ns; }

const ClockSync::Point& ClockSync::fit_point(std::size_t i) const {
  if (i < count_) return window_[(head_ + i) % cfg_.window];
  return pending_;
}

void ClockSync::push_window(const Point& p) {
  if (count_ < cfg_.window) {
    window_[(head_ + count_) % cfg_.window] = p;
    ++count_;
  } else {
    window_[head_] = p;
    head_ = (head_ + 1) % cfg_.window;
  }
}

bool ClockSync::add(TimeNs device_ns, TimeNs host_ns) {
  last_rejection_ = Rejection::kNone;
  TimeNs y = 0;
  if (__builtin_sub_overflow(host_ns, device_ns, &y)) {
    ++stats_.outliers;
    last_rejection_ = Rejection::kOutlier;
    return false;
  }
  // Device time going backwards: a run of reset_after_outliers such points means the device clock
  // stepped (reset, counter reload), and the estimator restarts from the newest point.
  if (have_last_ && device_ns <= last_d_) {
    ++stats_.non_monotonic;
    last_rejection_ = Rejection::kNonMonotonic;
    below_run_ = 0;
    if (++backward_run_ < cfg_.reset_after_outliers) return false;
    reset();
    ++stats_.resets;
  } else if (have_model_ && accepted_since_reset_ >= cfg_.outlier_min_points &&
             host_ns < line_host(device_ns) - cfg_.outlier_below_ns) {
    // Far earlier than the minimum-delay line allows: an isolated point is a bogus stamp; a run of
    // confirm_below_after of them means the line sat too high (it rested on delayed points) or the
    // device clock jumped ahead, and the newest point is taken.
    ++stats_.outliers;
    if (++below_run_ < cfg_.confirm_below_after) {
      last_rejection_ = Rejection::kOutlier;
      return false;
    }
    ++stats_.floor_shifts;
  }
  below_run_ = 0;
  backward_run_ = 0;
  have_last_ = true;
  last_d_ = device_ns;
  ++stats_.accepted;
  ++accepted_since_reset_;

  const Point p{device_ns, y};
  if (cfg_.bucket_ns == 0) {
    push_window(p);
  } else if (!have_pending_) {
    pending_ = p;
    bucket_start_ = device_ns;
    have_pending_ = true;
  } else if (device_ns - bucket_start_ >= cfg_.bucket_ns) {
    push_window(pending_);
    pending_ = p;
    bucket_start_ = device_ns;
  } else if (p.y < pending_.y) {
    pending_ = p;
  }
  refit();
  return true;
}

void ClockSync::refit() {
  const std::size_t n = fit_count();
  if (n == 0) return;
  const Point& p0 = fit_point(0);
  auto px = [&](std::size_t i) { return static_cast<double>(fit_point(i).d - p0.d); };
  auto py = [&](std::size_t i) { return static_cast<double>(fit_point(i).y - p0.y); };

  double slope = skew_estimated_ ? skew_ : 0.0;
  double intercept = 0.0;
  bool fitted = false;
  const double span = px(n - 1);
  if (n >= 2 && span >= static_cast<double>(cfg_.min_span_ns)) {
    // Lower convex hull (Andrew's monotone chain; device times strictly increase).
    std::size_t h = 0;
    double mean_x = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double xi = px(i);
      const double yi = py(i);
      mean_x += xi;
      while (h >= 2) {
        const std::size_t o = hull_[h - 2];
        const std::size_t a = hull_[h - 1];
        const double cross = (px(a) - px(o)) * (yi - py(o)) - (py(a) - py(o)) * (xi - px(o));
        if (cross > 0.0) break;
        --h;
      }
      hull_[h++] = static_cast<std::uint32_t>(i);
    }
    mean_x /= static_cast<double>(n);
    // The L1-closest supporting line is the hull edge spanning the mean device time.
    for (std::size_t j = 0; j + 1 < h; ++j) {
      const double xa = px(hull_[j]);
      const double xb = px(hull_[j + 1]);
      if (mean_x <= xb || j + 2 == h) {
        const double s = (py(hull_[j + 1]) - py(hull_[j])) / (xb - xa);
        if (std::fabs(s) <= cfg_.max_abs_skew) {
          slope = s;
          intercept = py(hull_[j]) - s * xa;
          fitted = true;
        } else {
          ++stats_.skew_rejected;
        }
        break;
      }
    }
  }
  if (!fitted) {
    // Offset only (too short a span, or an implausible skew): the lowest line of the kept slope.
    intercept = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) intercept = std::min(intercept, py(i) - slope * px(i));
  }
  skew_estimated_ = skew_estimated_ || fitted;
  skew_ = slope;
  ref_d_ = p0.d;
  ref_y_ = p0.y + static_cast<TimeNs>(std::llround(intercept));
  have_model_ = true;
}

}  // namespace plv::platform
