#include "plv/drivers/frame_convert.hpp"

#include <linux/videodev2.h>

#include <cstring>

namespace plv::drivers::v4l2 {

const char* pixel_format_name(PixelFormat f) {
  switch (f) {
    case PixelFormat::kGrey: return "GREY";
    case PixelFormat::kY10: return "Y10";
    case PixelFormat::kYuyv: return "YUYV";
  }
  return "?";
}

std::uint32_t fourcc(PixelFormat f) {
  switch (f) {
    case PixelFormat::kGrey: return V4L2_PIX_FMT_GREY;
    case PixelFormat::kY10: return V4L2_PIX_FMT_Y10;
    case PixelFormat::kYuyv: return V4L2_PIX_FMT_YUYV;
  }
  return 0;
}

std::size_t source_bytes_per_pixel(PixelFormat f) { return f == PixelFormat::kGrey ? 1 : 2; }

bool to_grey(PixelFormat f, const std::uint8_t* src, std::size_t src_bytes, std::size_t src_stride, std::uint32_t width,
             std::uint32_t height, std::uint8_t* dst) {
  const std::size_t row_bytes = static_cast<std::size_t>(width) * source_bytes_per_pixel(f);
  if (width == 0 || height == 0 || src_stride < row_bytes) return false;
  if (src_bytes < src_stride * (height - 1) + row_bytes) return false;
  for (std::uint32_t y = 0; y < height; ++y) {
    const std::uint8_t* s = src + static_cast<std::size_t>(y) * src_stride;
    std::uint8_t* d = dst + static_cast<std::size_t>(y) * width;
    switch (f) {
      case PixelFormat::kGrey: std::memcpy(d, s, width); break;
      case PixelFormat::kY10:
        for (std::uint32_t x = 0; x < width; ++x) {
          const unsigned v = (s[2 * x] | (s[2 * x + 1] << 8U)) & 0x3FFU;
          d[x] = static_cast<std::uint8_t>(v >> 2U);
        }
        break;
      case PixelFormat::kYuyv:
        for (std::uint32_t x = 0; x < width; ++x) d[x] = s[2 * x];
        break;
    }
  }
  return true;
}

TimeNs mid_exposure(TimeNs stamp, StampSource src, TimeNs exposure_ns, TimeNs readout_ns) {
  switch (src) {
    case StampSource::kStartOfExposure: return stamp + exposure_ns / 2;
    case StampSource::kEndOfFrame:
    case StampSource::kUnknown: return stamp - readout_ns - exposure_ns / 2;
  }
  return stamp;
}

}  // namespace plv::drivers::v4l2
