#include "plv/drivers/spidev_transport.hpp"

#include <fcntl.h>
#include <linux/spi/spidev.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace plv::drivers {

std::unique_ptr<SpidevTransport> SpidevTransport::open(const SpidevConfig& config, std::string* error) {
  auto fail = [&](const char* what, int err, int fd) {
    if (fd >= 0) ::close(fd);
    if (error != nullptr) {
      *error = "spidev '" + config.path + "': " + what + (err != 0 ? std::string(": ") + std::strerror(err) : "");
    }
    return std::unique_ptr<SpidevTransport>();
  };
  if (config.mode > 3) return fail("SPI mode must be 0..3", 0, -1);
  if (config.speed_hz == 0) return fail("SPI clock must be > 0", 0, -1);
  const int fd = ::open(config.path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return fail("open", errno, -1);
  std::uint8_t mode = config.mode;
  std::uint8_t bits = config.bits_per_word;
  std::uint32_t speed = config.speed_hz;
  if (::ioctl(fd, SPI_IOC_WR_MODE, &mode) < 0) {
    const int e = errno;
    const std::string what = "SPI_IOC_WR_MODE " + std::to_string(config.mode) +
                             (e == EINVAL ? " (the controller does not support this SPI mode)" : "");
    return fail(what.c_str(), e, fd);
  }
  if (::ioctl(fd, SPI_IOC_WR_BITS_PER_WORD, &bits) < 0) return fail("SPI_IOC_WR_BITS_PER_WORD", errno, fd);
  if (::ioctl(fd, SPI_IOC_WR_MAX_SPEED_HZ, &speed) < 0) return fail("SPI_IOC_WR_MAX_SPEED_HZ", errno, fd);
  std::unique_ptr<SpidevTransport> t(new SpidevTransport(fd, config));
  if (::ioctl(fd, SPI_IOC_RD_MODE, &t->mode_) < 0 || ::ioctl(fd, SPI_IOC_RD_BITS_PER_WORD, &t->bits_) < 0 ||
      ::ioctl(fd, SPI_IOC_RD_MAX_SPEED_HZ, &t->speed_hz_) < 0) {
    const int e = errno;
    t.reset();
    return fail("reading back the configuration", e, -1);
  }
  if ((t->mode_ & 3U) != config.mode || t->bits_ != config.bits_per_word) {
    t.reset();
    return fail("the controller did not accept the SPI mode / bits per word", 0, -1);
  }
  return t;
}

SpidevTransport::~SpidevTransport() { ::close(fd_); }

bool SpidevTransport::transfer(const std::uint16_t* tx, std::uint16_t* rx, std::size_t n, bool burst) {
  if (n == 0) return true;
  if (n > kMaxWords) {
    error_.set("spidev '%s': transfer of %zu words exceeds %zu", cfg_.path.c_str(), n, kMaxWords);
    return false;
  }
  std::uint8_t out[2 * kMaxWords];
  std::uint8_t in[2 * kMaxWords] = {};
  for (std::size_t i = 0; i < n; ++i) {
    out[2 * i] = static_cast<std::uint8_t>(tx[i] >> 8);  // MSB first
    out[2 * i + 1] = static_cast<std::uint8_t>(tx[i] & 0xFFU);
  }
  spi_ioc_transfer xfer[kMaxWords];
  std::memset(xfer, 0, sizeof xfer);
  const std::size_t n_xfer = burst ? 1 : n;
  for (std::size_t i = 0; i < n_xfer; ++i) {
    xfer[i].tx_buf = reinterpret_cast<std::uintptr_t>(out + 2 * i);
    xfer[i].rx_buf = reinterpret_cast<std::uintptr_t>(in + 2 * i);
    xfer[i].len = static_cast<std::uint32_t>(burst ? 2 * n : 2);
    xfer[i].speed_hz = cfg_.speed_hz;
    xfer[i].bits_per_word = cfg_.bits_per_word;
    if (!burst) {
      xfer[i].cs_change = 1;                // deselect between words ...
      xfer[i].delay_usecs = cfg_.stall_us;  // ... for the stall time
    }
  }
  // SPI_IOC_MESSAGE(n) with a run-time n (the macro sizes a char array by n).
  const auto request = static_cast<unsigned long>(
      _IOC(_IOC_WRITE, SPI_IOC_MAGIC, 0, static_cast<unsigned>(n_xfer * sizeof(spi_ioc_transfer))));
  if (::ioctl(fd_, request, xfer) < 0) {
    error_.set("spidev '%s': SPI_IOC_MESSAGE: %s", cfg_.path.c_str(), std::strerror(errno));
    return false;
  }
  for (std::size_t i = 0; i < n; ++i) rx[i] = static_cast<std::uint16_t>((in[2 * i] << 8) | in[2 * i + 1]);
  return true;
}

}  // namespace plv::drivers
