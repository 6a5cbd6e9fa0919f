#pragma once
// Blocking wait for lock-free rings: an event count on a Linux futex (docs/platform.md).
//
// The rings stay wait-free; a consumer that would rather sleep than poll pairs its ring with a Wakeup:
//
//   producer:  if (ring.try_push(x)) wake.notify();        // a few ns when nobody sleeps
//   consumer:  pop_wait(ring, wake, &x, timeout_ns)         // pop, or sleep until notified / timeout
//
// Protocol (no lost wake-up): the consumer takes a ticket (the event counter), re-checks the ring, and
// sleeps only while the counter still equals its ticket; the kernel compares and sleeps atomically
// (FUTEX_WAIT). A producer that pushed after the ticket was taken has advanced the counter, so the
// wait returns at once. The counter increment and the waiter count are sequentially consistent, so a
// producer either sees the sleeping consumer (and calls FUTEX_WAKE) or its increment precedes the
// consumer's sleep (and the kernel's compare fails). Single consumer per Wakeup; any number of
// notifiers. No allocation; notify() makes a system call only when a consumer is asleep.
#include <atomic>
#include <cstdint>

#include "plv/platform/clock.hpp"

namespace plv::platform {

class Wakeup {
 public:
  Wakeup() = default;
  Wakeup(const Wakeup&) = delete;
  Wakeup& operator=(const Wakeup&) = delete;

  /// Producer side: call after publishing data (e.g. after a successful try_push).
  void notify() noexcept;

  /// Consumer side: the ticket to pass to wait(); take it BEFORE checking for data.
  std::uint32_t ticket() const noexcept { return events_.load(std::memory_order_seq_cst); }

  /// Sleeps until notify() has been called after ticket() returned `ticket`, or timeout_ns passed
  /// (relative, CLOCK_MONOTONIC; <= 0: do not sleep). Returns true if woken by an event (or an event
  /// had already happened), false on timeout. Spurious returns are possible: re-check the data.
  bool wait(std::uint32_t ticket, TimeNs timeout_ns) noexcept;

  /// As wait(), but until the absolute CLOCK_MONOTONIC time deadline_ns (FUTEX_WAIT_BITSET, whose
  /// timeout is absolute): no drift from converting to a relative timeout. Returns true if woken by an
  /// event (or one had already happened), false once the deadline has passed. Spurious returns are
  /// possible (EINTR): re-check the data and the clock.
  bool wait_until(std::uint32_t ticket, TimeNs deadline_ns) noexcept;

  std::uint64_t wakes_sent() const noexcept { return wakes_sent_.load(std::memory_order_relaxed); }

 private:
  std::atomic<std::uint32_t> events_{0};
  std::atomic<std::uint32_t> sleepers_{0};
  std::atomic<std::uint64_t> wakes_sent_{0};
};

/// Pops one element from an SPSC ring, sleeping on `wake` while the ring is empty, for at most
/// timeout_ns in total. Returns false on timeout.
template <typename Ring, typename T>
bool pop_wait(Ring& ring, Wakeup& wake, T* out, TimeNs timeout_ns) noexcept {
  const TimeNs deadline = Clock::now() + timeout_ns;
  for (;;) {
    const std::uint32_t t = wake.ticket();
    if (ring.try_pop(*out)) return true;
    const TimeNs left = deadline - Clock::now();
    if (left <= 0) return false;
    wake.wait(t, left);
  }
}

}  // namespace plv::platform
