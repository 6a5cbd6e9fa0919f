#pragma once
// The EuRoC replay as a driver: an ImuSource and a CameraSource (plv/platform/sensor_source.hpp) over a
// loaded EurocSequence, so a replay feeds the same messages into the same code as the live sensors.
//
// Two modes, chosen by the ReplayPacer both sources share:
//   fast:     every read returns the next sample at once; the output depends only on the files, so
//             two runs are bit-identical;
//   realtime: a sample is released when CLOCK_MONOTONIC has advanced as far past the first release as
//             its stamp is past the first stamp; a read whose sample is not due within its timeout
//             returns kTimeout (and releases it on a later call).
// Stamps are the dataset's own (plv time in replay). The camera source reads each PNG into a reused
// byte buffer and decodes it straight into the caller's image buffer (png_gray.hpp, libpng, on every
// target; libpng allocates its own per-file state); a frame that cannot be read or decoded or has the
// wrong size is a counted drop with last_error() naming the file and the reason, and the source moves
// on to the next.
//
// Decode ahead (realtime, the default): a real camera delivers raw pixels at about the frame time; the
// PNG decode is the replay's own cost. So a paced read first decodes the next frame into dst, then
// waits for its release time and returns it: the frame is published at its release time, decoded,
// without a copy. A read that times out leaves the decoded frame in dst and returns it on a later call
// with the same buffer (the pipeline keeps its pool buffer across timeouts; the caller must not change
// its contents in between); a call with another buffer decodes again into that one. Fast mode, and
// set_decode_ahead(false), decode after the release time instead (the old behaviour: then the replay's
// camera stage includes the decode).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "plv/drivers/euroc/dataset.hpp"
#include "plv/platform/sensor_source.hpp"

namespace plv::drivers::euroc {

class ReplayPacer {
 public:
  explicit ReplayPacer(bool realtime) : realtime_(realtime) {}
  bool realtime() const { return realtime_; }
  /// True when a sample stamped t_ns may be released now, waiting at most timeout_ns for it.
  bool wait_until_due(std::int64_t t_ns, std::int64_t timeout_ns);

 private:
  bool realtime_;
  bool anchored_ = false;
  std::int64_t stamp0_ns_ = 0;  ///< dataset stamp of the first release
  std::int64_t wall0_ns_ = 0;   ///< CLOCK_MONOTONIC at the first release
};

class EurocImuSource final : public plv::platform::ImuSource {
 public:
  /// seq and pacer must outlive the source. Drops counted while reading imu0/data.csv are reported in
  /// stats().dropped from the start.
  EurocImuSource(const EurocSequence& seq, ReplayPacer* pacer, std::uint64_t rows_dropped_by_reader = 0);
  plv::platform::SourceStatus read(plv::platform::ImuSample* out, plv::TimeNs timeout_ns) override;
  plv::platform::SourceStats stats() const override { return stats_; }
  const char* last_error() const override { return last_error_.c_str(); }

 private:
  const EurocSequence& seq_;
  ReplayPacer* pacer_;
  std::size_t next_ = 0;
  plv::platform::SourceStats stats_;
  std::string last_error_;
};

class EurocCameraSource final : public plv::platform::CameraSource {
 public:
  EurocCameraSource(const EurocSequence& seq, ReplayPacer* pacer, std::uint64_t frames_dropped_by_reader = 0);
  std::size_t max_image_bytes() const override;
  plv::platform::SourceStatus read(plv::platform::ImageBuffer dst, plv::platform::ImageMeta* meta,
                                   plv::TimeNs timeout_ns) override;
  plv::platform::SourceStats stats() const override { return stats_; }
  const char* last_error() const override { return last_error_.c_str(); }
  /// Index in seq.images of the frame the last kOk returned.
  std::size_t last_index() const { return last_index_; }
  /// Realtime only (fast mode always decodes in read): true (default) decodes the next frame before
  /// waiting for its release; false decodes after the release. Set before the first read.
  void set_decode_ahead(bool on) { decode_ahead_ = on; }
  bool decode_ahead() const { return decode_ahead_; }
  /// Wall time read() has spent in the pacer's wait for release times, cumulative [ns] (0 in fast mode).
  /// The reading thread's own counter: a caller timing read() subtracts it to get the decode alone.
  const std::int64_t* pacing_wait_ns() const { return &wait_ns_; }

 private:
  enum class Decode { kOk, kDropped, kError };
  /// pacer_->wait_until_due, timed into wait_ns_.
  bool wait_due(std::int64_t t_ns, std::int64_t timeout_ns);
  /// Decodes seq.images[k] into dst; a drop or error is counted and named in last_error_.
  Decode decode(std::size_t k, plv::platform::ImageBuffer dst, plv::platform::ImageMeta* meta);
  plv::platform::SourceStatus read_decoded_ahead(plv::platform::ImageBuffer dst, plv::platform::ImageMeta* meta,
                                                 plv::TimeNs timeout_ns);

  const EurocSequence& seq_;
  ReplayPacer* pacer_;
  std::size_t next_ = 0;
  std::size_t last_index_ = 0;
  bool decode_ahead_ = true;
  const std::uint8_t* ahead_dst_ = nullptr;  ///< buffer holding seq.images[next_] decoded (nullptr: none)
  std::size_t ahead_capacity_ = 0;
  plv::platform::ImageMeta ahead_meta_;
  std::vector<std::uint8_t> file_bytes_;  ///< the current PNG file (reused: grows to the largest file)
  plv::platform::SourceStats stats_;
  std::string last_error_;
  std::int64_t wait_ns_ = 0;
};

}  // namespace plv::drivers::euroc
