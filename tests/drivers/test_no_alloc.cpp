// The drivers' read paths allocate nothing: with plv::alloc_counter linked, CanImuSource::read (over
// a socketpair, malformed frames and drops included) and Adis16448::read (against the device model,
// CRC failures included) run while heap allocations are counted.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>

#include "adis16448_model.hpp"
#include "plv/drivers/adis16448.hpp"
#include "plv/drivers/can_imu_source.hpp"
#include "plv/platform/alloc_counter.hpp"

namespace {
using namespace plv::drivers;
using plv::kNsPerMs;
using plv::platform::ImuSample;
using plv::platform::SourceStatus;
namespace alloc_counter = plv::platform::alloc_counter;

TEST(DriversNoAlloc, CanImuSourceRead) {
  int sv[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);
  CanImuConfig c;
  c.interface = "pair";
  c.sync.outlier_below_ns = plv::kNsPerS;  // device times below are not paced like the host's
  auto src = CanImuSource::adopt(sv[0], c);
  // Frames prepared before counting.
  constexpr int kN = 50;
  static can_frame frames[kN][3];
  for (int i = 0; i < kN; ++i) {
    canimu::WireSample s;
    s.seq = static_cast<std::uint16_t>(i);
    s.device_time_us = static_cast<std::uint32_t>(plv::platform::Clock::now() / 1000) + 1000U * i;
    s.accel_m_s2 = {0, 0, 9.81};
    std::array<canimu::Frame, 3> f;
    canimu::encode_classic(s, canimu::kDefaultBaseId, &f);
    for (int k = 0; k < 3; ++k) {
      frames[i][k] = can_frame{};
      frames[i][k].can_id = f[k].can_id;
      frames[i][k].len = f[k].len;
      std::memcpy(frames[i][k].data, f[k].data.data(), f[k].len);
    }
  }
  ImuSample out;
  int ok = 0;
  alloc_counter::start();
  for (int i = 0; i < kN; ++i) {
    const int skip = i % 10 == 3 ? 1 : -1;  // some incomplete groups
    for (int k = 0; k < 3; ++k) {
      if (k != skip) (void)!write(sv[1], &frames[i][k], sizeof(can_frame));
    }
    if (i % 7 == 0) (void)!write(sv[1], "bad", 3);  // wrong size
    if (src->read(&out, 20 * kNsPerMs) == SourceStatus::kOk) ++ok;
  }
  (void)src->read(&out, 0);  // timeout path
  const long n = alloc_counter::stop();
  close(sv[1]);
  EXPECT_EQ(n, 0) << "heap allocations in CanImuSource::read";
  EXPECT_EQ(ok, kN - 5);
  EXPECT_GT(src->can_stats().wrong_length, 0U);
}

TEST(DriversNoAlloc, Adis16448Read) {
  plv::test::FakeTime time;
  plv::test::Adis16448Model model(time);
  std::string err;
  auto imu = Adis16448::open(model, time, Adis16448Config{}, &err);
  ASSERT_NE(imu, nullptr) << err;
  model.faults.crc_error_every = 7;
  ImuSample out;
  int ok = 0;
  alloc_counter::start();
  for (int i = 0; i < 100; ++i) ok += imu->read(&out, 50 * kNsPerMs) == SourceStatus::kOk ? 1 : 0;
  const long n = alloc_counter::stop();
  EXPECT_EQ(n, 0) << "heap allocations in Adis16448::read";
  EXPECT_EQ(ok, 100);
  EXPECT_GT(imu->adis_stats().crc_errors, 0U);
}

}  // namespace
