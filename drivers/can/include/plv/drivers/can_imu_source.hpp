#pragma once
// ImuSource over SocketCAN (CAN_RAW) for the protocol of can_imu_protocol.hpp (docs/drivers.md).
//
// The socket gets CAN_RAW_FILTER for the protocol's ids (plus error frames via CAN_RAW_ERR_FILTER),
// CAN_RAW_FD_FRAMES when FD is enabled, SO_TIMESTAMPING software receive stamps and SO_RXQ_OVFL. The
// kernel's stamps are CLOCK_REALTIME; they are converted to CLOCK_MONOTONIC with an offset measured
// between the two clocks (refreshed every second, so an NTP step is followed). The device's
// microsecond counter is unwrapped and mapped to host time by ClockSync from the (device time,
// receive time) pairs; that mapping is the sample's stamp.
//
// Every frame that does not become a validated sample is counted in CanImuStats; read() never blocks
// beyond its timeout and allocates nothing.
#include <cstdint>
#include <memory>
#include <string>

#include "plv/drivers/can_imu_protocol.hpp"
#include "plv/drivers/error_text.hpp"
#include "plv/platform/clock_sync.hpp"
#include "plv/platform/sensor_source.hpp"

namespace plv::drivers {

struct CanImuConfig {
  std::string interface = "can0";
  std::uint32_t base_id = canimu::kDefaultBaseId;
  bool fd = false;               ///< also accept (and enable) CAN FD frames
  int receive_buffer_bytes = 0;  ///< SO_RCVBUF (0: the kernel's default)
  platform::ClockSyncConfig sync{};
  /// No validated sample for this long: read() says so in last_error() (and counts a silent period).
  TimeNs silence_ns = 500 * plv::kNsPerMs;
};

/// Breakdown of everything the source saw (all monotonic counters).
struct CanImuStats {
  std::uint64_t frames = 0;  ///< frames read from the socket
  std::uint64_t unknown_id = 0;
  std::uint64_t wrong_length = 0;  ///< incl. reads of neither CAN_MTU nor CANFD_MTU bytes
  std::uint64_t bad_version = 0;
  std::uint64_t non_finite = 0;
  std::uint64_t remote = 0;
  std::uint64_t error_frames = 0;       ///< controller error frames (reported in last_error)
  std::uint64_t incomplete_groups = 0;  ///< classic samples missing a frame
  std::uint64_t flagged = 0;            ///< samples the device marked saturated / faulty
  std::uint64_t sync_rejected = 0;      ///< samples dropped: device time not increasing
  std::uint64_t sync_outliers = 0;      ///< samples delivered whose arrival was kept out of the clock fit
  std::uint64_t sequence_gaps = 0;      ///< samples missing from the sequence counter
  std::uint64_t kernel_overflow = 0;    ///< frames the kernel dropped (SO_RXQ_OVFL)
  std::uint64_t no_rx_timestamp = 0;    ///< frames without a kernel stamp (the read time was used)
  std::uint64_t silent_periods = 0;     ///< times the sensor went silent for silence_ns
};

class CanImuSource final : public platform::ImuSource {
 public:
  /// Opens a CAN_RAW socket on config.interface. On failure returns nullptr and *error says why.
  static std::unique_ptr<CanImuSource> open(const CanImuConfig& config, std::string* error);
  /// Adopts an already open datagram socket that delivers struct can_frame / canfd_frame records
  /// (tests use a socketpair); no socket options are set.
  static std::unique_ptr<CanImuSource> adopt(int fd, const CanImuConfig& config);

  ~CanImuSource() override;
  CanImuSource(const CanImuSource&) = delete;
  CanImuSource& operator=(const CanImuSource&) = delete;

  platform::SourceStatus read(platform::ImuSample* out, TimeNs timeout_ns) override;
  platform::SourceStats stats() const override;
  const char* last_error() const override { return error_.text(); }

  const CanImuStats& can_stats() const { return can_; }
  const platform::ClockSync& clock_sync() const { return sync_; }

 private:
  CanImuSource(int fd, const CanImuConfig& config);
  enum class Got { kEmpty, kNothing, kSample, kEnd, kFatal };
  Got receive_one(platform::ImuSample* out);
  Got handle_frame(const canimu::Frame& f, TimeNs rx_mono, platform::ImuSample* out);
  Got deliver(const canimu::WireSample& s, TimeNs rx_mono, bool fd, platform::ImuSample* out);
  TimeNs realtime_to_monotonic(TimeNs realtime_ns);
  void update_overflow(std::uint32_t drops);
  void poll_overflow();

  int fd_ = -1;
  CanImuConfig cfg_;
  CanImuStats can_{};
  platform::SourceStats stats_{};
  ErrorText error_;
  canimu::GroupAssembler assembler_;
  platform::ClockSync sync_;
  platform::CounterUnwrapper device_time_;
  platform::CounterUnwrapper seq8_{8};
  platform::CounterUnwrapper seq16_{16};
  bool have_sample_ = false;
  bool last_was_fd_ = false;
  bool fatal_ = false;
  std::int64_t last_seq_ = 0;
  std::int64_t last_device_us_ = 0;
  double period_us_ = 0.0;  // device time between consecutive samples (sequence-unwrap hint)
  TimeNs last_stamp_ = 0;
  TimeNs last_rx_mono_ = 0;
  TimeNs last_valid_mono_ = 0;
  bool silent_reported_ = false;
  std::uint32_t last_overflow_ = 0;
  TimeNs rt_offset_ = 0;  // monotonic - realtime
  TimeNs rt_offset_at_ = 0;
};

}  // namespace plv::drivers
