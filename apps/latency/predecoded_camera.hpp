#pragma once
// plv_latency --predecode: the replay camera without its PNG decode in the timed path. All frames are
// read up front through the EuRoC camera source (fast mode: the same decoding, size checks and counted
// drops), then released with the shared pacer and copied into the pool buffer, as a live camera's DMA
// would deliver raw pixels. So the camera stage measures pacing + one copy instead of PNG decoding.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "plv/drivers/euroc/replay_source.hpp"

namespace plv::latency {

class PredecodedCamera final : public plv::platform::CameraSource {
 public:
  /// Decodes up to max_frames frames of seq now (allocates; start-up). pacer must outlive this object.
  PredecodedCamera(const plv::drivers::euroc::EurocSequence& seq, plv::drivers::euroc::ReplayPacer* pacer,
                   std::size_t max_frames)
      : pacer_(pacer) {
    plv::drivers::euroc::ReplayPacer fast(false);
    plv::drivers::euroc::EurocCameraSource src(seq, &fast, 0);
    max_bytes_ = src.max_image_bytes();
    std::vector<std::uint8_t> buf(max_bytes_);
    while (frames_.size() < max_frames) {
      plv::platform::ImageMeta meta;
      const plv::platform::SourceStatus st = src.read({buf.data(), buf.size()}, &meta, 0);
      if (st != plv::platform::SourceStatus::kOk) {
        if (st == plv::platform::SourceStatus::kError) {
          fatal_ = true;
          error_ = src.last_error();
        }
        break;
      }
      frames_.push_back(Frame{meta, std::vector<std::uint8_t>(buf.begin(), buf.begin() + meta.stride * meta.height)});
    }
    stats_.dropped = src.stats().dropped;
    if (stats_.dropped > 0 && error_.empty()) error_ = src.last_error();
  }

  std::size_t max_image_bytes() const override { return max_bytes_; }
  plv::platform::SourceStatus read(plv::platform::ImageBuffer dst, plv::platform::ImageMeta* meta,
                                   plv::TimeNs timeout_ns) override {
    if (next_ >= frames_.size())
      return fatal_ ? plv::platform::SourceStatus::kError : plv::platform::SourceStatus::kEnd;
    const Frame& f = frames_[next_];
    if (!pacer_->wait_until_due(f.meta.stamp_ns, timeout_ns)) return plv::platform::SourceStatus::kTimeout;
    if (dst.capacity < f.pixels.size()) {
      error_ = "predecoded camera: destination buffer too small";
      ++stats_.errors;
      return plv::platform::SourceStatus::kError;
    }
    std::memcpy(dst.data, f.pixels.data(), f.pixels.size());
    *meta = f.meta;
    ++next_;
    ++stats_.delivered;
    return plv::platform::SourceStatus::kOk;
  }
  plv::platform::SourceStats stats() const override { return stats_; }
  const char* last_error() const override { return error_.c_str(); }
  std::size_t frames() const { return frames_.size(); }

 private:
  struct Frame {
    plv::platform::ImageMeta meta;
    std::vector<std::uint8_t> pixels;
  };
  plv::drivers::euroc::ReplayPacer* pacer_;
  std::size_t max_bytes_ = 0;
  std::vector<Frame> frames_;
  std::size_t next_ = 0;
  plv::platform::SourceStats stats_;
  std::string error_;
  bool fatal_ = false;  ///< the driver stopped with kError while decoding
};

}  // namespace plv::latency
