#include "plv/platform/fixed_rate_loop.hpp"

#include <cerrno>
#include <cmath>

namespace plv::platform {

void MonotonicTimeSource::sleep_until(TimeNs deadline) noexcept {
  const timespec ts = to_timespec(deadline);
  // Absolute sleep: an interrupted sleep is simply restarted with the same deadline.
  while (clock_nanosleep(Clock::kId, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

void MonotonicTimeSource::sleep_until_or(TimeNs deadline, Wakeup& wake, std::uint32_t ticket) noexcept {
  wake.wait_until(ticket, deadline);  // an event, the deadline, or EINTR: the loop re-reads the clock
}

TimeSource& system_time_source() noexcept {
  static MonotonicTimeSource source;
  return source;
}

namespace {
constexpr double kDefaultRateHz = 200.0;
bool rate_ok(double hz) { return std::isfinite(hz) && hz > 0.0 && hz <= 1e6; }
bool config_ok(const LoopConfig& c) { return c.period_ns > 0 ? c.period_ns >= kNsPerUs : rate_ok(c.rate_hz); }
TimeNs period_for(const LoopConfig& c) {
  if (!config_ok(c)) return static_cast<TimeNs>(std::llround(1e9 / kDefaultRateHz));
  return c.period_ns > 0 ? c.period_ns : static_cast<TimeNs>(std::llround(1e9 / c.rate_hz));
}
}  // namespace

FixedRateLoop::FixedRateLoop(const LoopConfig& config, TimeSource& time, LatencyHistogram* wake_latency) noexcept
    : time_(&time), wake_hist_(wake_latency), period_ns_(period_for(config)), config_valid_(config_ok(config)) {}

void FixedRateLoop::start() noexcept {
  deadline_ = time_->now() + period_ns_;
  index_ = 0;
  started_ = true;
}

Tick FixedRateLoop::wait_next() noexcept {
  if (!started_) start();
  time_->sleep_until(deadline_);
  Tick t;
  t.index = index_;
  t.deadline_ns = deadline_;
  t.wake_ns = time_->now();
  record_wake(t.wake_ns - deadline_);
  return t;
}

bool FixedRateLoop::wait_next_or(Wakeup& wake, std::uint32_t ticket, Tick* tick) noexcept {
  if (!started_) start();
  Tick t;
  t.index = index_;
  t.deadline_ns = deadline_;
  const TimeNs before = time_->now();
  if (before >= deadline_) {  // busy past the deadline before sleeping: late start, not a timer sample
    bump(late_starts_);
    t.wake_ns = before;
    *tick = t;
    return true;
  }
  time_->sleep_until_or(deadline_, wake, ticket);
  const TimeNs now = time_->now();
  if (now < deadline_) {  // an event (or a spurious return) before the deadline: no tick
    bump(early_);
    return false;
  }
  t.wake_ns = now;
  record_wake(now - deadline_);
  *tick = t;
  return true;
}

void FixedRateLoop::record_wake(TimeNs lat) noexcept {
  if (wake_hist_ != nullptr) wake_hist_->record(lat);
  if (lat > max_wake_.load(std::memory_order_relaxed)) max_wake_.store(lat, std::memory_order_relaxed);
}

void FixedRateLoop::end_tick() noexcept {
  const TimeNs end = time_->now();
  const TimeNs late = end - deadline_;
  if (late > max_tick_.load(std::memory_order_relaxed)) max_tick_.store(late, std::memory_order_relaxed);
  // Deadlines deadline_ + j * period (j >= 1) strictly before `end` have passed while this tick ran.
  const std::uint64_t missed = late > 0 ? static_cast<std::uint64_t>((late - 1) / period_ns_) : 0;
  if (missed > 0) {
    bump(overruns_);
    bump(missed_, missed);
  }
  index_ += missed + 1;
  deadline_ += static_cast<TimeNs>(missed + 1) * period_ns_;
  bump(ticks_);
}

LoopStats FixedRateLoop::stats() const noexcept {
  LoopStats s;
  s.ticks = ticks_.load(std::memory_order_relaxed);
  s.overruns = overruns_.load(std::memory_order_relaxed);
  s.missed_deadlines = missed_.load(std::memory_order_relaxed);
  s.early_wakes = early_.load(std::memory_order_relaxed);
  s.late_starts = late_starts_.load(std::memory_order_relaxed);
  s.max_wake_latency_ns = max_wake_.load(std::memory_order_relaxed);
  s.max_tick_ns = max_tick_.load(std::memory_order_relaxed);
  return s;
}

}  // namespace plv::platform
