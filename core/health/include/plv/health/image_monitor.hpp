#pragma once
// Per-frame image checks on the raw pixel buffer (docs/health.md "Images"): buffer valid, size equal to the
// calibration's resolution and at least the tracker's minimum, frozen camera (the frame identical to the
// previous one, over consecutive frames), black or saturated frames. Works on a sampled grid of at most
// kMaxSamples pixels (a 752x480 frame: every 3rd pixel of every 3rd row), so it costs microseconds.
// Allocation-free; fed by the camera loop (live) or the replay source, before the front end sees the image.
#include <cstddef>
#include <cstdint>

#include "plv/health/registry.hpp"

namespace plv::health {

/// A pixel buffer: rows of width pixels of bytes_per_pixel bytes, stride_bytes apart. 1 byte: mono8;
/// 2 bytes: mono16 in host byte order. Other pixel sizes get the buffer and frozen checks only.
struct ImageView {
  const std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  std::ptrdiff_t stride_bytes = 0;
  int bytes_per_pixel = 1;
};

struct ImageCheckConfig {
  int expected_width = 0;  ///< the calibration's resolution; 0: not checked
  int expected_height = 0;
  /// The front end tracks with an 11 px Lucas-Kanade window on 2 pyramid levels above the base image: at
  /// 64 px the top level is 16 px, the smallest that holds the window with a border.
  int min_size_px = 64;
  /// Identical frames in a row before the camera counts as frozen: a real sensor's read noise changes
  /// most sampled pixels between two exposures, so even 2 identical frames are a driver re-delivering one
  /// buffer; 3 (2 repeats) tolerates a single duplicated delivery.
  int frozen_repeats = 2;
  /// A frame is black when this fraction of the samples is at or below black_level, saturated when it is
  /// at or above saturated_level (8-bit scale; 16-bit images scale by 257): such a frame has no texture
  /// left for the tracker.
  double dark_fraction = 0.99;
  int black_level = 10;
  int saturated_level = 250;
};

struct ImageStatus {
  bool usable = true;  ///< false: buffer invalid, size mismatch or too small (the frame must not be used)
  bool frozen = false;
  bool black = false;
  bool saturated = false;
};

class ImageMonitor {
 public:
  static constexpr int kMaxSamples = 1 << 16;

  /// reg may be null; source must outlive the monitor.
  ImageMonitor(const ImageCheckConfig& cfg, Registry* reg, const char* source);

  ImageStatus feed(const ImageView& img, TimeNs t_ns, long index);

  /// Whether the last frame was part of a frozen run (for the health monitor).
  bool frozen() const { return frozen_; }
  int repeats() const { return repeats_; }

 private:
  ImageCheckConfig cfg_;
  Registry* reg_;
  const char* source_;
  bool have_prev_ = false;
  std::uint64_t prev_hash_ = 0;
  int prev_w_ = 0, prev_h_ = 0;
  int repeats_ = 0;
  bool frozen_ = false;
};

}  // namespace plv::health
