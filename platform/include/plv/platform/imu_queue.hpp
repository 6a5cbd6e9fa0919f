#pragma once
// A fixed-capacity FIFO of IMU samples and the one ordering rule both the threaded pipeline and the
// single-threaded replay use between IMU samples and a frame at t_k (docs/platform.md):
//
//   deliver_through(t_k, f): f(s) for every queued sample with s.t < t_k, then for the first sample
//   with s.t >= t_k (a sample exactly at t_k, or the one after it so the receiver can interpolate at
//   t_k), and nothing after it.
//
// A frame can be processed once covers(t_k) (a sample at or after t_k is queued) or the IMU stream has
// ended. With an IMU synchronised to the camera (a sample at every frame stamp, as in EuRoC) a frame
// needs no sample after its stamp, so it does not wait one IMU period for it. Because the rule depends only on
// timestamps, never on when samples or frames arrived, the estimator sees the same sequence of calls however the
// threads are scheduled.
//
// Early delivery (a full queue never refuses a sample; docs/platform.md, "Early delivery"). The samples
// the next frame k will receive are a prefix of the queue, and that prefix is known in two cases:
//   deliver_before(b, f): b <= t_k is known (the frame, or a bound on it, is held): every leading sample
//     with s.t < b is in the prefix (deliver_through(t_k) would hand it over before the first sample
//     >= t_k), so it can go to f now.
//   deliver_oldest(f): t_k is unknown (no frame yet): deliver_through always hands over the oldest queued
//     sample, so the first early one since the last frame is exact; each further one is exact if the
//     previous early one is older than t_k. deliver_through(t_k) checks that when t_k is known and
//     counts a frame for which it did not hold (misordered()); if the last early one was at or after t_k
//     it was this frame's cover and nothing more is delivered.
// Either way the engine sees the same calls in the same order as without early delivery.
#include <array>
#include <cstddef>
#include <cstdint>

#include "plv/platform/sensor_source.hpp"

namespace plv::platform {

template <std::size_t Capacity>
class ImuQueue {
 public:
  bool full() const noexcept { return size_ == Capacity; }
  bool empty() const noexcept { return size_ == 0; }
  std::size_t size() const noexcept { return size_; }
  static constexpr std::size_t capacity() noexcept { return Capacity; }

  /// false if full (the caller makes room first: deliver_before / deliver_oldest).
  bool push(const ImuSample& s) noexcept {
    if (full()) return false;
    buf_[(head_ + size_) % Capacity] = s;
    ++size_;
    return true;
  }
  const ImuSample& at(std::size_t i) const noexcept { return buf_[(head_ + i) % Capacity]; }
  const ImuSample& front() const noexcept { return at(0); }
  const ImuSample& back() const noexcept { return at(size_ - 1); }

  /// The frame at t has its IMU: a sample at or after t is queued, or was already delivered early.
  bool covers(TimeNs t) const noexcept {
    return (size_ > 0 && back().t_ns >= t) || (early_since_frame_ > 0 && early_last_ >= t);
  }

  template <typename F>
  void deliver_through(TimeNs t, F&& f) noexcept {
    if (early_since_frame_ > 0) {
      if (early_since_frame_ > 1 && early_max_before_last_ >= t) ++misordered_;
      const bool cover_went_early = early_last_ >= t;
      early_since_frame_ = 0;
      if (cover_went_early) return;
      // The previous delivered sample (the last early one) is older than t: go on as the rule does.
    }
    while (size_ > 0) {
      const ImuSample s = pop();
      f(s);
      if (s.t_ns >= t) break;
    }
  }

  /// Delivers the leading samples older than b, where b is at most the next frame's stamp; returns how
  /// many. Nothing if an earlier early sample was already at or after b (it may be that frame's cover).
  template <typename F>
  std::size_t deliver_before(TimeNs b, F&& f) noexcept {
    if (early_since_frame_ > 0 && early_last_ >= b) return 0;
    std::size_t n = 0;
    while (size_ > 0 && front().t_ns < b) {
      deliver_early(f);
      ++n;
    }
    return n;
  }

  /// Delivers the oldest sample before the next frame's stamp is known; false if empty.
  template <typename F>
  bool deliver_oldest(F&& f) noexcept {
    if (size_ == 0) return false;
    deliver_early(f);
    return true;
  }

  /// Samples handed over by deliver_before / deliver_oldest, in total.
  std::uint64_t delivered_early() const noexcept { return delivered_early_; }
  /// Frames before which deliver_oldest had handed over a sample after the frame's cover (the frame was
  /// stamped before IMU samples a full queue had already released).
  std::uint64_t misordered() const noexcept { return misordered_; }

  /// Copies the queued samples, oldest first, into out[0..max); returns how many.
  std::size_t copy_to(ImuSample* out, std::size_t max) const noexcept {
    const std::size_t n = size_ < max ? size_ : max;
    for (std::size_t i = 0; i < n; ++i) out[i] = at(i);
    return n;
  }

 private:
  ImuSample pop() noexcept {
    const ImuSample s = buf_[head_];
    head_ = (head_ + 1) % Capacity;
    --size_;
    return s;
  }
  template <typename F>
  void deliver_early(F& f) noexcept {
    const ImuSample s = pop();
    if (early_since_frame_ > 0 && (early_since_frame_ == 1 || early_last_ > early_max_before_last_)) {
      early_max_before_last_ = early_last_;
    }
    early_last_ = s.t_ns;
    ++early_since_frame_;
    ++delivered_early_;
    f(s);
  }

  std::array<ImuSample, Capacity> buf_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  std::uint64_t early_since_frame_ = 0;  ///< early deliveries since the last deliver_through
  TimeNs early_last_ = 0;                ///< stamp of the last of them
  TimeNs early_max_before_last_ = 0;     ///< newest stamp among the others
  std::uint64_t delivered_early_ = 0;
  std::uint64_t misordered_ = 0;
};

}  // namespace plv::platform
