#pragma once
// ADIS16448 IMU over SPI (docs/drivers.md, "ADIS16448"): ImuSource with burst reads.
//
// Start-up: software reset (GLOB_CMD bit 7) and the reset recovery time, PROD_ID check (0x4040),
// internal self-test (MSC_CTRL bit 10, polled until it clears, DIAG_STAT checked), then MSC_CTRL
// configured (CRC-16 appended to the burst) and verified by reading it back. Any failure is a named
// error from open().
//
// Reading: timed polling on the configured period (or on a data-ready signal, see DataReadySignal);
// each burst (command 0x3E00) returns DIAG_STAT, gyro x/y/z, accel x/y/z, mag x/y/z, BARO_OUT, TEMP_OUT
// and CRC-16. A burst is rejected and counted when its CRC fails, DIAG_STAT reports an error, or it
// repeats the previous burst (duplicate: polled before new data); a sensor whose output stays frozen
// longer than stuck_ns is reported. Gyro 0.04 deg/s per LSB, accel 0.833 mg per LSB.
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "plv/drivers/error_text.hpp"
#include "plv/drivers/spi_transport.hpp"
#include "plv/platform/fixed_rate_loop.hpp"
#include "plv/platform/sensor_source.hpp"

namespace plv::drivers {

namespace adis16448 {
inline constexpr std::uint8_t kMscCtrl = 0x34;
inline constexpr std::uint8_t kSmplPrd = 0x36;
inline constexpr std::uint8_t kDiagStat = 0x3C;
inline constexpr std::uint8_t kGlobCmd = 0x3E;
inline constexpr std::uint8_t kProdId = 0x56;
inline constexpr std::uint16_t kProdIdValue = 0x4040;  // 16448
inline constexpr std::uint16_t kBurstCommand = 0x3E00;
inline constexpr std::size_t kBurstWords = 13;  // DIAG_STAT .. TEMP_OUT, CRC
inline constexpr std::uint16_t kMscCrc = 1U << 4;
inline constexpr std::uint16_t kMscSelfTest = 1U << 10;
inline constexpr std::uint16_t kGlobReset = 1U << 7;
// DIAG_STAT bits
inline constexpr std::uint16_t kDiagMagFail = 1U << 0;
inline constexpr std::uint16_t kDiagBaroFail = 1U << 1;
inline constexpr std::uint16_t kDiagSpiFail = 1U << 3;
inline constexpr std::uint16_t kDiagSelfTestFail = 1U << 5;
inline constexpr std::uint16_t kDiagFlashFail = 1U << 6;
inline constexpr std::uint16_t kDiagNewMagBaro = 1U << 7;
inline constexpr std::uint16_t kDiagAxisSelfTestMask = 0xFC00;  // bits 10..15: gyro x,y,z, accel x,y,z
inline constexpr double kGyroDegPerLsb = 0.04;
inline constexpr double kAccelMgPerLsb = 0.833;
inline constexpr double kInternalRateHz = 819.2;

/// CRC-16 of a burst as the ADIS16448 computes it (docs/drivers.md): over the 11 words XGYRO_OUT ..
/// TEMP_OUT (burst[1..11]), low byte first, bits LSB first, polynomial 0x1021, start 0xFFFF, then
/// complemented and byte-swapped.
std::uint16_t burst_crc(const std::uint16_t* words11);
/// Human-readable DIAG_STAT (e.g. "SPI communication failure, self-test: gyro y"); writes into buf.
const char* describe_diag(std::uint16_t diag, char* buf, std::size_t n);
}  // namespace adis16448

/// Optional data-ready line (e.g. a GPIO edge): wait for the next edge up to deadline (plv time).
class DataReadySignal {
 public:
  virtual ~DataReadySignal() = default;
  /// true: an edge at *edge_ns; false: deadline passed.
  virtual bool wait(TimeNs deadline, TimeNs* edge_ns) = 0;
};

struct Adis16448Config {
  TimeNs poll_period_ns = 5 * plv::kNsPerMs;  ///< timed polling period (200 Hz)
  bool crc = true;                            ///< enable and check the burst CRC-16
  bool self_test = true;
  TimeNs stuck_ns = 50 * plv::kNsPerMs;         ///< output frozen this long: reported
  std::uint32_t max_consecutive_failures = 20;  ///< failed bursts in a row: kError
  DataReadySignal* data_ready = nullptr;        ///< if set, read on its edges instead
};

struct Adis16448Stats {
  std::uint64_t bursts = 0;
  std::uint64_t transport_errors = 0;
  std::uint64_t crc_errors = 0;
  std::uint64_t diag_errors = 0;    ///< bursts whose DIAG_STAT reported a failure
  std::uint64_t duplicates = 0;     ///< bursts identical to the previous one (no new data)
  std::uint64_t stuck_reports = 0;  ///< times the output stayed frozen for stuck_ns
  std::uint16_t last_diag = 0;
};

class Adis16448 final : public platform::ImuSource {
 public:
  /// Resets, identifies, self-tests and configures the part. nullptr + *error on failure.
  static std::unique_ptr<Adis16448> open(SpiTransport& spi, platform::TimeSource& time, const Adis16448Config& cfg,
                                         std::string* error);

  platform::SourceStatus read(platform::ImuSample* out, TimeNs timeout_ns) override;
  platform::SourceStats stats() const override { return stats_; }
  const char* last_error() const override { return error_.text(); }
  const Adis16448Stats& adis_stats() const { return adis_; }

 private:
  Adis16448(SpiTransport& spi, platform::TimeSource& time, const Adis16448Config& cfg)
      : spi_(spi), time_(time), cfg_(cfg) {}
  enum class Burst { kSample, kDuplicate, kRejected, kTransport };
  Burst burst(TimeNs stamp, platform::ImuSample* out);

  SpiTransport& spi_;
  platform::TimeSource& time_;
  Adis16448Config cfg_;
  platform::SourceStats stats_{};
  Adis16448Stats adis_{};
  ErrorText error_;
  TimeNs next_poll_ = 0;
  std::array<std::uint16_t, 7> last_data_{};  // gyro, accel, temp words of the previous burst
  bool have_last_ = false;
  TimeNs last_change_ = 0;
  bool stuck_reported_ = false;
  std::uint32_t failures_in_row_ = 0;
  bool fatal_ = false;
  std::uint64_t sequence_ = 0;
};

/// Register access helpers (used by the driver and by tests): 16-bit read (request + next word) and
/// write (two byte writes, low then high).
bool adis_read_register(SpiTransport& spi, std::uint8_t reg, std::uint16_t* value);
bool adis_write_register(SpiTransport& spi, std::uint8_t reg, std::uint16_t value);

}  // namespace plv::drivers
