// CanImuSource's receive path on the host: a SOCK_SEQPACKET socketpair delivers struct can_frame /
// canfd_frame records exactly as a CAN_RAW socket does (without kernel stamps, so the read time is used).
// The same path against the real kernel (vcan) runs under QEMU: test_drivers_can_kernel.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>
#include <string>

#include "plv/drivers/can_imu_source.hpp"

namespace {
using namespace plv::drivers;
using plv::kNsPerMs;
using plv::platform::Clock;
using plv::platform::ImuSample;
using plv::platform::SourceStatus;

class CanPair : public ::testing::Test {
 protected:
  void SetUp() override {
    int sv[2];
    ASSERT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);
    peer_ = sv[1];
    CanImuConfig c;
    c.interface = "pair";
    c.silence_ns = 5 * kNsPerMs;
    src_ = CanImuSource::adopt(sv[0], c);
  }
  void TearDown() override {
    if (peer_ >= 0) close(peer_);
  }
  void send(const canimu::Frame& f) {
    if (f.fd) {
      canfd_frame r{};
      r.can_id = f.can_id;
      r.len = f.len;
      std::memcpy(r.data, f.data.data(), f.len);
      ASSERT_EQ(write(peer_, &r, sizeof r), static_cast<ssize_t>(sizeof r));
    } else {
      can_frame r{};
      r.can_id = f.can_id;
      r.len = f.len;
      std::memcpy(r.data, f.data.data(), f.len);
      ASSERT_EQ(write(peer_, &r, sizeof r), static_cast<ssize_t>(sizeof r));
    }
  }
  canimu::WireSample sample(std::uint16_t seq) {
    canimu::WireSample s;
    s.seq = seq;
    s.device_time_us = static_cast<std::uint32_t>(Clock::now() / 1000 + 123456789);  // device clock offset
    s.gyro_rad_s = {0.01 * seq, 0.2, -0.3};
    s.accel_m_s2 = {0.0, 0.0, 9.81};
    return s;
  }
  void send_classic(const canimu::WireSample& s, int skip = -1) {
    std::array<canimu::Frame, 3> f;
    canimu::encode_classic(s, canimu::kDefaultBaseId, &f);
    for (int i = 0; i < 3; ++i) {
      if (i != skip) send(f[i]);
    }
  }
  int peer_ = -1;
  std::unique_ptr<CanImuSource> src_;
};

TEST_F(CanPair, ClassicSamplesArriveValidatedAndStampedInOrder) {
  ImuSample s;
  plv::TimeNs last = 0;
  for (int i = 0; i < 300; ++i) {  // 300 samples: the 8-bit counter wraps
    const plv::TimeNs before = Clock::now();
    send_classic(sample(static_cast<std::uint16_t>(i)));
    ASSERT_EQ(src_->read(&s, 100 * kNsPerMs), SourceStatus::kOk) << src_->last_error();
    EXPECT_EQ(s.sequence, static_cast<std::uint64_t>(i));
    EXPECT_NEAR(s.gyro_rad_s[0], 0.01 * i, 1e-3);
    EXPECT_NEAR(s.accel_m_s2[2], 9.81, 2e-3);
    EXPECT_GT(s.t_ns, last);
    // The stamp is host monotonic time: between a little before the send and now.
    EXPECT_GT(s.t_ns, before - 5 * kNsPerMs);
    EXPECT_LE(s.t_ns, Clock::now());
    last = s.t_ns;
  }
  EXPECT_EQ(src_->stats().delivered, 300U);
  EXPECT_EQ(src_->stats().dropped, 0U);
  EXPECT_EQ(src_->can_stats().no_rx_timestamp, 900U);
}

TEST_F(CanPair, FdSamples) {
  ImuSample s;
  for (int i = 0; i < 10; ++i) {
    canimu::Frame f;
    canimu::encode_fd(sample(static_cast<std::uint16_t>(65530 + i)), canimu::kDefaultBaseId, &f);
    send(f);
    ASSERT_EQ(src_->read(&s, 100 * kNsPerMs), SourceStatus::kOk) << src_->last_error();
    EXPECT_EQ(s.sequence, 65530U + static_cast<std::uint64_t>(i));  // unwrapped past 65535
  }
  EXPECT_EQ(src_->stats().dropped, 0U);
}

TEST_F(CanPair, MalformedFramesLostFramesAndFlaggedSamplesAreCounted) {
  ImuSample s;
  send_classic(sample(0));
  ASSERT_EQ(src_->read(&s, 100 * kNsPerMs), SourceStatus::kOk);
  canimu::Frame junk;
  junk.can_id = 0x555;
  junk.len = 8;
  send(junk);  // unknown id
  char ten[10] = {};
  ASSERT_EQ(write(peer_, ten, sizeof ten), 10);  // neither CAN_MTU nor CANFD_MTU
  send_classic(sample(1), 2);                    // time frame lost: incomplete group
  canimu::WireSample flagged = sample(2);
  flagged.flags = canimu::kFlagDeviceFault;
  send_classic(flagged);
  send_classic(sample(3));
  ASSERT_EQ(src_->read(&s, 100 * kNsPerMs), SourceStatus::kOk) << src_->last_error();
  EXPECT_EQ(s.sequence, 3U);
  const CanImuStats& c = src_->can_stats();
  EXPECT_EQ(c.unknown_id, 1U);
  EXPECT_EQ(c.wrong_length, 1U);
  EXPECT_EQ(c.incomplete_groups, 1U);
  EXPECT_EQ(c.flagged, 1U);
  EXPECT_EQ(c.sequence_gaps, 1U);        // sample 1 never completed
  EXPECT_EQ(src_->stats().dropped, 2U);  // sample 1 (gap) and sample 2 (flagged)
  EXPECT_EQ(src_->stats().delivered, 2U);
}

TEST_F(CanPair, TimeoutSilenceAndClose) {
  ImuSample s;
  EXPECT_EQ(src_->read(&s, 0), SourceStatus::kTimeout);
  EXPECT_EQ(src_->read(&s, 10 * kNsPerMs), SourceStatus::kTimeout);
  EXPECT_NE(std::string(src_->last_error()).find("no valid sample"), std::string::npos) << src_->last_error();
  EXPECT_EQ(src_->can_stats().silent_periods, 1U);
  close(peer_);
  peer_ = -1;
  EXPECT_EQ(src_->read(&s, 10 * kNsPerMs), SourceStatus::kEnd);
}

TEST(CanImuSourceOpen, UnknownInterfaceIsANamedError) {
  CanImuConfig c;
  c.interface = "nosuchcan7";
  std::string err;
  EXPECT_EQ(CanImuSource::open(c, &err), nullptr);
  // On the host PF_CAN itself is missing; in a guest with SocketCAN the interface is unknown.
  EXPECT_NE(err.find("nosuchcan7"), std::string::npos) << err;
  c.interface = "";
  EXPECT_EQ(CanImuSource::open(c, &err), nullptr);
  EXPECT_NE(err.find("bad interface name"), std::string::npos) << err;
}

}  // namespace
