// SpidevTransport against the real kernel's spidev on QEMU's parallel-port SPI master (spi-lm70llp):
// runs in the QEMU guest, skipped where /dev/spidev0.0 does not exist. There is no slave on that bus
// (every received bit is 0), so the ADIS16448 protocol itself is verified against the device model
// (test_drivers_adis16448); here the driver must report the empty bus by name.
#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

#include "plv/drivers/adis16448.hpp"
#include "plv/drivers/spidev_transport.hpp"

namespace {
using namespace plv::drivers;

#define REQUIRE_SPIDEV() \
  if (access("/dev/spidev0.0", F_OK) != 0) GTEST_SKIP() << "no /dev/spidev0.0 (runs in the QEMU x86_64 guest)"

// spi-lm70llp (a bit-banged master for the LM70 sensor) supports SPI mode 0 only; the ADIS16448 needs
// mode 3, so on this bus mode 3 must be refused by name and the transfers are exercised in mode 0.
TEST(SpiKernel, UnsupportedModeIsANamedError) {
  REQUIRE_SPIDEV();
  SpidevConfig c;
  c.mode = 3;
  std::string err;
  auto t = SpidevTransport::open(c, &err);
  if (t != nullptr) GTEST_SKIP() << "this controller accepts mode 3";
  EXPECT_NE(err.find("SPI_IOC_WR_MODE 3"), std::string::npos) << err;
  EXPECT_NE(err.find("does not support"), std::string::npos) << err;
}

TEST(SpiKernel, SpidevOpensConfiguresAndTransfers) {
  REQUIRE_SPIDEV();
  SpidevConfig c;
  c.mode = 0;
  c.speed_hz = 1'000'000;
  std::string err;
  auto t = SpidevTransport::open(c, &err);
  ASSERT_NE(t, nullptr) << err;
  EXPECT_EQ(t->mode() & 3U, 0U);
  EXPECT_EQ(t->bits_per_word(), 8U);
  EXPECT_GT(t->speed_hz(), 0U);
  const std::uint16_t tx[4] = {0x5600, 0x0000, 0x3E00, 0xFFFF};
  std::uint16_t rx[4] = {1, 1, 1, 1};
  ASSERT_TRUE(t->transfer(tx, rx, 4, false)) << t->error();  // word by word with cs_change + stall
  ASSERT_TRUE(t->transfer(tx, rx, 4, true)) << t->error();   // one burst
  for (auto w : rx) EXPECT_EQ(w, 0U) << "no slave on the lm70llp bus: MISO reads 0";
  EXPECT_FALSE(t->transfer(tx, rx, SpidevTransport::kMaxWords + 1, true));
}

TEST(SpiKernel, Adis16448OnAnEmptyBusIsANamedError) {
  REQUIRE_SPIDEV();
  std::string err;
  SpidevConfig sc;
  sc.mode = 0;  // see above: the only mode this master has
  auto t = SpidevTransport::open(sc, &err);
  ASSERT_NE(t, nullptr) << err;
  Adis16448Config c;
  auto imu = Adis16448::open(*t, plv::platform::system_time_source(), c, &err);
  EXPECT_EQ(imu, nullptr);
  EXPECT_NE(err.find("PROD_ID reads 0x0000"), std::string::npos) << err;
}

TEST(SpiKernel, MissingDeviceIsANamedError) {
  REQUIRE_SPIDEV();
  SpidevConfig c;
  c.path = "/dev/spidev7.7";
  std::string err;
  EXPECT_EQ(SpidevTransport::open(c, &err), nullptr);
  EXPECT_NE(err.find("/dev/spidev7.7"), std::string::npos) << err;
  EXPECT_NE(err.find("No such file"), std::string::npos) << err;
}

}  // namespace
