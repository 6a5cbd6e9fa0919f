// The IMU-over-CAN protocol: round trips, every malformed-frame class, and fuzzing with random frames
// (never a crash; every frame classified; nothing invalid becomes a sample).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "plv/drivers/can_imu_protocol.hpp"

namespace {
using namespace plv::drivers::canimu;

WireSample sample(std::uint16_t seq) {
  WireSample s;
  s.seq = seq;
  s.device_time_us = 0xFFFFFF00U + seq;
  s.gyro_rad_s = {0.1, -2.5, 7.9};
  s.accel_m_s2 = {9.81, -0.3, 60.0};
  return s;
}

TEST(CanImuProtocol, ClassicRoundTripWithinQuantisation) {
  std::array<Frame, 3> f;
  const WireSample s = sample(300);
  EXPECT_EQ(encode_classic(s, kDefaultBaseId, &f), 0);
  EXPECT_EQ(f[0].can_id, 0x100U);
  EXPECT_EQ(f[1].can_id, 0x101U);
  EXPECT_EQ(f[2].can_id, 0x102U);
  GroupAssembler a;
  Group g;
  // Any order within the group.
  EXPECT_FALSE(a.feed(decode(f[2], kDefaultBaseId), &g));
  EXPECT_FALSE(a.feed(decode(f[0], kDefaultBaseId), &g));
  ASSERT_TRUE(a.feed(decode(f[1], kDefaultBaseId), &g));
  EXPECT_EQ(g.seq8, 300 & 0xFF);
  EXPECT_EQ(g.sample.device_time_us, s.device_time_us);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(g.sample.gyro_rad_s[i], s.gyro_rad_s[i], kGyroLsbRadS / 2 + 1e-12);
    EXPECT_NEAR(g.sample.accel_m_s2[i], s.accel_m_s2[i], kAccelLsbMs2 / 2 + 1e-12);
  }
  EXPECT_EQ(a.incomplete_groups(), 0U);
}

TEST(CanImuProtocol, ClippedValuesAreFlaggedSaturated) {
  std::array<Frame, 3> f;
  WireSample s = sample(1);
  s.gyro_rad_s[1] = 20.0;  // beyond 32767 / 2048 = 16 rad/s
  EXPECT_EQ(encode_classic(s, kDefaultBaseId, &f), kFlagSaturated);
  const Part t = decode(f[2], kDefaultBaseId);
  EXPECT_EQ(t.kind, PartKind::kTime);
  EXPECT_EQ(t.flags, kFlagSaturated);
  s = sample(2);
  s.accel_m_s2[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(encode_classic(s, kDefaultBaseId, &f), kFlagSaturated);
}

TEST(CanImuProtocol, FdRoundTripAndNonFiniteRejected) {
  Frame f;
  WireSample s = sample(40000);
  encode_fd(s, kDefaultBaseId, &f);
  EXPECT_TRUE(f.fd);
  EXPECT_EQ(f.len, kFdLen);
  EXPECT_EQ(f.can_id, 0x108U);
  Part p = decode(f, kDefaultBaseId);
  ASSERT_EQ(p.kind, PartKind::kFdSample);
  EXPECT_EQ(p.fd.seq, 40000);
  EXPECT_EQ(p.fd.device_time_us, s.device_time_us);
  for (int i = 0; i < 3; ++i) {
    EXPECT_FLOAT_EQ(static_cast<float>(p.fd.gyro_rad_s[i]), static_cast<float>(s.gyro_rad_s[i]));
    EXPECT_FLOAT_EQ(static_cast<float>(p.fd.accel_m_s2[i]), static_cast<float>(s.accel_m_s2[i]));
  }
  s.gyro_rad_s[2] = std::numeric_limits<double>::infinity();
  encode_fd(s, kDefaultBaseId, &f);
  EXPECT_EQ(decode(f, kDefaultBaseId).kind, PartKind::kNonFinite);
}

TEST(CanImuProtocol, MalformedFramesAreClassified) {
  std::array<Frame, 3> c;
  encode_classic(sample(5), kDefaultBaseId, &c);
  Frame f = c[0];
  f.len = 7;
  EXPECT_EQ(decode(f, kDefaultBaseId).kind, PartKind::kWrongLength);
  f = c[0];
  f.fd = true;  // a classic id as an FD frame
  EXPECT_EQ(decode(f, kDefaultBaseId).kind, PartKind::kWrongLength);
  f = c[0];
  f.can_id = 0x123;
  EXPECT_EQ(decode(f, kDefaultBaseId).kind, PartKind::kUnknownId);
  f = c[0];
  f.can_id |= kIdExtendedFlag;
  EXPECT_EQ(decode(f, kDefaultBaseId).kind, PartKind::kUnknownId);
  f = c[0];
  f.can_id |= kIdRemoteFlag;
  EXPECT_EQ(decode(f, kDefaultBaseId).kind, PartKind::kRemote);
  f = c[2];
  f.data[6] = 2;  // version
  EXPECT_EQ(decode(f, kDefaultBaseId).kind, PartKind::kBadVersion);
  f = c[1];
  f.data[7] = 1;  // reserved
  EXPECT_EQ(decode(f, kDefaultBaseId).kind, PartKind::kBadVersion);
  f = Frame{};
  f.can_id = kIdErrorFlag | 0x40;  // bus off
  const Part e = decode(f, kDefaultBaseId);
  EXPECT_EQ(e.kind, PartKind::kErrorFrame);
  EXPECT_EQ(e.error_class, 0x40U);
  Frame fd;
  encode_fd(sample(1), kDefaultBaseId, &fd);
  fd.len = 24;
  EXPECT_EQ(decode(fd, kDefaultBaseId).kind, PartKind::kWrongLength);
  encode_fd(sample(1), kDefaultBaseId, &fd);
  fd.fd = false;
  EXPECT_EQ(decode(fd, kDefaultBaseId).kind, PartKind::kWrongLength);
  encode_fd(sample(1), kDefaultBaseId, &fd);
  fd.data[0] = 0;
  EXPECT_EQ(decode(fd, kDefaultBaseId).kind, PartKind::kBadVersion);
  // Another base id: the same frames are not ours.
  EXPECT_EQ(decode(c[0], 0x200).kind, PartKind::kUnknownId);
}

TEST(CanImuProtocol, IncompleteAndDuplicateGroupsAreCounted) {
  GroupAssembler a;
  Group g;
  std::array<Frame, 3> f1;
  std::array<Frame, 3> f2;
  encode_classic(sample(1), kDefaultBaseId, &f1);
  encode_classic(sample(2), kDefaultBaseId, &f2);
  EXPECT_FALSE(a.feed(decode(f1[0], kDefaultBaseId), &g));
  EXPECT_FALSE(a.feed(decode(f1[1], kDefaultBaseId), &g));  // time frame of sample 1 lost
  EXPECT_FALSE(a.feed(decode(f2[0], kDefaultBaseId), &g));
  EXPECT_EQ(a.incomplete_groups(), 1U);
  EXPECT_FALSE(a.feed(decode(f2[0], kDefaultBaseId), &g));  // repeated part
  EXPECT_EQ(a.incomplete_groups(), 2U);
  EXPECT_FALSE(a.feed(decode(f2[1], kDefaultBaseId), &g));
  ASSERT_TRUE(a.feed(decode(f2[2], kDefaultBaseId), &g));
  EXPECT_EQ(g.seq8, 2);
  EXPECT_EQ(a.incomplete_groups(), 2U);
}

TEST(CanImuProtocol, FuzzRandomFramesNeverCrashAndNeverYieldInvalidSamples) {
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> len(0, 64);
  std::uniform_int_distribution<int> idsel(0, 9);
  GroupAssembler a;
  int counts[10] = {};
  int completed = 0;
  for (int i = 0; i < 200000; ++i) {
    Frame f;
    const int sel = idsel(rng);
    f.can_id = sel < 9 ? kDefaultBaseId + static_cast<std::uint32_t>(sel) : static_cast<std::uint32_t>(rng());
    if (sel < 9 && (rng() & 7U) == 0) f.can_id |= kIdRemoteFlag;
    if (sel < 9 && (rng() & 15U) == 0) f.can_id |= kIdExtendedFlag;
    f.fd = (rng() & 1U) != 0;
    f.len = static_cast<std::uint8_t>((rng() & 3U) == 0 ? (f.fd ? kFdLen : kClassicLen) : len(rng));
    for (auto& b : f.data) b = static_cast<std::uint8_t>(byte(rng));
    if ((rng() & 1U) != 0) {
      // Mutation: a valid frame (classic part or FD sample) with a few random bytes or its length changed.
      std::array<Frame, 3> c;
      WireSample w = sample(static_cast<std::uint16_t>(rng()));
      encode_classic(w, kDefaultBaseId, &c);
      encode_fd(w, kDefaultBaseId, &f);
      if ((rng() & 1U) != 0) f = c[rng() % 3];
      const unsigned n_mut = rng() % 4;
      for (unsigned m = 0; m < n_mut; ++m) f.data[rng() % f.len] = static_cast<std::uint8_t>(byte(rng));
      if ((rng() & 7U) == 0) f.len = static_cast<std::uint8_t>(len(rng));
    }
    const Part p = decode(f, kDefaultBaseId);
    counts[static_cast<int>(p.kind)]++;
    if (p.kind == PartKind::kFdSample) {
      for (int k = 0; k < 3; ++k) {
        ASSERT_TRUE(std::isfinite(p.fd.gyro_rad_s[k]));
        ASSERT_TRUE(std::isfinite(p.fd.accel_m_s2[k]));
      }
    }
    Group g;
    if (a.feed(p, &g)) ++completed;
  }
  // Every class of outcome occurs, so the fuzzer reaches every branch of the decoder.
  for (int k = 0; k < 10; ++k) EXPECT_GT(counts[k], 0) << part_kind_name(static_cast<PartKind>(k));
  EXPECT_GT(a.incomplete_groups(), 0U);
  EXPECT_LT(completed, 200000 / 3);
}

}  // namespace
