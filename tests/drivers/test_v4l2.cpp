// V4L2 camera pieces that need no device: pixel conversion to grey, mid-exposure stamps, and the
// named errors for a missing device and a non-V4L2 file. Streaming from vivid runs in the QEMU guest
// (kernel/test_v4l2_kernel.cpp).
#include <gtest/gtest.h>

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

}  // namespace
