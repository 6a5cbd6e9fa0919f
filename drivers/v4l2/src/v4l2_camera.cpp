#include "plv/drivers/v4l2_camera.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <strings.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace plv::drivers {

using platform::Clock;
using platform::SourceStatus;
using v4l2::PixelFormat;

namespace {

int xioctl(int fd, unsigned long req, void* arg) {
  int r = 0;
  do {
    r = ::ioctl(fd, req, arg);
  } while (r < 0 && errno == EINTR);
  return r;
}

std::string fourcc_text(std::uint32_t f) {
  std::string s(4, ' ');
  for (int i = 0; i < 4; ++i) s[i] = static_cast<char>((f >> (8 * i)) & 0xFFU);
  return s;
}

std::string trimmed(const std::string& s) {
  const std::size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const std::size_t e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

/// The control's name from QUERYCTRL (a fixed 32-byte field, not necessarily terminated).
std::string control_name(const v4l2_queryctrl& q) {
  const char* n = reinterpret_cast<const char*>(q.name);  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast)
  return std::string(n, strnlen(n, sizeof q.name));
}

/// A whole-string decimal integer (with sign) into *v.
bool parse_int(const std::string& s, long long* v) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  *v = std::strtoll(s.c_str(), &end, 10);
  return errno == 0 && end != s.c_str() && *end == '\0';
}

}  // namespace

namespace v4l2 {

bool parse_controls(const std::string& text, std::vector<ControlSetting>* out, std::string* error) {
  std::vector<ControlSetting> list;
  std::size_t pos = 0;
  const std::string all = trimmed(text);
  while (!all.empty() && pos <= all.size()) {
    const std::size_t semi = all.find(';', pos);
    const std::string entry = all.substr(pos, semi == std::string::npos ? std::string::npos : semi - pos);
    pos = semi == std::string::npos ? all.size() + 1 : semi + 1;
    const std::size_t eq = entry.find('=');
    ControlSetting c;
    if (eq != std::string::npos) {
      c.name = trimmed(entry.substr(0, eq));
      c.value = trimmed(entry.substr(eq + 1));
    }
    const std::string shown = "'" + trimmed(entry) + "'";
    if (eq == std::string::npos || c.name.empty() || c.value.empty()) {
      *error = "control " + shown + ": expected Name=value (entries separated by ';')";
      return false;
    }
    if (c.name.size() > 31) {
      *error = "control " + shown + ": a V4L2 control name has at most 31 characters";
      return false;
    }
    for (const ControlSetting& o : list) {
      if (strcasecmp(o.name.c_str(), c.name.c_str()) == 0) {
        *error = "control '" + c.name + "' is given twice";
        return false;
      }
    }
    list.push_back(c);
  }
  *out = std::move(list);
  return true;
}

}  // namespace v4l2

std::unique_ptr<V4l2Camera> V4l2Camera::open(const V4l2Config& config, std::string* error) {
  std::unique_ptr<V4l2Camera> cam(new V4l2Camera(config));
  std::string err;
  if (!cam->start(&err)) {
    if (error != nullptr) *error = "V4L2 camera '" + config.device + "': " + err;
    return nullptr;  // the destructor stops streaming, unmaps and closes what start() set up
  }
  return cam;
}

bool V4l2Camera::start(std::string* error) {
  auto fail = [&](const std::string& what, bool with_errno = true) {
    *error = what + (with_errno ? std::string(": ") + std::strerror(errno) : "");
    return false;
  };
  if (cfg_.buffers < 4 || cfg_.buffers > kMaxBuffers) {
    return fail("buffers must be in [4, " + std::to_string(kMaxBuffers) + "]", false);
  }
  if (cfg_.n_formats == 0 || cfg_.n_formats > cfg_.formats.size()) return fail("no pixel format to try", false);
  fd_ = ::open(cfg_.device.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) return fail("open");

  v4l2_capability cap{};
  if (xioctl(fd_, VIDIOC_QUERYCAP, &cap) < 0) return fail("VIDIOC_QUERYCAP (not a V4L2 device?)");
  const std::uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) != 0U ? cap.device_caps : cap.capabilities;
  if ((caps & V4L2_CAP_VIDEO_CAPTURE) == 0U) return fail("not a single-planar video capture device", false);
  if ((caps & V4L2_CAP_STREAMING) == 0U) return fail("the device does not support streaming I/O", false);

  // Pixel format: the first of the configured formats the driver takes without substituting.
  std::string tried;
  bool ok = false;
  v4l2_format fmt{};
  for (std::size_t i = 0; i < cfg_.n_formats && !ok; ++i) {
    fmt = v4l2_format{};
    fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    fmt.fmt.pix.width = cfg_.width;
    fmt.fmt.pix.height = cfg_.height;
    fmt.fmt.pix.pixelformat = v4l2::fourcc(cfg_.formats[i]);
    fmt.fmt.pix.field = V4L2_FIELD_NONE;
    tried += std::string(tried.empty() ? "" : ", ") + v4l2::pixel_format_name(cfg_.formats[i]);
    if (xioctl(fd_, VIDIOC_S_FMT, &fmt) < 0) {
      if (errno == EBUSY) return fail("VIDIOC_S_FMT (device busy)");
      continue;
    }
    if (fmt.fmt.pix.pixelformat == v4l2::fourcc(cfg_.formats[i])) {
      ok = true;
      format_ = cfg_.formats[i];
    }
  }
  if (!ok) {
    std::string offered;
    v4l2_fmtdesc d{};
    d.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    for (d.index = 0; xioctl(fd_, VIDIOC_ENUM_FMT, &d) == 0 && d.index < 64; ++d.index) {
      offered += (offered.empty() ? "" : ", ") + fourcc_text(d.pixelformat);
    }
    return fail("unsupported pixel format: tried " + tried + "; the device offers " + offered, false);
  }
  width_ = fmt.fmt.pix.width;
  height_ = fmt.fmt.pix.height;
  if (width_ != cfg_.width || height_ != cfg_.height) {
    return fail("requested " + std::to_string(cfg_.width) + "x" + std::to_string(cfg_.height) + " " +
                    v4l2::pixel_format_name(format_) + ", the driver offers " + std::to_string(width_) + "x" +
                    std::to_string(height_),
                false);
  }
  stride_ = fmt.fmt.pix.bytesperline;
  image_bytes_ = fmt.fmt.pix.sizeimage;
  const std::size_t row = static_cast<std::size_t>(width_) * v4l2::source_bytes_per_pixel(format_);
  if (width_ == 0 || height_ == 0 || stride_ < row || image_bytes_ < stride_ * (height_ - 1) + row) {
    return fail("driver returned an inconsistent format (" + std::to_string(width_) + "x" + std::to_string(height_) +
                    ", bytesperline " + std::to_string(stride_) + ", sizeimage " + std::to_string(image_bytes_) + ")",
                false);
  }

  // Frame interval.
  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (cfg_.fps > 0.0 && xioctl(fd_, VIDIOC_G_PARM, &parm) == 0 &&
      (parm.parm.capture.capability & V4L2_CAP_TIMEPERFRAME) != 0U) {
    parm.parm.capture.timeperframe.numerator = 1000;
    parm.parm.capture.timeperframe.denominator = static_cast<std::uint32_t>(std::lround(cfg_.fps * 1000.0));
    if (xioctl(fd_, VIDIOC_S_PARM, &parm) < 0) return fail("VIDIOC_S_PARM");
  }
  if (xioctl(fd_, VIDIOC_G_PARM, &parm) == 0 && parm.parm.capture.timeperframe.denominator != 0) {
    frame_interval_s_ = static_cast<double>(parm.parm.capture.timeperframe.numerator) /
                        static_cast<double>(parm.parm.capture.timeperframe.denominator);
  }

  if (!set_controls(error)) return false;

  // Exposure (100 us units) if the device reports it.
  v4l2_control ctrl{};
  ctrl.id = V4L2_CID_EXPOSURE_ABSOLUTE;
  exposure_ns_ = xioctl(fd_, VIDIOC_G_CTRL, &ctrl) == 0 ? static_cast<TimeNs>(ctrl.value) * 100'000 : cfg_.exposure_ns;

  // Buffers.
  v4l2_requestbuffers req{};
  req.count = cfg_.buffers;
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_, VIDIOC_REQBUFS, &req) < 0) return fail("VIDIOC_REQBUFS (MMAP streaming)");
  n_buffers_ = req.count;  // from here on the destructor releases them
  if (req.count < 4 || req.count > kMaxBuffers) {
    return fail(
        "driver granted " + std::to_string(req.count) + " buffers (need 4.." + std::to_string(kMaxBuffers) + ")",
        false);
  }
  for (std::uint32_t i = 0; i < n_buffers_; ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    if (xioctl(fd_, VIDIOC_QUERYBUF, &b) < 0) return fail("VIDIOC_QUERYBUF");
    void* p = ::mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, b.m.offset);
    if (p == MAP_FAILED) return fail("mmap of buffer " + std::to_string(i));
    maps_[i] = p;
    map_len_[i] = b.length;
    if (xioctl(fd_, VIDIOC_QBUF, &b) < 0) return fail("VIDIOC_QBUF");
  }
  v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd_, VIDIOC_STREAMON, &type) < 0) return fail("VIDIOC_STREAMON");
  streaming_ = true;
  return true;
}

std::string V4l2Camera::menu_item(std::uint32_t id, long long index) const {
  v4l2_querymenu qm{};
  qm.id = id;
  qm.index = static_cast<std::uint32_t>(index);
  if (index < 0 || xioctl(fd_, VIDIOC_QUERYMENU, &qm) < 0) return {};
  const char* n = reinterpret_cast<const char*>(qm.name);  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast)
  return std::string(n, strnlen(n, sizeof qm.name));
}

bool V4l2Camera::set_controls(std::string* error) {
  std::vector<v4l2::ControlSetting> list;
  if (!v4l2::parse_controls(cfg_.controls, &list, error)) return false;
  for (const v4l2::ControlSetting& c : list) {
    // Find the control by name among the device's (QUERYCTRL with NEXT_CTRL walks them all).
    v4l2_queryctrl q{};
    q.id = V4L2_CTRL_FLAG_NEXT_CTRL;
    bool found = false;
    std::string names;
    while (xioctl(fd_, VIDIOC_QUERYCTRL, &q) == 0) {
      if (q.type != V4L2_CTRL_TYPE_CTRL_CLASS && (q.flags & V4L2_CTRL_FLAG_DISABLED) == 0U) {
        const std::string n = control_name(q);
        if (strcasecmp(n.c_str(), c.name.c_str()) == 0) {
          found = true;
          break;
        }
        names += (names.empty() ? "" : ", ") + n;
      }
      q.id |= V4L2_CTRL_FLAG_NEXT_CTRL;
    }
    const std::string what = "control '" + c.name + "'";
    if (!found) {
      *error = what + " not found; the device has: " + (names.empty() ? std::string("no controls") : names);
      return false;
    }
    if ((q.flags & (V4L2_CTRL_FLAG_READ_ONLY | V4L2_CTRL_FLAG_GRABBED)) != 0U) {
      *error = what + " is read-only or grabbed";
      return false;
    }
    const bool menu = q.type == V4L2_CTRL_TYPE_MENU;
    if (q.type != V4L2_CTRL_TYPE_INTEGER && q.type != V4L2_CTRL_TYPE_BOOLEAN && !menu) {
      *error = what + " is not an integer, boolean or menu control";
      return false;
    }
    long long value = 0;
    if (!parse_int(c.value, &value)) {
      if (!menu) {
        *error = what + ": '" + c.value + "' is not an integer";
        return false;
      }
      bool match = false;
      std::string items;
      for (long long i = q.minimum; i <= q.maximum && !match; ++i) {
        const std::string name = menu_item(q.id, i);
        if (name.empty()) continue;
        if (strcasecmp(name.c_str(), c.value.c_str()) == 0) {
          match = true;
          value = i;
        }
        items += (items.empty() ? "" : ", ") + name;
      }
      if (!match) {
        *error = what + ": no menu item '" + c.value + "' (items: " + items + ")";
        return false;
      }
    }
    if (value < q.minimum || value > q.maximum) {
      *error = what + ": " + std::to_string(value) + " is outside [" + std::to_string(q.minimum) + ", " +
               std::to_string(q.maximum) + "]";
      return false;
    }
    v4l2_control ctrl{};
    ctrl.id = q.id;
    ctrl.value = static_cast<std::int32_t>(value);
    if (xioctl(fd_, VIDIOC_S_CTRL, &ctrl) < 0) {
      *error = what + ": VIDIOC_S_CTRL " + std::to_string(value) + ": " + std::strerror(errno);
      return false;
    }
    if (xioctl(fd_, VIDIOC_G_CTRL, &ctrl) < 0) ctrl.value = static_cast<std::int32_t>(value);
    const std::string item = menu ? menu_item(q.id, ctrl.value) : std::string();
    controls_applied_ += (controls_applied_.empty() ? "" : "; ") + control_name(q) + "=" + std::to_string(ctrl.value) +
                         (item.empty() ? "" : " (" + item + ")");
  }
  return true;
}

void V4l2Camera::stop() {
  if (fd_ < 0) return;
  if (streaming_) {
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    xioctl(fd_, VIDIOC_STREAMOFF, &type);
    streaming_ = false;
  }
  for (std::uint32_t i = 0; i < kMaxBuffers; ++i) {
    if (maps_[i] != nullptr) ::munmap(maps_[i], map_len_[i]);
    maps_[i] = nullptr;
  }
  if (n_buffers_ > 0) {
    v4l2_requestbuffers req{};
    req.count = 0;
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    xioctl(fd_, VIDIOC_REQBUFS, &req);
    n_buffers_ = 0;
  }
  ::close(fd_);
  fd_ = -1;
}

V4l2Camera::~V4l2Camera() { stop(); }

bool V4l2Camera::requeue(std::uint32_t index) {
  v4l2_buffer b{};
  b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  b.memory = V4L2_MEMORY_MMAP;
  b.index = index;
  if (xioctl(fd_, VIDIOC_QBUF, &b) < 0) {
    error_.set("V4L2 camera '%s': VIDIOC_QBUF of buffer %u: %s", cfg_.device.c_str(), index, std::strerror(errno));
    return false;
  }
  return true;
}

SourceStatus V4l2Camera::read(platform::ImageBuffer dst, platform::ImageMeta* meta, TimeNs timeout_ns) {
  auto fatal = [&]() {
    fatal_ = true;
    ++stats_.errors;
    return SourceStatus::kError;
  };
  if (fatal_ || fd_ < 0) {
    ++stats_.errors;
    return SourceStatus::kError;
  }
  if (dst.data == nullptr || dst.capacity < max_image_bytes()) {
    error_.set("V4L2 camera '%s': destination of %zu bytes is smaller than the %ux%u image", cfg_.device.c_str(),
               dst.capacity, width_, height_);
    return fatal();
  }
  const TimeNs deadline = Clock::now() + (timeout_ns > 0 ? timeout_ns : 0);
  for (;;) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    if (xioctl(fd_, VIDIOC_DQBUF, &b) < 0) {
      if (errno != EAGAIN) {
        error_.set("V4L2 camera '%s': VIDIOC_DQBUF: %s", cfg_.device.c_str(), std::strerror(errno));
        return fatal();
      }
      const TimeNs left = deadline - Clock::now();
      if (left <= 0) return SourceStatus::kTimeout;
      pollfd p{fd_, POLLIN, 0};
      const timespec ts = platform::to_timespec(left);
      const int r = ::ppoll(&p, 1, &ts, nullptr);
      if (r < 0 && errno != EINTR) {
        error_.set("V4L2 camera '%s': poll: %s", cfg_.device.c_str(), std::strerror(errno));
        return fatal();
      }
      if (r > 0 && (p.revents & (POLLERR | POLLNVAL)) != 0) {
        error_.set("V4L2 camera '%s': poll reports an error (device gone or not streaming)", cfg_.device.c_str());
        return fatal();
      }
      continue;
    }
    const TimeNs dequeued = Clock::now();
    ++v4l2_.frames;
    if (b.index >= n_buffers_) {
      error_.set("V4L2 camera '%s': driver returned buffer index %u of %u", cfg_.device.c_str(), b.index, n_buffers_);
      return fatal();
    }
    // Sequence numbers: a gap is frames the driver dropped (no free buffer, or lost).
    std::uint64_t seq = seq_base_ + b.sequence;
    if (have_seq_) {
      const std::uint32_t step = b.sequence - last_seq_;  // modulo 2^32
      if (b.sequence < last_seq_) seq_base_ += std::uint64_t{1} << 32U;
      seq = seq_base_ + b.sequence;
      if (step > 1 && step < 0x80000000U) {
        v4l2_.sequence_gaps += step - 1;
        stats_.dropped += step - 1;
        error_.set("V4L2 camera '%s': %u frame(s) dropped before sequence %u", cfg_.device.c_str(), step - 1,
                   b.sequence);
      }
    }
    have_seq_ = true;
    last_seq_ = b.sequence;

    auto reject = [&](std::uint64_t* counter, const char* why) {
      ++*counter;
      ++stats_.dropped;
      error_.set("V4L2 camera '%s': frame %u dropped: %s", cfg_.device.c_str(), b.sequence, why);
      return requeue(b.index);
    };
    if ((b.flags & V4L2_BUF_FLAG_ERROR) != 0U) {
      if (!reject(&v4l2_.error_buffers, "V4L2_BUF_FLAG_ERROR")) return fatal();
      continue;
    }
    if ((b.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) != V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC) {
      if (!reject(&v4l2_.non_monotonic_stamps, "timestamp is not CLOCK_MONOTONIC")) return fatal();
      continue;
    }
    const std::size_t avail = b.bytesused != 0 ? b.bytesused : map_len_[b.index];
    const bool converted = v4l2::to_grey(format_, static_cast<const std::uint8_t*>(maps_[b.index]), avail, stride_,
                                         width_, height_, dst.data);
    if (!requeue(b.index)) return fatal();  // the buffer goes back before anything else
    if (!converted) {
      ++v4l2_.short_buffers;
      ++stats_.dropped;
      error_.set("V4L2 camera '%s': frame %u too short to convert", cfg_.device.c_str(), b.sequence);
      continue;
    }
    const std::uint32_t src = b.flags & V4L2_BUF_FLAG_TSTAMP_SRC_MASK;
    stamp_source_ = src == V4L2_BUF_FLAG_TSTAMP_SRC_SOE   ? v4l2::StampSource::kStartOfExposure
                    : src == V4L2_BUF_FLAG_TSTAMP_SRC_EOF ? v4l2::StampSource::kEndOfFrame
                                                          : v4l2::StampSource::kUnknown;
    TimeNs stamp = static_cast<TimeNs>(b.timestamp.tv_sec) * plv::kNsPerS +
                   static_cast<TimeNs>(b.timestamp.tv_usec) * plv::kNsPerUs;
    if (stamp > dequeued) {  // a frame cannot end after it was dequeued
      ++v4l2_.future_stamps;
      stamp = dequeued;
    }
    last_buffer_stamp_ = stamp;
    stamp = v4l2::mid_exposure(stamp, stamp_source_, exposure_ns_, cfg_.readout_ns);
    if (stats_.delivered > 0 && stamp <= last_stamp_) stamp = last_stamp_ + 1;
    last_stamp_ = stamp;
    meta->t_ns = stamp;
    meta->width = width_;
    meta->height = height_;
    meta->stride = width_;
    meta->sequence = seq;
    ++stats_.delivered;
    return SourceStatus::kOk;
  }
}

}  // namespace plv::drivers
