#pragma once
// SpiTransport over Linux spidev (/dev/spidevB.C): mode, bits per word and clock set with the
// SPI_IOC_WR_* ioctls and read back to verify; transfers with SPI_IOC_MESSAGE (one spi_ioc_transfer
// per word with cs_change and the stall delay, or one transfer for a burst).
#include <cstdint>
#include <memory>
#include <string>

#include "plv/drivers/error_text.hpp"
#include "plv/drivers/spi_transport.hpp"

namespace plv::drivers {

struct SpidevConfig {
  std::string path = "/dev/spidev0.0";
  std::uint8_t mode = 3;               ///< SPI mode (CPOL|CPHA); the ADIS16448 needs mode 3
  std::uint32_t speed_hz = 1'000'000;  ///< the ADIS16448 allows 2 MHz, 1 MHz for burst reads
  std::uint8_t bits_per_word = 8;
  std::uint16_t stall_us = 9;  ///< chip-select high time between words (ADIS16448: 9 us)
};

class SpidevTransport final : public SpiTransport {
 public:
  /// Opens and configures the device; nullptr + *error (naming the device and the step) on failure.
  static std::unique_ptr<SpidevTransport> open(const SpidevConfig& config, std::string* error);
  ~SpidevTransport() override;
  SpidevTransport(const SpidevTransport&) = delete;
  SpidevTransport& operator=(const SpidevTransport&) = delete;

  static constexpr std::size_t kMaxWords = 32;
  bool transfer(const std::uint16_t* tx, std::uint16_t* rx, std::size_t n, bool burst) override;
  const char* error() const override { return error_.text(); }

  std::uint8_t mode() const { return mode_; }
  std::uint32_t speed_hz() const { return speed_hz_; }
  std::uint8_t bits_per_word() const { return bits_; }

 private:
  SpidevTransport(int fd, const SpidevConfig& c) : fd_(fd), cfg_(c) {}
  int fd_;
  SpidevConfig cfg_;
  std::uint8_t mode_ = 0;
  std::uint32_t speed_hz_ = 0;
  std::uint8_t bits_ = 0;
  ErrorText error_;
};

}  // namespace plv::drivers
