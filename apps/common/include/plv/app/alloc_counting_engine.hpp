#pragma once
// Counts the heap allocations of the estimator thread after the engine's start-up: a decorator around
// a VioEngine that reads plv::platform::alloc_counter::thread_total() (the calling thread's own count)
// after every estimator-side call. The first reading once engine.started() is the baseline; the count is
// the last reading minus it. Everything the estimator thread runs between those two calls is included
// (the runtime's ring draining, histograms and pose publication as well as the engine's own calls).
// Meaningful only under the threaded pipeline, where the estimator half has a thread of its own.
// The program must link plv::alloc_counter.
#include "plv/platform/alloc_counter.hpp"
#include "plv/vio/engine.hpp"

namespace plv::replay {

class AllocCountingEngine final : public plv::platform::Engine<plv::frontend::FramePacket> {
 public:
  explicit AllocCountingEngine(plv::vio::VioEngine& inner) : inner_(inner) {}

  void frontend_imu(const plv::platform::ImuSample& s) override { inner_.frontend_imu(s); }
  void frontend_frame(const plv::platform::ImageMeta& meta, const std::uint8_t* pixels,
                      plv::frontend::FramePacket* out) override {
    inner_.frontend_frame(meta, pixels, out);
  }
  void estimator_imu(const plv::platform::ImuSample& s) override {
    inner_.estimator_imu(s);
    note();
  }
  void estimator_frame(const plv::frontend::FramePacket& p) override {
    inner_.estimator_frame(p);
    note();
  }
  bool predict(const plv::platform::ImuSample* newer, std::size_t n, plv::platform::PoseStamped* out) override {
    const bool ok = inner_.predict(newer, n, out);
    note();
    return ok;
  }

  /// Allocations on the estimator thread after start-up; -1 if start-up never ended. Read after the run.
  long allocations() const { return have_baseline_ ? last_ - baseline_ : -1; }

 private:
  void note() {
    const long now = plv::platform::alloc_counter::thread_total();
    if (!have_baseline_) {
      if (!inner_.started()) return;
      baseline_ = now;
      have_baseline_ = true;
    }
    last_ = now;
  }

  plv::vio::VioEngine& inner_;
  bool have_baseline_ = false;
  long baseline_ = 0, last_ = 0;
};

}  // namespace plv::replay
