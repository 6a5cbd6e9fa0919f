#pragma once
// Fixed-rate loop on absolute deadlines: deadline_k = start + k * period, slept on with
// clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME), so the rate never drifts with the body's duration.
//
// Overrun policy (skip, keep phase): a tick whose body ends after the next deadline is an overrun.
// The deadlines that passed meanwhile are counted as missed and skipped; the next tick runs at the
// first deadline not yet passed, still on the original grid. No burst of catch-up ticks follows.
//
// Waking early (wait_next_or): between deadlines the loop can sleep on a Wakeup instead, so an event
// (e.g. a measurement packet) is handled at once rather than at the next tick. An early wake is not a
// tick: the grid, the tick indices and the overrun accounting are unchanged, and it is no wake-up
// latency sample (only a sleep that reached its deadline is). See docs/platform.md.
//
// Time is injectable (TimeSource): tests drive the accounting with a scripted clock; production uses
// system_time_source(). No allocation: the loop holds counters and an optional histogram pointer.
#include <atomic>
#include <cstdint>

#include "plv/platform/clock.hpp"
#include "plv/platform/histogram.hpp"
#include "plv/platform/wakeup.hpp"

namespace plv::platform {

/// Where the loop reads time and how it sleeps. now() must be monotonic; sleep_until(t) must not
/// return before t (it may return later: that is the wake-up latency the loop measures).
class TimeSource {
 public:
  virtual ~TimeSource() = default;
  virtual TimeNs now() noexcept = 0;
  virtual void sleep_until(TimeNs deadline) noexcept = 0;
  /// Sleeps until deadline, or until `wake` has had an event since `ticket` was taken, whichever is
  /// first; may also return early for no reason (callers re-read now()). The default, for a source
  /// that cannot sleep on a Wakeup, returns at once if the event already happened and otherwise sleeps
  /// to the deadline (no early wake).
  virtual void sleep_until_or(TimeNs deadline, Wakeup& wake, std::uint32_t ticket) noexcept {
    if (wake.ticket() != ticket) return;
    sleep_until(deadline);
  }
};

/// Clock::now() and clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME), retried on EINTR; sleep_until_or
/// is Wakeup::wait_until (a futex wait with an absolute CLOCK_MONOTONIC timeout).
class MonotonicTimeSource final : public TimeSource {
 public:
  TimeNs now() noexcept override { return Clock::now(); }
  void sleep_until(TimeNs deadline) noexcept override;
  void sleep_until_or(TimeNs deadline, Wakeup& wake, std::uint32_t ticket) noexcept override;
};
TimeSource& system_time_source() noexcept;

struct LoopConfig {
  double rate_hz = 200.0;  ///< ticks per second; must be in (0, 1e6]
  TimeNs period_ns = 0;    ///< if > 0, the period directly (overrides rate_hz); must be >= 1 us
};

struct LoopStats {
  std::uint64_t ticks = 0;             ///< completed ticks (body ran)
  std::uint64_t overruns = 0;          ///< ticks that ended after the next deadline
  std::uint64_t missed_deadlines = 0;  ///< deadlines skipped because of overruns (no tick ran for them)
  std::uint64_t early_wakes = 0;       ///< wait_next_or() returns before the deadline (no tick)
  std::uint64_t late_starts = 0;       ///< ticks whose deadline had passed before the loop slept
  TimeNs max_wake_latency_ns = 0;      ///< worst wake-up minus deadline (sleeps that reached it)
  TimeNs max_tick_ns = 0;              ///< worst end of body minus deadline (wake latency + body)
};

struct Tick {
  std::uint64_t index = 0;  ///< deadline number on the grid (gaps = missed deadlines)
  TimeNs deadline_ns = 0;
  TimeNs wake_ns = 0;
  TimeNs wake_latency_ns() const noexcept { return wake_ns - deadline_ns; }
};

class FixedRateLoop {
 public:
  /// wake_latency (optional, not owned): every tick's wake-up latency is recorded into it.
  explicit FixedRateLoop(const LoopConfig& config = {}, TimeSource& time = system_time_source(),
                         LatencyHistogram* wake_latency = nullptr) noexcept;

  /// false if the configured rate / period was out of range; the loop then runs at the default 200 Hz.
  bool config_valid() const noexcept { return config_valid_; }
  TimeNs period_ns() const noexcept { return period_ns_; }

  /// Sets the grid: the first deadline is one period from now. Called by wait_next() if not yet done.
  void start() noexcept;
  /// Sleeps until the current deadline and returns the tick to run.
  Tick wait_next() noexcept;
  /// Sleeps until the current deadline or until `wake` has had an event since `ticket` (take the ticket
  /// BEFORE checking for the event's data). true: the deadline is reached, *tick is the tick to run
  /// (then call end_tick()). false: an early wake, before the deadline; no tick started, nothing is
  /// recorded but early_wakes: handle the event and call again. If the deadline had already passed
  /// before the loop slept (the caller was busy between ticks), the tick starts at once as a late start:
  /// counted in late_starts, not a wake-up latency sample; end_tick() still counts an overrun if the
  /// next deadline passes too.
  bool wait_next_or(Wakeup& wake, std::uint32_t ticket, Tick* tick) noexcept;
  /// Ends the tick started by the last wait_next() / wait_next_or(): overrun accounting, advances the
  /// deadline.
  void end_tick() noexcept;

  /// Runs body(const Tick&) once per period until stop is set or max_ticks (0 = unlimited) ran.
  template <typename Body>
  void run(Body&& body, const std::atomic<bool>& stop, std::uint64_t max_ticks = 0) {
    for (std::uint64_t n = 0; (max_ticks == 0 || n < max_ticks) && !stop.load(std::memory_order_relaxed); ++n) {
      const Tick t = wait_next();
      body(t);
      end_tick();
    }
  }

  /// Counters; safe to read from any thread (each field is individually consistent).
  LoopStats stats() const noexcept;

 private:
  void record_wake(TimeNs latency) noexcept;
  static void bump(std::atomic<std::uint64_t>& c, std::uint64_t by = 1) noexcept {
    c.store(c.load(std::memory_order_relaxed) + by, std::memory_order_relaxed);  // single writer
  }

  TimeSource* time_;
  LatencyHistogram* wake_hist_;
  TimeNs period_ns_;
  bool config_valid_;
  bool started_ = false;
  std::uint64_t index_ = 0;
  TimeNs deadline_ = 0;
  std::atomic<std::uint64_t> ticks_{0};
  std::atomic<std::uint64_t> overruns_{0};
  std::atomic<std::uint64_t> missed_{0};
  std::atomic<std::uint64_t> early_{0};
  std::atomic<std::uint64_t> late_starts_{0};
  std::atomic<TimeNs> max_wake_{0};
  std::atomic<TimeNs> max_tick_{0};
};

}  // namespace plv::platform
