#pragma once
// Register-level model of the ADIS16448 behind the SpiTransport interface, for tests: 16-bit word
// protocol (a read request is answered on the next word, writes are byte-wide), burst read 0x3E00 with
// DIAG_STAT .. TEMP_OUT and CRC-16 (when MSC_CTRL bit 4 is set), software reset with its recovery
// time, self-test (MSC_CTRL bit 10 clears after 45 ms; DIAG_STAT holds the result), and an internal
// sample clock of 819.2 Hz driven by a scripted time source. Faults are injectable.
#include <array>
#include <cstdint>

#include "plv/drivers/adis16448.hpp"
#include "plv/drivers/spi_transport.hpp"
#include "plv/platform/fixed_rate_loop.hpp"

namespace plv::test {

/// Scripted time: sleep_until jumps; every SPI word costs 16 us (1 MHz) plus the stall.
class FakeTime final : public platform::TimeSource {
 public:
  plv::TimeNs t = 1000000000;
  plv::TimeNs now() noexcept override { return t; }
  void sleep_until(plv::TimeNs d) noexcept override {
    if (t < d) t = d;
  }
};

struct Adis16448Faults {
  std::uint32_t crc_error_every = 0;   ///< corrupt the CRC of every Nth burst
  std::uint32_t spi_fail_every = 0;    ///< fail every Nth transfer
  bool stuck = false;                  ///< outputs frozen
  std::uint16_t self_test_result = 0;  ///< DIAG_STAT after the self-test (e.g. bit 5 | bit 11)
  bool self_test_hangs = false;        ///< MSC_CTRL bit 10 never clears
  std::uint16_t burst_diag = 0;        ///< DIAG_STAT reported in bursts
  bool silent = false;                 ///< no device: every received word is 0 (like an empty bus)
  std::uint16_t prod_id = 0x4040;
};

class Adis16448Model final : public drivers::SpiTransport {
 public:
  explicit Adis16448Model(FakeTime& time) : time_(time) { reset_registers(); }
  Adis16448Faults faults;

  bool transfer(const std::uint16_t* tx, std::uint16_t* rx, std::size_t n, bool burst) override;
  const char* error() const override { return "model: injected SPI failure"; }

  /// Sample index of the internal 819.2 Hz clock at time t.
  std::int64_t sample_index(plv::TimeNs t) const;
  /// The raw output words (gyro x,y,z, accel x,y,z) of sample k.
  std::array<std::int16_t, 6> raw_sample(std::int64_t k) const;
  std::uint16_t reg(std::uint8_t addr) const { return regs_[(addr & 0x7FU) >> 1U]; }
  std::uint32_t bursts = 0;
  std::uint32_t resets = 0;

 private:
  void reset_registers();
  void write_byte(std::uint8_t addr, std::uint8_t value);
  std::uint16_t read_reg(std::uint8_t addr);
  void update_self_test();

  FakeTime& time_;
  std::array<std::uint16_t, 64> regs_{};
  bool have_pending_ = false;
  std::uint8_t pending_addr_ = 0;
  plv::TimeNs busy_until_ = 0;       // reset recovery
  plv::TimeNs self_test_until_ = 0;  // self-test running
  bool self_test_running_ = false;
  std::int64_t stuck_k_ = -1;
  std::uint32_t transfers_ = 0;
};

}  // namespace plv::test
