#pragma once
// Source adapters the replay programs put between the EuRoC driver and the runtime:
//   LimitedCamera: ends the stream after max_frames frames (--max-frames), records each delivered
//     frame's read time (PNG decode; in paced mode it includes the wait for the frame's due time), and
//     gives every read at least min_timeout_ns so a polling caller (run_sequential polls with 0) sleeps
//     in the pacer instead of spinning.
//   ReplayImu: the same minimum timeout for the IMU source, and an end of stream after the last
//     sample needed (the first one after `last_stamp_ns`), so a shortened replay does not queue the
//     rest of the sequence's IMU.
// Both forward everything else unchanged.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <limits>
#include <vector>

#include "plv/platform/sensor_source.hpp"

namespace plv::replay {

/// A delivered frame's read: decode_ms is the read's wall time without the pacing wait (with the calls
/// that timed out before it), wait_ms the wait for the release time (realtime replay; 0 in fast mode).
struct DecodeTime {
  std::int64_t t_ns = 0;
  double decode_ms = 0;
  double wait_ms = 0;
};

class LimitedCamera final : public plv::platform::CameraSource {
 public:
  LimitedCamera(plv::platform::CameraSource& inner, std::size_t max_frames, plv::TimeNs min_timeout_ns)
      : inner_(inner), max_frames_(max_frames), min_timeout_ns_(min_timeout_ns) {
    times_.reserve(max_frames);
  }
  std::size_t max_image_bytes() const override { return inner_.max_image_bytes(); }
  plv::platform::SourceStatus read(plv::platform::ImageBuffer dst, plv::platform::ImageMeta* meta,
                                   plv::TimeNs timeout_ns) override {
    if (delivered_ >= max_frames_) return plv::platform::SourceStatus::kEnd;
    const auto t0 = std::chrono::steady_clock::now();
    const std::int64_t w0 = wait_ns_ ? *wait_ns_ : 0;
    const plv::platform::SourceStatus st = inner_.read(dst, meta, std::max(timeout_ns, min_timeout_ns_));
    pending_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    pending_wait_ms_ += static_cast<double>((wait_ns_ ? *wait_ns_ : 0) - w0) * 1e-6;
    if (st == plv::platform::SourceStatus::kOk) {
      ++delivered_;
      if (times_.size() < times_.capacity()) {
        times_.push_back(DecodeTime{meta->t_ns, std::max(pending_ms_ - pending_wait_ms_, 0.0), pending_wait_ms_});
      }
    }
    if (st != plv::platform::SourceStatus::kTimeout) pending_ms_ = pending_wait_ms_ = 0.0;
    return st;
  }
  /// The inner source's cumulative pacing wait [ns] (EurocCameraSource::pacing_wait_ns), read on the
  /// reading thread; null: the inner source does not wait.
  void set_wait_counter(const std::int64_t* wait_ns) { wait_ns_ = wait_ns; }
  plv::platform::SourceStats stats() const override { return inner_.stats(); }
  const char* last_error() const override { return inner_.last_error(); }
  std::size_t delivered() const { return delivered_; }
  /// Per delivered frame (valid after the run; written by the reading thread).
  const std::vector<DecodeTime>& times() const { return times_; }

 private:
  plv::platform::CameraSource& inner_;
  std::size_t max_frames_;
  plv::TimeNs min_timeout_ns_;
  std::size_t delivered_ = 0;
  std::vector<DecodeTime> times_;
  const std::int64_t* wait_ns_ = nullptr;
  double pending_ms_ = 0.0, pending_wait_ms_ = 0.0;  ///< since the last delivered frame (timed-out calls)
};

class ReplayImu final : public plv::platform::ImuSource {
 public:
  ReplayImu(plv::platform::ImuSource& inner, plv::TimeNs min_timeout_ns,
            plv::TimeNs last_stamp_ns = std::numeric_limits<plv::TimeNs>::max())
      : inner_(inner), min_timeout_ns_(min_timeout_ns), last_stamp_ns_(last_stamp_ns) {}
  plv::platform::SourceStatus read(plv::platform::ImuSample* out, plv::TimeNs timeout_ns) override {
    if (done_) return plv::platform::SourceStatus::kEnd;
    const plv::platform::SourceStatus st = inner_.read(out, std::max(timeout_ns, min_timeout_ns_));
    if (st == plv::platform::SourceStatus::kOk && out->t_ns > last_stamp_ns_) done_ = true;
    return st;
  }
  plv::platform::SourceStats stats() const override { return inner_.stats(); }
  const char* last_error() const override { return inner_.last_error(); }

 private:
  plv::platform::ImuSource& inner_;
  plv::TimeNs min_timeout_ns_;
  plv::TimeNs last_stamp_ns_;
  bool done_ = false;
};

}  // namespace plv::replay
