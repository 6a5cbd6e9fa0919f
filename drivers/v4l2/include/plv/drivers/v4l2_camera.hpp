#pragma once
// CameraSource over V4L2 capture (docs/drivers.md, "V4L2 camera"): QUERYCAP checks, S_FMT (GREY, Y10
// or YUYV, converted to 8-bit grey), frame interval (S_PARM), MMAP streaming with >= 4 buffers,
// poll with a timeout, DQBUF -> convert into the caller's buffer -> QBUF at once (a buffer is never
// held across calls). Only CLOCK_MONOTONIC buffer stamps are accepted; start-of-exposure and
// end-of-frame stamps are turned into mid-exposure times. Drops are counted from the buffers'
// sequence numbers; buffers flagged V4L2_BUF_FLAG_ERROR are requeued and counted. STREAMOFF, munmap
// and REQBUFS(0) run on every exit path (the destructor of a partly opened camera included).
// Device controls (V4l2Config::controls, e.g. exposure, gain, or vivid's test pattern) are set by name
// before streaming starts.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "plv/drivers/error_text.hpp"
#include "plv/drivers/frame_convert.hpp"
#include "plv/platform/sensor_source.hpp"

namespace plv::drivers {

namespace v4l2 {

/// One "Name=value" of a control list.
struct ControlSetting {
  std::string name;   ///< the control's name as the driver reports it (VIDIOC_QUERYCTRL), matched ignoring case
  std::string value;  ///< an integer, or for a menu control one of its items' names (ignoring case)
};

/// Parses "Name=value; Name=value" (';' separates: standard control names hold commas, e.g. "Exposure
/// Time, Absolute"; spaces around names and values are ignored; an empty text is no control). False with *error naming
/// the entry on an empty name or value, a missing '=', a name longer than V4L2's 31 characters or a control given
/// twice.
bool parse_controls(const std::string& text, std::vector<ControlSetting>* out, std::string* error);

}  // namespace v4l2

struct V4l2Config {
  std::string device = "/dev/video0";
  std::uint32_t width = 640;
  std::uint32_t height = 480;
  /// Formats to try, in order (the first one the driver accepts unchanged is used).
  std::array<v4l2::PixelFormat, 3> formats = {v4l2::PixelFormat::kGrey, v4l2::PixelFormat::kY10,
                                              v4l2::PixelFormat::kYuyv};
  std::size_t n_formats = 3;
  double fps = 20.0;          ///< requested frame rate (0: leave the driver's)
  std::uint32_t buffers = 4;  ///< MMAP buffers (>= 4)
  TimeNs exposure_ns = 0;     ///< exposure if the device does not report it (V4L2_CID_EXPOSURE_ABSOLUTE)
  TimeNs readout_ns = 0;      ///< sensor readout time (end-of-frame stamps)
  /// Controls set after the format and before streaming (v4l2::parse_controls' syntax): each must exist,
  /// be writable and its value in range; a control the driver refuses fails open() naming it.
  std::string controls;
};

struct V4l2Stats {
  std::uint64_t frames = 0;                ///< buffers dequeued
  std::uint64_t sequence_gaps = 0;         ///< frames missing from the driver's sequence numbers
  std::uint64_t error_buffers = 0;         ///< V4L2_BUF_FLAG_ERROR
  std::uint64_t short_buffers = 0;         ///< bytesused smaller than the image
  std::uint64_t future_stamps = 0;         ///< stamps later than the dequeue time (clamped to it)
  std::uint64_t non_monotonic_stamps = 0;  ///< stamps that were not on CLOCK_MONOTONIC (rejected)
};

class V4l2Camera final : public platform::CameraSource {
 public:
  /// Opens, configures and starts streaming. nullptr + *error (device and step named) on failure.
  static std::unique_ptr<V4l2Camera> open(const V4l2Config& config, std::string* error);
  ~V4l2Camera() override;
  V4l2Camera(const V4l2Camera&) = delete;
  V4l2Camera& operator=(const V4l2Camera&) = delete;

  std::size_t max_image_bytes() const override { return static_cast<std::size_t>(width_) * height_; }
  platform::SourceStatus read(platform::ImageBuffer dst, platform::ImageMeta* meta, TimeNs timeout_ns) override;
  platform::SourceStats stats() const override { return stats_; }
  const char* last_error() const override { return error_.text(); }

  const V4l2Stats& v4l2_stats() const { return v4l2_; }
  v4l2::PixelFormat format() const { return format_; }
  std::uint32_t width() const { return width_; }
  std::uint32_t height() const { return height_; }
  double frame_interval_s() const { return frame_interval_s_; }
  /// The controls set at open, as read back: "Name=value (menu item); ..." (empty: none configured).
  const std::string& controls_applied() const { return controls_applied_; }
  std::uint32_t buffer_count() const { return n_buffers_; }
  /// Stamp source seen on the last buffer.
  v4l2::StampSource stamp_source() const { return stamp_source_; }
  /// The last buffer's own stamp (after clamping to the dequeue time), before the mid-exposure shift.
  TimeNs last_buffer_stamp() const { return last_buffer_stamp_; }

 private:
  explicit V4l2Camera(const V4l2Config& c) : cfg_(c) {}
  bool start(std::string* error);
  void stop();
  bool requeue(std::uint32_t index);
  bool set_controls(std::string* error);
  /// The name of menu item `index` of control `id` (empty if the driver has none there).
  std::string menu_item(std::uint32_t id, long long index) const;

  static constexpr std::uint32_t kMaxBuffers = 16;
  V4l2Config cfg_;
  int fd_ = -1;
  bool streaming_ = false;
  std::uint32_t n_buffers_ = 0;
  std::array<void*, kMaxBuffers> maps_{};
  std::array<std::size_t, kMaxBuffers> map_len_{};
  v4l2::PixelFormat format_ = v4l2::PixelFormat::kGrey;
  std::uint32_t width_ = 0;
  std::uint32_t height_ = 0;
  std::uint32_t stride_ = 0;
  std::uint32_t image_bytes_ = 0;
  double frame_interval_s_ = 0.0;
  std::string controls_applied_;
  TimeNs exposure_ns_ = 0;
  v4l2::StampSource stamp_source_ = v4l2::StampSource::kUnknown;
  bool have_seq_ = false;
  std::uint32_t last_seq_ = 0;
  std::uint64_t seq_base_ = 0;  // unwrapped sequence
  TimeNs last_stamp_ = 0;
  TimeNs last_buffer_stamp_ = 0;
  bool fatal_ = false;
  platform::SourceStats stats_{};
  V4l2Stats v4l2_{};
  ErrorText error_;
};

}  // namespace plv::drivers
