#pragma once
// The two sensor interfaces every driver implements (drivers/): an IMU source and a camera source.
// Live drivers (V4L2, SPI, SocketCAN) and the dataset replay emit the same messages through them, so a
// replay runs the same code path as the robot.
//
// Timestamps are plv time (int64 ns, platform/clock.hpp): CLOCK_MONOTONIC on the robot (drivers convert
// device clocks to it), the dataset's own clock in replay. A camera stamp is mid-exposure.
//
// Both calls are non-allocating and bounded by their timeout. A source never drops data silently: every
// sample it could not deliver (malformed, failed check, overrun) is counted in SourceStats, and a fatal
// problem is kError with last_error() naming what and where.
#include <array>
#include <cstddef>
#include <cstdint>

#include "plv/platform/buffer_pool.hpp"
#include "plv/platform/clock.hpp"

namespace plv::platform {

/// One validated IMU sample in the IMU frame I.
struct ImuSample {
  TimeNs t_ns = 0;
  std::array<double, 3> gyro_rad_s{};  ///< angular rate of I w.r.t. inertial space, in I [rad/s]
  std::array<double, 3> accel_m_s2{};  ///< specific force in I [m/s^2]
  std::uint64_t sequence = 0;          ///< source's sample counter (gaps reveal drops)
};

enum class SourceStatus {
  kOk,       ///< *out holds a new, validated sample or frame
  kTimeout,  ///< nothing arrived within the timeout (not an error by itself)
  kEnd,      ///< the source has no more data (end of a dataset; a closed device)
  kError,    ///< fatal: last_error() says what and where; further calls keep returning kError
};

/// Counters every source keeps; all monotonic.
struct SourceStats {
  std::uint64_t delivered = 0;  ///< samples / frames returned with kOk
  std::uint64_t dropped = 0;    ///< samples / frames lost or rejected (see the driver's own breakdown)
  std::uint64_t errors = 0;     ///< calls that ended in kError
};

class ImuSource {
 public:
  virtual ~ImuSource() = default;
  /// Wait at most timeout_ns for the next sample (0: poll).
  virtual SourceStatus read(ImuSample* out, TimeNs timeout_ns) = 0;
  virtual SourceStats stats() const = 0;
  /// Human-readable reason of the last kError (or the last counted drop); never null.
  virtual const char* last_error() const = 0;
};

/// Where a camera source writes one 8-bit grey image (usually a buffer of an ImagePool).
struct ImageBuffer {
  std::uint8_t* data = nullptr;
  std::size_t capacity = 0;  ///< bytes available at data
};

/// What a camera source says about the image it wrote.
struct ImageMeta {
  TimeNs t_ns = 0;             ///< mid-exposure
  std::uint32_t width = 0;     ///< pixels
  std::uint32_t height = 0;    ///< rows
  std::uint32_t stride = 0;    ///< bytes per row (>= width)
  std::uint64_t sequence = 0;  ///< source's frame counter (gaps reveal drops)
};

/// The pool's description of a frame a camera source wrote into pool buffer `index`.
inline FrameInfo frame_info(std::int32_t index, const ImageMeta& m) {
  FrameInfo info;
  info.index = index;
  info.width = m.width;
  info.height = m.height;
  info.stride = m.stride;
  info.bytes = m.stride * m.height;
  info.sequence = m.sequence;
  info.t_ns = m.t_ns;
  return info;
}

class CameraSource {
 public:
  virtual ~CameraSource() = default;
  /// Largest image this source can produce, in bytes (size ImagePool buffers with it).
  virtual std::size_t max_image_bytes() const = 0;
  /// Wait at most timeout_ns for the next frame and write it, converted to 8-bit grey, into *dst.
  /// A dst too small for the frame is kError (a configuration fault), never a truncated image.
  /// On kTimeout a source may already have written the next frame into dst (the paced replay decodes
  /// ahead); a caller that passes the same buffer to the next read must leave its contents alone.
  virtual SourceStatus read(ImageBuffer dst, ImageMeta* meta, TimeNs timeout_ns) = 0;
  virtual SourceStats stats() const = 0;
  virtual const char* last_error() const = 0;
};

}  // namespace plv::platform
