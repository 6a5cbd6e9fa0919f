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
#include <array>
#include <cstddef>

#include "plv/platform/sensor_source.hpp"

namespace plv::platform {

template <std::size_t Capacity>
class ImuQueue {
 public:
  bool full() const noexcept { return size_ == Capacity; }
  bool empty() const noexcept { return size_ == 0; }
  std::size_t size() const noexcept { return size_; }
  static constexpr std::size_t capacity() noexcept { return Capacity; }

  /// false if full (the caller counts the drop).
  bool push(const ImuSample& s) noexcept {
    if (full()) return false;
    buf_[(head_ + size_) % Capacity] = s;
    ++size_;
    return true;
  }
  const ImuSample& at(std::size_t i) const noexcept { return buf_[(head_ + i) % Capacity]; }
  const ImuSample& back() const noexcept { return at(size_ - 1); }

  /// A sample at or after t is queued.
  bool covers(TimeNs t) const noexcept { return size_ > 0 && back().stamp_ns >= t; }

  template <typename F>
  void deliver_through(TimeNs t, F&& f) noexcept {
    while (size_ > 0) {
      const ImuSample s = buf_[head_];
      head_ = (head_ + 1) % Capacity;
      --size_;
      f(s);
      if (s.stamp_ns >= t) break;
    }
  }

  /// Copies the queued samples, oldest first, into out[0..max); returns how many.
  std::size_t copy_to(ImuSample* out, std::size_t max) const noexcept {
    const std::size_t n = size_ < max ? size_ : max;
    for (std::size_t i = 0; i < n; ++i) out[i] = at(i);
    return n;
  }

 private:
  std::array<ImuSample, Capacity> buf_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace plv::platform
