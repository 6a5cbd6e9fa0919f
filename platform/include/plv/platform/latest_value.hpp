#pragma once
// Latest-value channels: the newest value replaces the previous one; readers never see a torn value.
// Two variants (docs/platform.md has the memory-ordering argument for both):
//
// - SeqLockValue<T>: one writer, any number of readers. The writer never waits; a reader retries while
//   a write is in progress (a write is a few stores, so retries are rare and short). The payload lives
//   in std::atomic<uint64_t> words accessed with release stores / acquire loads, so there is no data
//   race in the C++ memory model (ThreadSanitizer-clean) and no standalone fence is needed (GCC's
//   -Wtsan rejects atomic_thread_fence under TSan). Correct on ARM's weaker model: stlr/ldar per word.
// - TripleBuffer<T>: one writer, one reader, both wait-free, T need not be trivially copyable, and the
//   writer can fill its buffer in place. Three slots; ownership moves by exchanging one atomic byte.
//
// Used for the pose output: the estimator publishes, control / logging read the latest pose.
#include <atomic>
#include <cstdint>
#include <cstring>
#include <thread>
#include <type_traits>

#include "plv/platform/cpu.hpp"

namespace plv::platform {

template <typename T>
class SeqLockValue {
  static_assert(std::is_trivially_copyable_v<T>, "SeqLockValue copies T word by word");

 public:
  static constexpr std::size_t kWords = (sizeof(T) + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);

  SeqLockValue() = default;
  SeqLockValue(const SeqLockValue&) = delete;
  SeqLockValue& operator=(const SeqLockValue&) = delete;

  /// Writer only (one thread). Wait-free.
  void store(const T& v) noexcept {
    std::uint64_t buf[kWords] = {};
    std::memcpy(buf, &v, sizeof(T));
    const std::uint64_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);  // odd: write in progress
    // Each word store is a release: it orders the odd sequence store above before it, so a reader that
    // acquires any word of this write also sees the sequence number at least odd-for-this-write.
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(buf[i], std::memory_order_release);
    seq_.store(s + 2, std::memory_order_release);  // even: write complete; publishes all words
  }

  /// One read attempt: true and out set if a consistent value was read; false if nothing has been
  /// written yet or a write overlapped (then retry). Never blocks; suitable for a real-time reader.
  bool try_load(T& out) const noexcept {
    const std::uint64_t s1 = seq_.load(std::memory_order_acquire);
    if (s1 == 0 || (s1 & 1U) != 0) return false;
    std::uint64_t buf[kWords];
    // Acquire loads: the sequence re-check below cannot move before them.
    for (std::size_t i = 0; i < kWords; ++i) buf[i] = words_[i].load(std::memory_order_acquire);
    const std::uint64_t s2 = seq_.load(std::memory_order_relaxed);
    if (s1 != s2) return false;
    std::memcpy(&out, buf, sizeof(T));
    return true;
  }

  /// Reads the latest value, retrying while a write overlaps (spins, then yields the CPU so that a
  /// preempted writer can finish). false only if nothing has ever been written.
  bool load(T& out) const noexcept {
    for (unsigned attempt = 0;; ++attempt) {
      if (try_load(out)) return true;
      if (seq_.load(std::memory_order_acquire) == 0) return false;
      if (attempt < 64) {
        cpu_relax();
      } else {
        std::this_thread::yield();
      }
    }
  }

  /// Number of completed writes (any thread).
  std::uint64_t version() const noexcept { return seq_.load(std::memory_order_acquire) / 2; }

 private:
  alignas(kFalseSharingRange) std::atomic<std::uint64_t> seq_{0};
  std::atomic<std::uint64_t> words_[kWords]{};
};

template <typename T>
class TripleBuffer {
  static_assert(std::is_default_constructible_v<T>, "TripleBuffer slots are default-constructed once");

 public:
  TripleBuffer() = default;
  TripleBuffer(const TripleBuffer&) = delete;
  TripleBuffer& operator=(const TripleBuffer&) = delete;

  // ---- writer ----
  /// The writer's private slot: fill it in place, then publish().
  T& write_buffer() noexcept { return slots_[back_].value; }
  /// Makes the write buffer the newest value and takes the previous middle slot as the next buffer.
  void publish() noexcept {
    // acq_rel: release publishes our writes to the slot; acquire makes the reader's last reads of the
    // slot we get back happen-before our next writes to it.
    const std::uint8_t old = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = static_cast<std::uint8_t>(old & kIndexMask);
  }
  void write(const T& v) noexcept(std::is_nothrow_copy_assignable_v<T>) {
    write_buffer() = v;
    publish();
  }

  // ---- reader ----
  /// Takes the newest published value if there is one; true if the read buffer changed.
  bool update() noexcept {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;  // hint only
    const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = static_cast<std::uint8_t>(old & kIndexMask);
    have_value_ = true;
    return true;
  }
  /// The reader's current slot (valid until the next update()).
  const T& read_buffer() const noexcept { return slots_[front_].value; }
  /// Latest value into out; false if nothing has been published yet.
  bool read(T& out) noexcept(std::is_nothrow_copy_assignable_v<T>) {
    update();
    if (!have_value_) return false;
    out = read_buffer();
    return true;
  }

 private:
  static constexpr std::uint8_t kIndexMask = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  struct alignas(kFalseSharingRange) Slot {
    T value{};
  };
  Slot slots_[3];
  alignas(kFalseSharingRange) std::atomic<std::uint8_t> middle_{1};
  alignas(kFalseSharingRange) std::uint8_t back_ = 0;   // writer-private
  alignas(kFalseSharingRange) std::uint8_t front_ = 2;  // reader-private
  bool have_value_ = false;                             // reader-private
};

}  // namespace plv::platform
