// CanImuSource against the real kernel's SocketCAN (vcan): run inside the QEMU guest (tests/drivers/
// qemu), skipped where the kernel has no PF_CAN or no vcan0. The guest's /init creates vcan0 (MTU 72,
// CAN FD) and vcan1 (MTU 16, classic only).
#include <gtest/gtest.h>
#include <net/if.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>

#include <string>

#include "plv/drivers/can_imu_source.hpp"
#include "plv/drivers/can_sender.hpp"

namespace {
using namespace plv::drivers;
using plv::kNsPerMs;
using plv::platform::Clock;
using plv::platform::ImuSample;
using plv::platform::SourceStatus;

bool have_vcan(const char* name) {
  const int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0) return false;
  close(s);
  return if_nametoindex(name) != 0;
}

#define REQUIRE_VCAN(name) \
  if (!have_vcan(name)) GTEST_SKIP() << "no SocketCAN interface " name " (runs in the QEMU guest)"

canimu::WireSample sample(std::uint16_t seq) {
  canimu::WireSample s;
  s.seq = seq;
  s.device_time_us = static_cast<std::uint32_t>(Clock::now() / 1000 + 4000000000LL);  // device clock, wraps
  s.gyro_rad_s = {0.001 * seq, -0.5, 1.5};
  s.accel_m_s2 = {0.1, 0.2, 9.8};
  return s;
}

void sleep_ms(int ms) {
  timespec ts{0, ms * 1000000L};
  nanosleep(&ts, nullptr);
}

void send_sample(CanRawSender& tx, const canimu::WireSample& s, bool fd) {
  std::string err;
  if (fd) {
    canimu::Frame f;
    canimu::encode_fd(s, canimu::kDefaultBaseId, &f);
    ASSERT_TRUE(tx.send(f, &err)) << err;
  } else {
    std::array<canimu::Frame, 3> f;
    canimu::encode_classic(s, canimu::kDefaultBaseId, &f);
    for (const auto& x : f) ASSERT_TRUE(tx.send(x, &err)) << err;
  }
}

void round_trip(bool fd) {
  CanImuConfig c;
  c.interface = "vcan0";
  c.fd = fd;
  std::string err;
  auto rx = CanImuSource::open(c, &err);
  ASSERT_NE(rx, nullptr) << err;
  auto tx = CanRawSender::open("vcan0", fd, &err);
  ASSERT_NE(tx, nullptr) << err;
  // Frames the filter must keep out: another id, an extended id.
  canimu::Frame other;
  other.can_id = 0x555;
  other.len = 8;
  ASSERT_TRUE(tx->send(other, &err)) << err;
  other.can_id = 0x100 | canimu::kIdExtendedFlag;
  ASSERT_TRUE(tx->send(other, &err)) << err;
  ImuSample s;
  plv::TimeNs last = 0;
  const int n = 150;
  std::uint64_t unstamped_at_half = 0;
  for (int i = 0; i < n; ++i) {
    if (i == n / 2) unstamped_at_half = rx->can_stats().no_rx_timestamp;
    const plv::TimeNs sent = Clock::now();
    send_sample(*tx, sample(static_cast<std::uint16_t>(i)), fd);
    ASSERT_EQ(rx->read(&s, 200 * kNsPerMs), SourceStatus::kOk) << rx->last_error();
    EXPECT_EQ(s.sequence, static_cast<std::uint64_t>(i));
    EXPECT_NEAR(s.gyro_rad_s[0], 0.001 * i, 1e-3);
    EXPECT_GT(s.t_ns, last);
    // Monotonic host time: after (about) the send, not in the future.
    EXPECT_GT(s.t_ns, sent - 2 * kNsPerMs);
    EXPECT_LE(s.t_ns, Clock::now());
    last = s.t_ns;
    sleep_ms(1);
  }
  const CanImuStats& cs = rx->can_stats();
  EXPECT_EQ(rx->stats().delivered, static_cast<std::uint64_t>(n));
  EXPECT_EQ(rx->stats().dropped, 0U);
  EXPECT_EQ(cs.unknown_id, 0U) << "CAN_RAW_FILTER let foreign frames through";
  // The kernel turns receive stamping on through deferred work (net_enable_timestamp), so the first
  // frames after the first SO_TIMESTAMPING socket may come unstamped (counted, read time used);
  // from then on every frame must carry a stamp.
  EXPECT_LE(unstamped_at_half, 9U);
  EXPECT_EQ(cs.no_rx_timestamp, unstamped_at_half) << "SO_TIMESTAMPING stopped stamping";
  EXPECT_EQ(cs.kernel_overflow, 0U);
  std::printf("  %s: %d samples, sync skew %.1f ppm\n", fd ? "CAN FD" : "classic", n, rx->clock_sync().skew() * 1e6);
}

TEST(CanKernel, ClassicRoundTripFilteredAndStamped) {
  REQUIRE_VCAN("vcan0");
  round_trip(false);
}

TEST(CanKernel, FdRoundTrip) {
  REQUIRE_VCAN("vcan0");
  round_trip(true);
}

TEST(CanKernel, ReceiveQueueOverflowIsCounted) {
  REQUIRE_VCAN("vcan0");
  CanImuConfig c;
  c.interface = "vcan0";
  c.receive_buffer_bytes = 4096;  // the kernel doubles it and keeps a minimum: a few dozen frames
  std::string err;
  auto rx = CanImuSource::open(c, &err);
  ASSERT_NE(rx, nullptr) << err;
  auto tx = CanRawSender::open("vcan0", false, &err);
  ASSERT_NE(tx, nullptr) << err;
  // A 1 kHz device: sample k carries device time t0 + k ms (sent here as fast as the bus takes them).
  const std::uint32_t t0_us = sample(0).device_time_us;
  auto device_sample = [&](std::uint64_t k) {
    canimu::WireSample w = sample(static_cast<std::uint16_t>(k));
    w.device_time_us = t0_us + static_cast<std::uint32_t>(k * 1000);
    return w;
  };
  const plv::TimeNs start = Clock::now();
  const int n = 600;
  for (int i = 0; i < n; ++i) send_sample(*tx, device_sample(static_cast<std::uint64_t>(i)), false);
  ImuSample s;
  std::uint64_t last_seq = 0;
  while (rx->read(&s, 50 * kNsPerMs) == SourceStatus::kOk) last_seq = s.sequence;
  const CanImuStats& cs = rx->can_stats();
  std::printf("  blast of %d samples: delivered %llu, kernel overflow %llu frames, gaps %llu, incomplete %llu\n", n,
              static_cast<unsigned long long>(rx->stats().delivered),
              static_cast<unsigned long long>(cs.kernel_overflow), static_cast<unsigned long long>(cs.sequence_gaps),
              static_cast<unsigned long long>(cs.incomplete_groups));
  EXPECT_GT(cs.kernel_overflow, 0U);
  EXPECT_LT(rx->stats().delivered, static_cast<std::uint64_t>(n));
  // Every frame is either received or counted by the kernel.
  EXPECT_EQ(cs.frames + cs.kernel_overflow, static_cast<std::uint64_t>(3 * n));
  // The lost samples show as a sequence gap once the next sample arrives (within the 8-bit range).
  const std::uint64_t dropped_before = rx->stats().dropped;
  const plv::TimeNs due = start + static_cast<plv::TimeNs>(last_seq + 101) * kNsPerMs;
  while (Clock::now() < due) sleep_ms(1);
  send_sample(*tx, device_sample(last_seq + 101), false);
  ASSERT_EQ(rx->read(&s, 200 * kNsPerMs), SourceStatus::kOk) << rx->last_error();
  EXPECT_EQ(s.sequence, last_seq + 101);
  EXPECT_EQ(rx->stats().dropped, dropped_before + 100);
}

TEST(CanKernel, ConfigurationErrorsAreNamed) {
  REQUIRE_VCAN("vcan0");
  CanImuConfig c;
  c.interface = "nosuch0";
  std::string err;
  EXPECT_EQ(CanImuSource::open(c, &err), nullptr);
  EXPECT_NE(err.find("unknown network interface"), std::string::npos) << err;
  if (if_nametoindex("vcan1") != 0) {
    c.interface = "vcan1";  // MTU 16
    c.fd = true;
    EXPECT_EQ(CanImuSource::open(c, &err), nullptr);
    EXPECT_NE(err.find("MTU"), std::string::npos) << err;
  }
}

TEST(CanKernel, SilentSensorTimesOutWithAMessage) {
  REQUIRE_VCAN("vcan0");
  CanImuConfig c;
  c.interface = "vcan0";
  c.silence_ns = 20 * kNsPerMs;
  std::string err;
  auto rx = CanImuSource::open(c, &err);
  ASSERT_NE(rx, nullptr) << err;
  ImuSample s;
  EXPECT_EQ(rx->read(&s, 50 * kNsPerMs), SourceStatus::kTimeout);
  EXPECT_NE(std::string(rx->last_error()).find("no valid sample"), std::string::npos) << rx->last_error();
}

}  // namespace
