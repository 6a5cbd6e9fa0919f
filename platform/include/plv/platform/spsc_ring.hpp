#pragma once
// Single-producer single-consumer lock-free ring with a compile-time capacity (docs/platform.md).
//
// - Exactly one thread calls the producer functions (try_push) and exactly one the consumer functions
//   (try_pop, pop_batch, consume_batch, front-less peeks are not offered). Any thread may read stats().
// - Wait-free on both sides, no allocation, no system calls. Storage is inside the object: an owner
//   that needs a large ring keeps it in static storage or allocates the owner once at start-up.
// - Overflow policy: the producer never blocks and never overwrites unread data. A push into a full
//   ring is rejected, counted (stats().overflows, visible from any thread) and reported to the caller
//   through try_push's [[nodiscard]] bool. Nothing is ever lost silently.
//
// Memory ordering: the producer writes the slot, then publishes head with a release store; the
// consumer reads head with an acquire load before reading the slot, so the slot's contents happen-
// before its use. Symmetrically the consumer releases tail after it has finished reading a slot, and
// the producer acquires tail before it overwrites that slot. Indices are 64-bit counters that never
// wrap in practice (2^64 pushes), so full/empty is head - tail == Capacity / == 0 without a spare slot.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "plv/platform/cpu.hpp"

namespace plv::platform {

struct RingStats {
  std::uint64_t pushed = 0;     ///< accepted pushes
  std::uint64_t popped = 0;     ///< elements handed to the consumer
  std::uint64_t overflows = 0;  ///< pushes rejected because the ring was full
};

template <typename T, std::size_t Capacity>
class SpscRing {
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0, "SpscRing capacity must be a power of two >= 2");
  static_assert(std::is_default_constructible_v<T>, "SpscRing slots are default-constructed once");
  static_assert(std::is_nothrow_copy_assignable_v<T> || std::is_nothrow_move_assignable_v<T>,
                "SpscRing elements must be nothrow assignable (the hot path cannot throw)");

 public:
  using value_type = T;
  static constexpr std::size_t capacity() noexcept { return Capacity; }

  SpscRing() = default;
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  // ---- producer ----

  /// Appends v; returns false (and counts an overflow) if the ring is full.
  [[nodiscard]] bool try_push(const T& v) noexcept {
    return emplace_impl([&](T& slot) { slot = v; });
  }
  [[nodiscard]] bool try_push(T&& v) noexcept {
    return emplace_impl([&](T& slot) { slot = std::move(v); });
  }

  /// Appends by writing the slot in place: fill(T&) is called on the free slot (no temporary, no copy of
  /// T). Returns false (counted overflow) if the ring is full; fill is then not called.
  template <typename Fill>
  [[nodiscard]] bool try_push_with(Fill&& fill) noexcept {
    return emplace_impl(std::forward<Fill>(fill));
  }

  // ---- consumer ----

  /// Removes the oldest element into out; false if the ring is empty.
  [[nodiscard]] bool try_pop(T& out) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (available(tail, 1) == 0) return false;
    out = std::move(slots_[tail & kMask]);
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  /// Removes up to max elements into out[0..n) and releases them with one store; returns n.
  std::size_t pop_batch(T* out, std::size_t max) noexcept {
    return consume_batch([&](T& v) { *out++ = std::move(v); }, max);
  }

  /// Calls f(T&) on up to max oldest elements in place (zero copy), then releases their slots with one
  /// release store; returns how many were consumed. f must not call into this ring.
  template <typename F>
  std::size_t consume_batch(F&& f, std::size_t max) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    const std::size_t n = available(tail, max);
    for (std::size_t i = 0; i < n; ++i) f(slots_[(tail + i) & kMask]);
    if (n > 0) tail_.store(tail + n, std::memory_order_release);
    return n;
  }

  // ---- any thread ----

  /// Elements currently queued; exact on the consumer thread when the producer is idle, otherwise a
  /// snapshot that may already be stale.
  std::size_t size_approx() const noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_acquire);
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    return head >= tail ? static_cast<std::size_t>(head - tail) : 0;
  }

  RingStats stats() const noexcept {
    RingStats s;
    s.popped = tail_.load(std::memory_order_relaxed);
    s.pushed = head_.load(std::memory_order_relaxed);
    s.overflows = overflows_.load(std::memory_order_relaxed);
    return s;
  }
  std::uint64_t overflow_count() const noexcept { return overflows_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::uint64_t kMask = Capacity - 1;

  template <typename Fill>
  bool emplace_impl(Fill&& fill) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_cache_ >= Capacity) {
      tail_cache_ = tail_.load(std::memory_order_acquire);  // pairs with the consumer's release of tail
      if (head - tail_cache_ >= Capacity) {
        // Only the producer writes the counter: a plain load + store, no read-modify-write needed.
        overflows_.store(overflows_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
        return false;
      }
    }
    fill(slots_[head & kMask]);
    head_.store(head + 1, std::memory_order_release);  // publishes the slot to the consumer
    return true;
  }

  /// Consumer side: number of readable elements (at most max), refreshing the cached head if needed.
  std::size_t available(std::uint64_t tail, std::size_t max) noexcept {
    std::uint64_t n = head_cache_ - tail;
    if (n < max) {
      head_cache_ = head_.load(std::memory_order_acquire);  // pairs with the producer's release of head
      n = head_cache_ - tail;
    }
    return static_cast<std::size_t>(n < max ? n : max);
  }

  // Each index on its own line, and each side's private cache of the other's index on another: the
  // producer's hot writes never invalidate the line the consumer polls, and vice versa.
  alignas(kFalseSharingRange) std::atomic<std::uint64_t> head_{0};  // written by the producer
  alignas(kFalseSharingRange) std::uint64_t tail_cache_ = 0;        // producer-private
  std::atomic<std::uint64_t> overflows_{0};                         // written by the producer
  alignas(kFalseSharingRange) std::atomic<std::uint64_t> tail_{0};  // written by the consumer
  alignas(kFalseSharingRange) std::uint64_t head_cache_ = 0;        // consumer-private
  alignas(kFalseSharingRange) T slots_[Capacity]{};
};

}  // namespace plv::platform
