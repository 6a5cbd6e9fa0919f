#include "plv/platform/wakeup.hpp"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <ctime>

namespace plv::platform {

namespace {

// std::atomic<uint32_t> is a plain 32-bit word on Linux (always lock-free, same size and alignment),
// so its address is a valid futex word.
static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t), "futex word must be 32 bits");
static_assert(std::atomic<std::uint32_t>::is_always_lock_free, "futex word must be lock-free");

std::uint32_t* word(std::atomic<std::uint32_t>& a) noexcept { return reinterpret_cast<std::uint32_t*>(&a); }

long futex(std::uint32_t* addr, int op, std::uint32_t val, const timespec* timeout, std::uint32_t val3 = 0) noexcept {
  return syscall(SYS_futex, addr, op, val, timeout, nullptr, val3);
}

}  // namespace

void Wakeup::notify() noexcept {
  events_.fetch_add(1, std::memory_order_seq_cst);
  if (sleepers_.load(std::memory_order_seq_cst) != 0) {
    futex(word(events_), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr);
    wakes_sent_.fetch_add(1, std::memory_order_relaxed);
  }
}

bool Wakeup::wait(std::uint32_t ticket, TimeNs timeout_ns) noexcept {
  if (events_.load(std::memory_order_seq_cst) != ticket) return true;
  if (timeout_ns <= 0) return false;
  const timespec rel = to_timespec(timeout_ns);
  sleepers_.fetch_add(1, std::memory_order_seq_cst);
  // FUTEX_WAIT's timeout is relative (CLOCK_MONOTONIC). EAGAIN: the counter had already moved on.
  const long rc = futex(word(events_), FUTEX_WAIT_PRIVATE, ticket, &rel);
  const int err = rc == 0 ? 0 : errno;
  sleepers_.fetch_sub(1, std::memory_order_seq_cst);
  if (rc == 0 || err == EAGAIN) return true;
  if (err == EINTR) return events_.load(std::memory_order_seq_cst) != ticket;
  return false;  // ETIMEDOUT
}

bool Wakeup::wait_until(std::uint32_t ticket, TimeNs deadline_ns) noexcept {
  if (events_.load(std::memory_order_seq_cst) != ticket) return true;
  const timespec abs = to_timespec(deadline_ns);
  sleepers_.fetch_add(1, std::memory_order_seq_cst);
  // FUTEX_WAIT_BITSET with every bit set waits like FUTEX_WAIT (FUTEX_WAKE wakes it) but takes an
  // absolute timeout, on CLOCK_MONOTONIC since FUTEX_CLOCK_REALTIME is not set. A deadline already
  // passed returns ETIMEDOUT at once.
  const long rc = futex(word(events_), FUTEX_WAIT_BITSET_PRIVATE, ticket, &abs, FUTEX_BITSET_MATCH_ANY);
  const int err = rc == 0 ? 0 : errno;
  sleepers_.fetch_sub(1, std::memory_order_seq_cst);
  if (rc == 0 || err == EAGAIN) return true;
  if (err == EINTR) return events_.load(std::memory_order_seq_cst) != ticket;
  return false;  // ETIMEDOUT
}

}  // namespace plv::platform
