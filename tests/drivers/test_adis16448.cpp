// ADIS16448 driver against the register-level device model (adis16448_model.hpp): start-up sequence,
// scale factors, CRC failures, DIAG_STAT errors, duplicate and stuck data, self-test failure, an empty
// bus, transport failures.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "adis16448_model.hpp"
#include "plv/drivers/adis16448.hpp"

namespace {
using namespace plv::drivers;
using plv::kNsPerMs;
using plv::platform::ImuSample;
using plv::platform::SourceStatus;
using plv::test::Adis16448Model;
using plv::test::FakeTime;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

TEST(Adis16448Crc, MatchesTheReferenceAlgorithm) {
  // Value computed independently (Python, from the algorithm as described in docs/drivers.md).
  const std::uint16_t w[11] = {0x0019, 0xFFF4, 0x0003, 0x0000, 0x0001, 0x04B0, 0x0064, 0x00C8, 0x012C, 0xC350, 0x0010};
  EXPECT_EQ(adis16448::burst_crc(w), 0x64EF);
  std::uint16_t v[11];
  std::copy(w, w + 11, v);
  v[5] ^= 0x0001;  // a single bit flip changes it
  EXPECT_NE(adis16448::burst_crc(v), 0x64EF);
}

TEST(Adis16448Diag, DescribesBits) {
  char buf[192];
  EXPECT_STREQ(adis16448::describe_diag(0, buf, sizeof buf), "no error");
  EXPECT_STREQ(adis16448::describe_diag(0x0808, buf, sizeof buf), "SPI communication failure, gyro y");
  EXPECT_STREQ(adis16448::describe_diag(0x8020, buf, sizeof buf), "self-test failure, accel z");
}

struct Rig {
  FakeTime time;
  Adis16448Model model{time};
  std::unique_ptr<Adis16448> imu;
  std::string err;
  bool open(const Adis16448Config& c = {}) {
    imu = Adis16448::open(model, time, c, &err);
    return imu != nullptr;
  }
};

TEST(Adis16448, StartUpResetsSelfTestsAndEnablesCrc) {
  Rig r;
  ASSERT_TRUE(r.open()) << r.err;
  EXPECT_EQ(r.model.resets, 1U);
  EXPECT_NE(r.model.reg(adis16448::kMscCtrl) & adis16448::kMscCrc, 0);
  EXPECT_EQ(r.model.reg(adis16448::kMscCtrl) & adis16448::kMscSelfTest, 0);
}

TEST(Adis16448, SamplesAreScaledStampedAndSequenced) {
  Rig r;
  ASSERT_TRUE(r.open()) << r.err;
  ImuSample s;
  plv::TimeNs last = 0;
  std::uint64_t last_seq = 0;
  for (int i = 0; i < 200; ++i) {
    ASSERT_EQ(r.imu->read(&s, 100 * kNsPerMs), SourceStatus::kOk) << r.imu->last_error();
    // The model's raw words of the sample it served at (about) the stamp.
    const auto raw = r.model.raw_sample(r.model.sample_index(r.time.now()));
    for (int a = 0; a < 3; ++a) {
      EXPECT_DOUBLE_EQ(s.gyro_rad_s[a], raw[a] * 0.04 * kDeg);
      EXPECT_DOUBLE_EQ(s.accel_m_s2[a], raw[3 + a] * 0.833e-3 * 9.80665);
    }
    if (i > 0) {
      EXPECT_EQ(s.t_ns - last, 5 * kNsPerMs);  // timed polling at 200 Hz
      EXPECT_EQ(s.sequence, last_seq + 1);
    }
    last = s.t_ns;
    last_seq = s.sequence;
  }
  EXPECT_NEAR(s.accel_m_s2[2], 9.80665, 0.01);  // 1200 LSB * 0.833 mg ~ 1 g
  EXPECT_EQ(r.imu->stats().dropped, 0U);
  EXPECT_EQ(r.imu->adis_stats().crc_errors, 0U);
}

TEST(Adis16448, CrcFailuresAreDroppedAndCounted) {
  Rig r;
  ASSERT_TRUE(r.open()) << r.err;
  r.model.faults.crc_error_every = 10;
  ImuSample s;
  std::uint64_t prev = 0;
  std::uint64_t gaps = 0;
  for (int i = 0; i < 180; ++i) {
    ASSERT_EQ(r.imu->read(&s, 100 * kNsPerMs), SourceStatus::kOk) << r.imu->last_error();
    if (i > 0) gaps += s.sequence - prev - 1;
    prev = s.sequence;
  }
  EXPECT_GE(r.imu->adis_stats().crc_errors, 19U);
  EXPECT_EQ(r.imu->stats().dropped, r.imu->adis_stats().crc_errors);
  EXPECT_EQ(gaps, r.imu->adis_stats().crc_errors);  // each shows as a sequence gap
  EXPECT_NE(std::string(r.imu->last_error()).find("CRC"), std::string::npos);
}

TEST(Adis16448, WithoutCrcTheBurstIsShorterAndStillRead) {
  Rig r;
  Adis16448Config c;
  c.crc = false;
  ASSERT_TRUE(r.open(c)) << r.err;
  EXPECT_EQ(r.model.reg(adis16448::kMscCtrl) & adis16448::kMscCrc, 0);
  ImuSample s;
  EXPECT_EQ(r.imu->read(&s, 100 * kNsPerMs), SourceStatus::kOk) << r.imu->last_error();
}

TEST(Adis16448, DiagStatErrorsDropSamples) {
  Rig r;
  ASSERT_TRUE(r.open()) << r.err;
  r.model.faults.burst_diag = adis16448::kDiagSpiFail;
  ImuSample s;
  EXPECT_EQ(r.imu->read(&s, 30 * kNsPerMs), SourceStatus::kTimeout);
  EXPECT_GT(r.imu->adis_stats().diag_errors, 0U);
  EXPECT_EQ(r.imu->stats().dropped, r.imu->adis_stats().diag_errors);
  EXPECT_NE(std::string(r.imu->last_error()).find("SPI communication failure"), std::string::npos)
      << r.imu->last_error();
  r.model.faults.burst_diag = adis16448::kDiagNewMagBaro;  // informational bit: fine
  EXPECT_EQ(r.imu->read(&s, 30 * kNsPerMs), SourceStatus::kOk) << r.imu->last_error();
}

TEST(Adis16448, PollingFasterThanTheSensorNeverDeliversDuplicates) {
  Rig r;
  Adis16448Config c;
  c.poll_period_ns = 500'000;  // 2 kHz polling of an 819.2 Hz sensor
  ASSERT_TRUE(r.open(c)) << r.err;
  ImuSample s;
  std::set<std::int64_t> served;
  for (int i = 0; i < 300; ++i) {
    ASSERT_EQ(r.imu->read(&s, 100 * kNsPerMs), SourceStatus::kOk) << r.imu->last_error();
    EXPECT_TRUE(served.insert(r.model.sample_index(r.time.now())).second) << "sample delivered twice";
  }
  EXPECT_GT(r.imu->adis_stats().duplicates, 100U);
  EXPECT_EQ(r.imu->stats().dropped, 0U);
}

TEST(Adis16448, StuckOutputIsReportedAndNothingIsDelivered) {
  Rig r;
  ASSERT_TRUE(r.open()) << r.err;
  ImuSample s;
  ASSERT_EQ(r.imu->read(&s, 100 * kNsPerMs), SourceStatus::kOk);
  r.model.faults.stuck = true;
  // The first frozen burst is new data once; after that only duplicates.
  int ok = 0;
  for (int i = 0; i < 5; ++i) ok += r.imu->read(&s, 40 * kNsPerMs) == SourceStatus::kOk ? 1 : 0;
  EXPECT_LE(ok, 1);
  EXPECT_EQ(r.imu->adis_stats().stuck_reports, 1U);
  EXPECT_NE(std::string(r.imu->last_error()).find("frozen"), std::string::npos) << r.imu->last_error();
  r.model.faults.stuck = false;
  EXPECT_EQ(r.imu->read(&s, 40 * kNsPerMs), SourceStatus::kOk);
}

TEST(Adis16448, SelfTestFailureIsANamedError) {
  Rig r;
  r.model.faults.self_test_result = adis16448::kDiagSelfTestFail | (1U << 11);  // gyro y
  EXPECT_FALSE(r.open());
  EXPECT_NE(r.err.find("self-test failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("gyro y"), std::string::npos) << r.err;
}

TEST(Adis16448, SelfTestThatNeverCompletesIsAnError) {
  Rig r;
  r.model.faults.self_test_hangs = true;
  EXPECT_FALSE(r.open());
  EXPECT_NE(r.err.find("did not complete"), std::string::npos) << r.err;
}

TEST(Adis16448, EmptyBusAndWrongPartAreNamed) {
  Rig r;
  r.model.faults.silent = true;
  EXPECT_FALSE(r.open());
  EXPECT_NE(r.err.find("PROD_ID reads 0x0000"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nothing answering"), std::string::npos) << r.err;
  Rig w;
  w.model.faults.prod_id = 0x4060;  // an ADIS16460
  EXPECT_FALSE(w.open());
  EXPECT_NE(w.err.find("0x4060"), std::string::npos) << w.err;
}

TEST(Adis16448, TransportFailuresAreCountedThenFatal) {
  Rig r;
  ASSERT_TRUE(r.open()) << r.err;
  r.model.faults.spi_fail_every = 3;  // one transfer in three fails
  ImuSample s;
  for (int i = 0; i < 50; ++i) ASSERT_EQ(r.imu->read(&s, 100 * kNsPerMs), SourceStatus::kOk) << r.imu->last_error();
  EXPECT_GT(r.imu->adis_stats().transport_errors, 10U);
  r.model.faults.spi_fail_every = 1;  // the bus is gone
  EXPECT_EQ(r.imu->read(&s, 1000 * kNsPerMs), SourceStatus::kError);
  EXPECT_NE(std::string(r.imu->last_error()).find("consecutive failed bursts"), std::string::npos)
      << r.imu->last_error();
  EXPECT_EQ(r.imu->read(&s, 10 * kNsPerMs), SourceStatus::kError);  // stays failed
  EXPECT_GE(r.imu->stats().errors, 2U);
}

}  // namespace
