#include "plv/health/image_monitor.hpp"

#include <cmath>
#include <cstring>

namespace plv::health {
namespace {

constexpr std::uint64_t kFnvOffset = 1469598103934665603ull;
constexpr std::uint64_t kFnvPrime = 1099511628211ull;

/// The sampling step: the smallest s with ceil(w / s) * ceil(h / s) <= n.
int sample_step(int w, int h, int n) {
  int s = 1;
  while (static_cast<long long>((w + s - 1) / s) * ((h + s - 1) / s) > n) ++s;
  return s;
}

}  // namespace

ImageMonitor::ImageMonitor(const ImageCheckConfig& cfg, Registry* reg, const char* source)
    : cfg_(cfg), reg_(reg), source_(source != nullptr ? source : "") {}

ImageStatus ImageMonitor::feed(const ImageView& img, TimeNs t_ns, long index) {
  ImageStatus st;
  const int bpp = img.bytes_per_pixel;
  if (img.data == nullptr || img.width <= 0 || img.height <= 0 || bpp <= 0 || bpp > 16 ||
      img.stride_bytes < static_cast<std::ptrdiff_t>(img.width) * bpp) {
    if (reg_ != nullptr) {
      reg_->record(Code::kImageBuffer, Severity::kRefusal, source_, t_ns,
                   "frame %ld (t = %.6f s): invalid buffer (data %s, %dx%d px, %d bytes/px, stride %td bytes): "
                   "expected data, positive size and stride >= width * bytes/px",
                   index, ns_to_s(t_ns), img.data == nullptr ? "null" : "set", img.width, img.height, bpp,
                   img.stride_bytes);
    }
    st.usable = false;
    have_prev_ = false;
    repeats_ = 0;
    frozen_ = false;
    return st;
  }
  if (cfg_.expected_width > 0 && (img.width != cfg_.expected_width || img.height != cfg_.expected_height)) {
    if (reg_ != nullptr) {
      reg_->record(Code::kImageSizeMismatch, Severity::kRefusal, source_, t_ns,
                   "frame %ld (t = %.6f s) is %dx%d px: expected the calibration's resolution %dx%d", index,
                   ns_to_s(t_ns), img.width, img.height, cfg_.expected_width, cfg_.expected_height);
    }
    st.usable = false;
  }
  if (img.width < cfg_.min_size_px || img.height < cfg_.min_size_px) {
    if (reg_ != nullptr) {
      reg_->record(Code::kImageTooSmall, Severity::kRefusal, source_, t_ns,
                   "frame %ld (t = %.6f s) is %dx%d px: expected at least %d px each way for the tracker", index,
                   ns_to_s(t_ns), img.width, img.height, cfg_.min_size_px);
    }
    st.usable = false;
  }

  const int step = sample_step(img.width, img.height, kMaxSamples);
  std::uint64_t h = kFnvOffset;
  long n = 0, dark = 0, bright = 0;
  const bool gray = bpp == 1 || bpp == 2;
  const int black = bpp == 2 ? cfg_.black_level * 257 : cfg_.black_level;
  const int sat = bpp == 2 ? cfg_.saturated_level * 257 : cfg_.saturated_level;
  for (int y = 0; y < img.height; y += step) {
    const std::uint8_t* row = img.data + static_cast<std::ptrdiff_t>(y) * img.stride_bytes;
    for (int x = 0; x < img.width; x += step) {
      const std::uint8_t* px = row + static_cast<std::ptrdiff_t>(x) * bpp;
      for (int b = 0; b < bpp; ++b) h = (h ^ px[b]) * kFnvPrime;
      if (gray) {
        int v = px[0];
        if (bpp == 2) {
          std::uint16_t v16 = 0;
          std::memcpy(&v16, px, 2);
          v = v16;
        }
        dark += v <= black ? 1 : 0;
        bright += v >= sat ? 1 : 0;
      }
      ++n;
    }
  }
  const double nd = static_cast<double>(n);
  if (gray && static_cast<double>(dark) >= cfg_.dark_fraction * nd) {
    st.black = true;
    if (reg_ != nullptr) {
      reg_->record(Code::kImageBlack, Severity::kWarning, source_, t_ns,
                   "frame %ld (t = %.6f s): %.1f %% of sampled pixels at or below %d: expected an exposed image "
                   "(lens cap, exposure 0?)",
                   index, ns_to_s(t_ns), 100.0 * static_cast<double>(dark) / nd, black);
    }
  } else if (gray && static_cast<double>(bright) >= cfg_.dark_fraction * nd) {
    st.saturated = true;
    if (reg_ != nullptr) {
      reg_->record(Code::kImageSaturated, Severity::kWarning, source_, t_ns,
                   "frame %ld (t = %.6f s): %.1f %% of sampled pixels at or above %d: expected an exposed image "
                   "(over-exposed?)",
                   index, ns_to_s(t_ns), 100.0 * static_cast<double>(bright) / nd, sat);
    }
  }

  if (have_prev_ && h == prev_hash_ && img.width == prev_w_ && img.height == prev_h_) {
    ++repeats_;
  } else {
    repeats_ = 0;
  }
  have_prev_ = true;
  prev_hash_ = h;
  prev_w_ = img.width;
  prev_h_ = img.height;
  // A black or saturated run repeats too; it is reported as such, not as frozen.
  if (repeats_ >= cfg_.frozen_repeats && !st.black && !st.saturated) {
    st.frozen = true;
    if (reg_ != nullptr) {
      reg_->record(Code::kCameraFrozen, Severity::kWarning, source_, t_ns,
                   "frame %ld (t = %.6f s) is identical to the %d frames before it: expected a new exposure "
                   "(frozen camera or a driver re-delivering a buffer)",
                   index, ns_to_s(t_ns), repeats_);
    }
  }
  frozen_ = st.frozen;
  return st;
}

}  // namespace plv::health
