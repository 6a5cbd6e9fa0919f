#pragma once
// The SPI transport the IMU drivers talk through: real hardware (SpidevTransport) or, in tests, a
// register-level model of the device. Words are 16 bits, sent MSB first (ADIS16xxx convention).
#include <cstddef>
#include <cstdint>

namespace plv::drivers {

class SpiTransport {
 public:
  virtual ~SpiTransport() = default;
  /// Full-duplex exchange of n 16-bit words. burst: one chip-select frame for all words (no stall);
  /// otherwise each word is its own chip-select frame followed by the device's stall time. Returns
  /// false on a transport failure (the reason in error()).
  virtual bool transfer(const std::uint16_t* tx, std::uint16_t* rx, std::size_t n, bool burst) = 0;
  virtual const char* error() const = 0;
};

}  // namespace plv::drivers
