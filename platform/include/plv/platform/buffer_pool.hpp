#pragma once
// A fixed pool of image buffers handed between one producer (camera driver / replay) and one consumer
// (front end) by index: a frame is written once, into pool memory, and the consumer reads that same
// memory. Nothing on the way copies pixels; only a small FrameInfo travels through a ring.
//
//   producer: idx = acquire(); write data(idx); publish({idx, stamp, ...})
//   consumer: try_take(info); read data(info.index); release(info.index)
//
// Two SpscRings carry indices: `ready_` (producer -> consumer) and `free_` (consumer -> producer). Both
// have room for every buffer, so they can never overflow; a pool with no free buffer makes acquire()
// fail, which is counted (stats().starved) and reported to the caller. Each buffer also has an atomic
// owner state, so a publish of a buffer the producer does not hold, or a double release, is rejected
// and counted (stats().misuse) instead of corrupting the hand-over.
//
// Memory is allocated once in the constructor (64-byte aligned, every buffer zero-filled so its pages
// are faulted in before the real-time phase); no allocation afterwards.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <new>

#include "plv/platform/clock.hpp"
#include "plv/platform/spsc_ring.hpp"

namespace plv::platform {

/// What travels with a buffer index through the ready ring.
struct FrameInfo {
  std::int32_t index = -1;     ///< pool buffer holding the pixels
  std::uint32_t width = 0;     ///< pixels
  std::uint32_t height = 0;    ///< rows
  std::uint32_t stride = 0;    ///< bytes per row
  std::uint32_t bytes = 0;     ///< bytes written into the buffer
  std::uint32_t format = 0;    ///< producer-defined pixel format code (e.g. a V4L2 fourcc)
  std::uint64_t sequence = 0;  ///< producer's frame counter (gaps reveal dropped frames)
  TimeNs t_ns = 0;             ///< exposure time stamp, plv time
};

struct PoolStats {
  std::uint64_t acquired = 0;   ///< successful acquire()
  std::uint64_t starved = 0;    ///< acquire() that found no free buffer (the producer must drop the frame)
  std::uint64_t published = 0;  ///< frames handed to the consumer
  std::uint64_t taken = 0;      ///< frames the consumer took
  std::uint64_t released = 0;   ///< buffers returned to the pool
  std::uint64_t misuse = 0;     ///< rejected publish / release of a buffer not held by the caller
};

template <std::size_t N>
class ImagePool {
  static_assert(N >= 1 && N <= 1024, "ImagePool holds 1..1024 buffers");
  static constexpr std::size_t ring_capacity() {
    std::size_t c = 2;
    while (c < N) c *= 2;
    return c;
  }

 public:
  static constexpr std::size_t kBuffers = N;
  static constexpr std::size_t kAlignment = 64;

  /// Allocates N buffers of buffer_bytes each (rounded up to 64 bytes) and zero-fills them.
  explicit ImagePool(std::size_t buffer_bytes)
      : buffer_bytes_(buffer_bytes),
        stride_((buffer_bytes + kAlignment - 1) / kAlignment * kAlignment),
        storage_(static_cast<std::uint8_t*>(
            ::operator new (stride_* N == 0 ? kAlignment : stride_ * N, std::align_val_t{kAlignment}))) {
    std::memset(storage_.get(), 0, stride_ * N);
    for (std::size_t i = 0; i < N; ++i) {
      state_[i].store(kFree, std::memory_order_relaxed);
      const bool ok = free_.try_push(static_cast<std::int32_t>(i));
      (void)ok;  // cannot fail: the ring holds at least N
    }
  }
  ImagePool(const ImagePool&) = delete;
  ImagePool& operator=(const ImagePool&) = delete;

  std::size_t buffer_bytes() const noexcept { return buffer_bytes_; }

  // ---- producer ----

  /// A free buffer's index for the producer to fill, or -1 if all buffers are in use (counted).
  std::int32_t acquire() noexcept {
    std::int32_t idx = -1;
    if (!free_.try_pop(idx)) {
      starved_.fetch_add(1, std::memory_order_relaxed);
      return -1;
    }
    state_[idx].store(kProducer, std::memory_order_relaxed);  // ordering comes from the free ring
    acquired_.fetch_add(1, std::memory_order_relaxed);
    return idx;
  }

  /// Hands the filled buffer info.index to the consumer. false (counted as misuse) if the producer does
  /// not hold that buffer.
  bool publish(const FrameInfo& info) noexcept {
    if (!transition(info.index, kProducer, kQueued)) return false;
    if (!ready_.try_push(info)) {  // impossible by construction (ready_ holds every buffer); never silent
      state_[info.index].store(kProducer, std::memory_order_relaxed);
      misuse_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    published_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }

  // ---- consumer ----

  /// The oldest published frame, if any. The consumer owns info.index until release().
  bool try_take(FrameInfo& info) noexcept {
    if (!ready_.try_pop(info)) return false;
    state_[info.index].store(kConsumer, std::memory_order_relaxed);
    taken_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }

  /// Returns a buffer to the pool. false (counted as misuse) if the consumer does not hold it, e.g. a
  /// double release.
  bool release(std::int32_t index) noexcept {
    if (!transition(index, kConsumer, kFree)) return false;
    if (!free_.try_push(index)) {  // impossible by construction
      state_[index].store(kConsumer, std::memory_order_relaxed);
      misuse_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    released_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }

  // ---- either side (the holder of the index) ----

  std::uint8_t* data(std::int32_t index) noexcept { return storage_.get() + static_cast<std::size_t>(index) * stride_; }
  const std::uint8_t* data(std::int32_t index) const noexcept {
    return storage_.get() + static_cast<std::size_t>(index) * stride_;
  }

  PoolStats stats() const noexcept {
    PoolStats s;
    s.acquired = acquired_.load(std::memory_order_relaxed);
    s.starved = starved_.load(std::memory_order_relaxed);
    s.published = published_.load(std::memory_order_relaxed);
    s.taken = taken_.load(std::memory_order_relaxed);
    s.released = released_.load(std::memory_order_relaxed);
    s.misuse = misuse_.load(std::memory_order_relaxed);
    return s;
  }

 private:
  enum : std::uint8_t { kFree = 0, kProducer = 1, kQueued = 2, kConsumer = 3 };

  bool transition(std::int32_t index, std::uint8_t from, std::uint8_t to) noexcept {
    if (index < 0 || static_cast<std::size_t>(index) >= N) {
      misuse_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    std::uint8_t expected = from;
    if (!state_[index].compare_exchange_strong(expected, to, std::memory_order_relaxed)) {
      misuse_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    return true;
  }

  struct AlignedDelete {
    void operator()(std::uint8_t* p) const noexcept { ::operator delete (p, std::align_val_t{kAlignment}); }
  };

  std::size_t buffer_bytes_;
  std::size_t stride_;
  std::unique_ptr<std::uint8_t, AlignedDelete> storage_;
  std::atomic<std::uint8_t> state_[N]{};
  SpscRing<FrameInfo, ring_capacity()> ready_;
  SpscRing<std::int32_t, ring_capacity()> free_;
  alignas(kFalseSharingRange) std::atomic<std::uint64_t> acquired_{0};
  std::atomic<std::uint64_t> starved_{0};
  std::atomic<std::uint64_t> published_{0};
  alignas(kFalseSharingRange) std::atomic<std::uint64_t> taken_{0};
  std::atomic<std::uint64_t> released_{0};
  std::atomic<std::uint64_t> misuse_{0};
};

}  // namespace plv::platform
