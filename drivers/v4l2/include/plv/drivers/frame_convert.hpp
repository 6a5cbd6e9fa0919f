#pragma once
// Pure pieces of the V4L2 camera, testable without a device: pixel formats to 8-bit grey, and a
// buffer's timestamp to the mid-exposure plv time (docs/drivers.md, "V4L2 camera").
#include <cstddef>
#include <cstdint>

#include "plv/platform/clock.hpp"

namespace plv::drivers::v4l2 {

enum class PixelFormat : std::uint8_t {
  kGrey,  ///< V4L2_PIX_FMT_GREY: 8-bit luma
  kY10,   ///< V4L2_PIX_FMT_Y10: 10-bit luma in 16-bit little-endian words (upper 6 bits 0)
  kYuyv,  ///< V4L2_PIX_FMT_YUYV: Y0 U Y1 V; the luma bytes are the grey image
};
const char* pixel_format_name(PixelFormat f);
std::uint32_t fourcc(PixelFormat f);
/// Bytes per pixel in the source format.
std::size_t source_bytes_per_pixel(PixelFormat f);

/// Converts one frame into tightly packed 8-bit grey (stride = width). src_stride is the driver's
/// bytesperline. Returns false (nothing written) if src_bytes is too small for height rows.
bool to_grey(PixelFormat f, const std::uint8_t* src, std::size_t src_bytes, std::size_t src_stride, std::uint32_t width,
             std::uint32_t height, std::uint8_t* dst);

enum class StampSource : std::uint8_t { kStartOfExposure, kEndOfFrame, kUnknown };

/// Mid-exposure time from a buffer stamp. Start of exposure: stamp + exposure / 2. End of frame (the
/// last line read out): stamp - readout - exposure / 2.
TimeNs mid_exposure(TimeNs stamp, StampSource src, TimeNs exposure_ns, TimeNs readout_ns);

}  // namespace plv::drivers::v4l2
