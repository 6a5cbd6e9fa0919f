// V4L2 camera pieces that need no device: pixel conversion to grey, mid-exposure stamps, the control
// list syntax (parse_controls, fuzzed), and the named errors for a missing device and a non-V4L2 file. Streaming from
// vivid runs in the QEMU guest (kernel/test_v4l2_kernel.cpp).
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "plv/drivers/frame_convert.hpp"
#include "plv/drivers/v4l2_camera.hpp"

namespace {
using namespace plv::drivers;
using namespace plv::drivers::v4l2;

TEST(FrameConvert, GreyWithPaddedStride) {
  const std::uint32_t w = 5, h = 3, stride = 8;
  std::vector<std::uint8_t> src(stride * h, 0xEE);
  for (std::uint32_t y = 0; y < h; ++y)
    for (std::uint32_t x = 0; x < w; ++x) src[y * stride + x] = static_cast<std::uint8_t>(10 * y + x);
  std::vector<std::uint8_t> dst(w * h, 0);
  ASSERT_TRUE(to_grey(PixelFormat::kGrey, src.data(), src.size(), stride, w, h, dst.data()));
  for (std::uint32_t y = 0; y < h; ++y)
    for (std::uint32_t x = 0; x < w; ++x) EXPECT_EQ(dst[y * w + x], 10 * y + x);
}

TEST(FrameConvert, Y10TakesTheTopEightOfTenBits) {
  const std::uint8_t src[8] = {0xFF, 0x03, 0x00, 0x02, 0x04, 0x00, 0xFF, 0xFF};  // 1023, 512, 4, garbage high bits
  std::uint8_t dst[4] = {};
  ASSERT_TRUE(to_grey(PixelFormat::kY10, src, sizeof src, 8, 4, 1, dst));
  EXPECT_EQ(dst[0], 255);
  EXPECT_EQ(dst[1], 128);
  EXPECT_EQ(dst[2], 1);
  EXPECT_EQ(dst[3], 255);  // only the 10 defined bits count
}

TEST(FrameConvert, YuyvKeepsLuma) {
  const std::uint8_t src[8] = {10, 128, 20, 200, 30, 0, 40, 255};
  std::uint8_t dst[4] = {};
  ASSERT_TRUE(to_grey(PixelFormat::kYuyv, src, sizeof src, 8, 4, 1, dst));
  EXPECT_EQ(dst[0], 10);
  EXPECT_EQ(dst[1], 20);
  EXPECT_EQ(dst[2], 30);
  EXPECT_EQ(dst[3], 40);
}

TEST(FrameConvert, ShortOrInconsistentBuffersAreRefused) {
  std::vector<std::uint8_t> src(100, 0);
  std::vector<std::uint8_t> dst(100, 7);
  EXPECT_FALSE(to_grey(PixelFormat::kGrey, src.data(), 99, 10, 10, 10, dst.data()));  // one byte short
  EXPECT_TRUE(to_grey(PixelFormat::kGrey, src.data(), 100, 10, 10, 10, dst.data()));
  EXPECT_FALSE(to_grey(PixelFormat::kYuyv, src.data(), 100, 10, 10, 5, dst.data()));  // stride < 2 * width
  EXPECT_FALSE(to_grey(PixelFormat::kGrey, src.data(), 100, 10, 0, 10, dst.data()));
}

TEST(FrameConvert, MidExposure) {
  EXPECT_EQ(mid_exposure(1'000'000, StampSource::kStartOfExposure, 400'000, 0), 1'200'000);
  EXPECT_EQ(mid_exposure(1'000'000, StampSource::kEndOfFrame, 400'000, 100'000), 700'000);
}

TEST(V4l2Camera, MissingDeviceAndNonV4l2FileAreNamedErrors) {
  V4l2Config c;
  c.device = "/dev/video-does-not-exist";
  std::string err;
  EXPECT_EQ(V4l2Camera::open(c, &err), nullptr);
  EXPECT_NE(err.find("/dev/video-does-not-exist"), std::string::npos) << err;
  EXPECT_NE(err.find("No such file"), std::string::npos) << err;
  c.device = "/dev/null";
  EXPECT_EQ(V4l2Camera::open(c, &err), nullptr);
  EXPECT_NE(err.find("not a V4L2 device"), std::string::npos) << err;
  c.buffers = 2;
  EXPECT_EQ(V4l2Camera::open(c, &err), nullptr);
  EXPECT_NE(err.find("buffers must be"), std::string::npos) << err;
}

TEST(V4l2Controls, ParsesNameValueLists) {
  std::vector<ControlSetting> c;
  std::string err;
  ASSERT_TRUE(parse_controls("", &c, &err)) << err;
  EXPECT_TRUE(c.empty());
  ASSERT_TRUE(parse_controls("  ", &c, &err)) << err;
  EXPECT_TRUE(c.empty());
  ASSERT_TRUE(parse_controls(" Test Pattern = 16x16 Checkers ;Gain=-3;Exposure Time, Absolute=5", &c, &err)) << err;
  ASSERT_EQ(c.size(), 3U);
  EXPECT_EQ(c[0].name, "Test Pattern");
  EXPECT_EQ(c[0].value, "16x16 Checkers");
  EXPECT_EQ(c[1].name, "Gain");
  EXPECT_EQ(c[1].value, "-3");
  EXPECT_EQ(c[2].name, "Exposure Time, Absolute");
  EXPECT_EQ(c[2].value, "5");
  // A value may hold '=' (the first one separates the name).
  ASSERT_TRUE(parse_controls("A=b=c", &c, &err)) << err;
  ASSERT_EQ(c.size(), 1U);
  EXPECT_EQ(c[0].value, "b=c");
}

TEST(V4l2Controls, MalformedListsAreNamedErrors) {
  struct Case {
    const char* text;
    const char* expect;
  };
  const Case cases[] = {
      {"Gain", "control 'Gain': expected Name=value"},
      {"Gain=", "control 'Gain=': expected Name=value"},
      {"=5", "control '=5': expected Name=value"},
      {"Gain=1;", "control '': expected Name=value"},
      {"Gain=1;;Exposure=2", "control '': expected Name=value"},
      {"gain=1; GAIN=2", "control 'GAIN' is given twice"},
      {"An extremely long control name x=1", "at most 31 characters"},
  };
  for (const Case& k : cases) {
    std::vector<ControlSetting> c(1);
    std::string err;
    EXPECT_FALSE(parse_controls(k.text, &c, &err)) << k.text;
    EXPECT_NE(err.find(k.expect), std::string::npos) << "got: " << err << "\nfor: " << k.text;
    EXPECT_EQ(c.size(), 1U) << "the output is unchanged on an error";
  }
}

TEST(V4l2Controls, FuzzedListsNeverCrash) {
  // Random bytes from a small alphabet of the syntax's characters: parse_controls either succeeds with
  // non-empty, trimmed names and values, or fails with a message.
  std::uint32_t x = 12345;
  const char alphabet[] = "ab =;,\t9-x";
  for (int iter = 0; iter < 20000; ++iter) {
    std::string text;
    const int len = static_cast<int>((x = x * 1664525U + 1013904223U) >> 27);
    for (int i = 0; i < len; ++i) text += alphabet[((x = x * 1664525U + 1013904223U) >> 24) % (sizeof alphabet - 1)];
    std::vector<ControlSetting> c;
    std::string err;
    if (parse_controls(text, &c, &err)) {
      for (const ControlSetting& s : c) {
        EXPECT_FALSE(s.name.empty()) << text;
        EXPECT_FALSE(s.value.empty()) << text;
        EXPECT_NE(s.name.front(), ' ') << text;
        EXPECT_NE(s.value.back(), ' ') << text;
      }
    } else {
      EXPECT_FALSE(err.empty()) << text;
    }
  }
}

}  // namespace
