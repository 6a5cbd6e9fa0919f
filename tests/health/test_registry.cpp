// The warning registry: deduplication, counts, times, capacity, merge, console and record listings.
#include <gtest/gtest.h>

#include <string>

#include "plv/health/registry.hpp"
#include "plv/health/report.hpp"

namespace plv::health {
namespace {

TEST(Registry, DeduplicatesByCodeSourceAndSeverity) {
  Registry reg;
  for (int i = 0; i < 5; ++i) {
    reg.record(Code::kImuGap, Severity::kWarning, "imu0/data.csv", s_to_ns(10.0 + i), "gap %d", i);
  }
  reg.record(Code::kImuGap, Severity::kWarning, "live imu", s_to_ns(3.0), "gap live");
  reg.record(Code::kImuGap, Severity::kRefusal, "imu0/data.csv", kNoTime, "gap refusal");
  ASSERT_EQ(reg.size(), 3);
  EXPECT_EQ(reg[0].count, 5u);
  EXPECT_STREQ(reg[0].message, "gap 0");  // the first occurrence's message is kept
  EXPECT_EQ(reg[0].first_t_ns, s_to_ns(10.0));
  EXPECT_EQ(reg[0].last_t_ns, s_to_ns(14.0));
  EXPECT_EQ(reg[2].first_t_ns, kNoTime);
  EXPECT_EQ(reg.count(Code::kImuGap), 7u);
  EXPECT_EQ(reg.count(Code::kImuGap, Severity::kRefusal), 1u);
  EXPECT_EQ(reg.count(Code::kCameraGap), 0u);
  EXPECT_TRUE(reg.has_refusal());
  EXPECT_EQ(reg.refusals(), 1u);
  EXPECT_EQ(reg.find(Code::kImuGap), &reg[0]);
  EXPECT_EQ(reg.find(Code::kCameraGap), nullptr);
}

TEST(Registry, TruncatesLongMessagesAndSources) {
  Registry reg;
  const std::string longs(1000, 'x');
  reg.record(Code::kImuGap, Severity::kWarning, longs.c_str(), kNoTime, "%s", longs.c_str());
  ASSERT_EQ(reg.size(), 1);
  EXPECT_EQ(std::string(reg[0].message).size(), static_cast<std::size_t>(Finding::kMessageSize - 1));
  EXPECT_EQ(std::string(reg[0].source).size(), static_cast<std::size_t>(Finding::kSourceSize - 1));
  // The same long source dedups against its truncated copy.
  reg.record(Code::kImuGap, Severity::kWarning, longs.c_str(), kNoTime, "again");
  EXPECT_EQ(reg.size(), 1);
  EXPECT_EQ(reg[0].count, 2u);
  reg.record(Code::kImuGap, Severity::kWarning, nullptr, kNoTime, nullptr);
  EXPECT_EQ(reg.size(), 2);
}

TEST(Registry, FullRegistryCountsWhatItCannotStore) {
  Registry reg;
  for (int i = 0; i < Registry::kCapacity; ++i) {
    reg.record(Code::kImuGap, Severity::kWarning, std::to_string(i).c_str(), kNoTime, "w");
  }
  EXPECT_EQ(reg.dropped(), 0u);
  EXPECT_FALSE(reg.has_refusal());
  EXPECT_EQ(reg.record(Code::kClockDomain, Severity::kRefusal, "x", kNoTime, "lost?"), nullptr);
  EXPECT_EQ(reg.dropped(), 1u);
  EXPECT_EQ(reg.dropped_refusals(), 1u);
  EXPECT_TRUE(reg.has_refusal()) << "a refusal must never be lost";
  // Existing findings still count.
  reg.record(Code::kImuGap, Severity::kWarning, "0", kNoTime, "w");
  EXPECT_EQ(reg[0].count, 2u);
  const std::string text = format_console(reg, 4);
  EXPECT_NE(text.find("could not store"), std::string::npos) << text;
}

TEST(Registry, MergeCombinesCountsAndTimes) {
  Registry a, b;
  a.record(Code::kImuGap, Severity::kWarning, "imu", s_to_ns(5.0), "a");
  b.record(Code::kImuGap, Severity::kWarning, "imu", s_to_ns(2.0), "b");
  b.record(Code::kImuGap, Severity::kWarning, "imu", s_to_ns(9.0), "b");
  b.record(Code::kCameraFrozen, Severity::kWarning, "cam", s_to_ns(1.0), "frozen");
  a.merge(b);
  ASSERT_EQ(a.size(), 2);
  EXPECT_EQ(a[0].count, 3u);
  EXPECT_EQ(a[0].first_t_ns, s_to_ns(2.0));
  EXPECT_EQ(a[0].last_t_ns, s_to_ns(9.0));
  EXPECT_STREQ(a[1].message, "frozen");
  a.clear();
  EXPECT_EQ(a.size(), 0);
}

TEST(Report, ConsolePrintsEachFindingOnceWithCountAndSaysHowManyMore) {
  Registry reg;
  for (int i = 0; i < 100; ++i) reg.record(Code::kImuGap, Severity::kWarning, "imu", s_to_ns(i), "gap");
  for (int i = 0; i < 10; ++i) {
    reg.record(Code::kCameraGap, Severity::kWarning, std::to_string(i).c_str(), kNoTime, "cam gap");
  }
  reg.record(Code::kClockDomain, Severity::kRefusal, "imu", kNoTime, "no overlap");
  const std::string text = format_console(reg, 3);
  // Refusal first, then the warnings in order; 3 lines and a tail line.
  EXPECT_EQ(text.find("refusal [clock_domain] imu: no overlap (x1)"), 0u) << text;
  EXPECT_NE(text.find("warning [imu_gap] imu: gap (x100, t 0.000 .. 99.000 s)"), std::string::npos) << text;
  EXPECT_NE(text.find("... and 9 more distinct findings (9 occurrences)"), std::string::npos) << text;
  int lines = 0;
  for (char c : text) lines += c == '\n' ? 1 : 0;
  EXPECT_EQ(lines, 4);
  EXPECT_EQ(format_console(Registry{}, 3), "");
}

TEST(Report, RecordsAreAPlainView) {
  Registry reg;
  reg.record(Code::kImuGap, Severity::kWarning, "imu", s_to_ns(1.5), "gap");
  reg.record(Code::kCalibFocal, Severity::kRefusal, "cam0/sensor.yaml", kNoTime, "fx");
  const auto r = records(reg);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].code, "calib_focal");
  EXPECT_EQ(r[0].severity, "refusal");
  EXPECT_FALSE(r[0].has_time);
  EXPECT_EQ(r[1].code, "imu_gap");
  EXPECT_EQ(r[1].severity, "warning");
  EXPECT_TRUE(r[1].has_time);
  EXPECT_DOUBLE_EQ(r[1].first_t_s, 1.5);
  EXPECT_EQ(r[1].count, 1u);
}

TEST(Report, EveryCodeHasAName) {
  for (int i = 0; i < static_cast<int>(Code::kCount); ++i) {
    EXPECT_STRNE(to_string(static_cast<Code>(i)), "unknown") << i;
  }
}

}  // namespace
}  // namespace plv::health
