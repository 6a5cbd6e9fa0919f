#include "plv/drivers/euroc/replay_source.hpp"

#include <time.h>

#include <algorithm>
#include <filesystem>
#include <system_error>

#include "plv/drivers/euroc/png_gray.hpp"
#include "plv/platform/clock.hpp"

namespace plv::drivers::euroc {

using plv::platform::SourceStatus;

bool ReplayPacer::wait_until_due(std::int64_t t_ns, std::int64_t timeout_ns) {
  if (!realtime_) return true;
  const std::int64_t now = plv::platform::now_ns();
  if (!anchored_) {
    anchored_ = true;
    stamp0_ns_ = t_ns;
    wall0_ns_ = now;
    return true;
  }
  const std::int64_t due = wall0_ns_ + (t_ns - stamp0_ns_);
  if (due <= now) return true;
  if (due - now > timeout_ns) {
    if (timeout_ns > 0) {
      const timespec ts = plv::platform::to_timespec(now + timeout_ns);
      clock_nanosleep(plv::platform::Clock::kId, TIMER_ABSTIME, &ts, nullptr);
    }
    return false;
  }
  const timespec ts = plv::platform::to_timespec(due);
  while (clock_nanosleep(plv::platform::Clock::kId, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
  return true;
}

EurocImuSource::EurocImuSource(const EurocSequence& seq, ReplayPacer* pacer, std::uint64_t rows_dropped_by_reader)
    : seq_(seq), pacer_(pacer) {
  stats_.dropped = rows_dropped_by_reader;
}

SourceStatus EurocImuSource::read(plv::platform::ImuSample* out, plv::TimeNs timeout_ns) {
  if (next_ >= seq_.imu.size()) return SourceStatus::kEnd;
  const plv::platform::ImuSample& r = seq_.imu[next_];
  if (!pacer_->wait_until_due(r.t_ns, timeout_ns)) return SourceStatus::kTimeout;
  *out = r;  // the reader's sample as it is: sequence = its row of imu0/data.csv
  ++next_;
  ++stats_.delivered;
  return SourceStatus::kOk;
}

EurocCameraSource::EurocCameraSource(const EurocSequence& seq, ReplayPacer* pacer,
                                     std::uint64_t frames_dropped_by_reader)
    : seq_(seq), pacer_(pacer) {
  stats_.dropped = frames_dropped_by_reader;
}

std::size_t EurocCameraSource::max_image_bytes() const {
  return static_cast<std::size_t>(std::max(seq_.cam.width, 0)) * static_cast<std::size_t>(std::max(seq_.cam.height, 0));
}

EurocCameraSource::Decode EurocCameraSource::decode(std::size_t k, plv::platform::ImageBuffer dst,
                                                    plv::platform::ImageMeta* meta) {
  const ImageEntry& e = seq_.images[k];
  std::error_code ec;
  if (!std::filesystem::is_regular_file(e.path, ec)) {
    ++stats_.dropped;
    last_error_ =
        e.path + ": no such file (listed in cam0/data.csv line " + std::to_string(e.line) + "); frame dropped";
    return Decode::kDropped;
  }
  std::string why;
  if (!read_file_bytes(e.path, &file_bytes_, &why)) {
    ++stats_.dropped;
    last_error_ = e.path + ": " + why + "; frame dropped";
    return Decode::kDropped;
  }
  // Straight into dst when it fits; the size the header declares is checked against sensor.yaml
  // whether or not the decode went through.
  PngSize png;
  const bool decoded = decode_png_gray8(file_bytes_.data(), file_bytes_.size(), dst.data,
                                        dst.data == nullptr ? 0 : dst.capacity, &png, &why);
  const bool header = png.bytes() > 0;
  if (header && (png.width != static_cast<std::uint32_t>(seq_.cam.width) ||
                 png.height != static_cast<std::uint32_t>(seq_.cam.height))) {
    ++stats_.dropped;
    last_error_ = e.path + ": image is " + std::to_string(png.width) + "x" + std::to_string(png.height) +
                  ", cam0/sensor.yaml says " + std::to_string(seq_.cam.width) + "x" + std::to_string(seq_.cam.height) +
                  "; frame dropped";
    return Decode::kDropped;
  }
  if (header && (dst.data == nullptr || dst.capacity < png.bytes())) {
    ++stats_.errors;
    last_error_ = "camera buffer of " + std::to_string(dst.capacity) + " bytes is too small for " + e.path;
    return Decode::kError;
  }
  if (!decoded) {
    ++stats_.dropped;
    last_error_ = e.path + ": cannot decode the PNG: " + why + "; frame dropped";
    return Decode::kDropped;
  }
  meta->t_ns = e.t_ns;
  meta->width = png.width;
  meta->height = png.height;
  meta->stride = png.width;
  meta->sequence = static_cast<std::uint64_t>(e.line);
  return Decode::kOk;
}

bool EurocCameraSource::wait_due(std::int64_t t_ns, std::int64_t timeout_ns) {
  if (!pacer_->realtime()) return true;
  const std::int64_t t0 = plv::platform::now_ns();
  const bool due = pacer_->wait_until_due(t_ns, timeout_ns);
  wait_ns_ += plv::platform::now_ns() - t0;
  return due;
}

SourceStatus EurocCameraSource::read(plv::platform::ImageBuffer dst, plv::platform::ImageMeta* meta,
                                     plv::TimeNs timeout_ns) {
  if (pacer_->realtime() && decode_ahead_) return read_decoded_ahead(dst, meta, timeout_ns);
  while (next_ < seq_.images.size()) {  // wait for the release time, then decode
    if (!wait_due(seq_.images[next_].t_ns, timeout_ns)) return SourceStatus::kTimeout;
    const Decode d = decode(next_, dst, meta);
    if (d == Decode::kDropped) {
      ++next_;
      continue;
    }
    if (d == Decode::kError) return SourceStatus::kError;  // not consumed: the caller's configuration is wrong
    last_index_ = next_++;
    ++stats_.delivered;
    return SourceStatus::kOk;
  }
  return SourceStatus::kEnd;
}

SourceStatus EurocCameraSource::read_decoded_ahead(plv::platform::ImageBuffer dst, plv::platform::ImageMeta* meta,
                                                   plv::TimeNs timeout_ns) {
  // Decode the next good frame into dst now, unless a call that timed out already left it there.
  if (ahead_dst_ == nullptr || ahead_dst_ != dst.data || ahead_capacity_ != dst.capacity) {
    ahead_dst_ = nullptr;
    for (;;) {
      if (next_ >= seq_.images.size()) return SourceStatus::kEnd;
      const Decode d = decode(next_, dst, &ahead_meta_);
      if (d == Decode::kOk) break;
      if (d == Decode::kError) return SourceStatus::kError;
      ++next_;  // a counted drop: decode the one after it
    }
    ahead_dst_ = dst.data;
    ahead_capacity_ = dst.capacity;
  }
  if (!wait_due(ahead_meta_.t_ns, timeout_ns)) return SourceStatus::kTimeout;
  *meta = ahead_meta_;
  ahead_dst_ = nullptr;
  last_index_ = next_++;
  ++stats_.delivered;
  return SourceStatus::kOk;
}

}  // namespace plv::drivers::euroc
