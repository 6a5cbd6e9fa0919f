// Image checks on constructed pixel buffers: frozen, black, saturated, size, buffer validity.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "plv/health/image_monitor.hpp"
#include "plv/health/report.hpp"
#include "plv/sim/rng.hpp"

namespace plv::health {
namespace {

/// A textured mono8 frame with fresh sensor noise (each call differs, like a real exposure).
struct Camera {
  int w = 752, h = 480;
  sim::Rng rng{3};  // not std::normal_distribution: see plv/sim/rng.hpp (and docs/results.md, "CI")
  std::vector<std::uint8_t> frame() {
    std::vector<std::uint8_t> img(static_cast<std::size_t>(w) * h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const double v = 128.0 + 60.0 * ((x / 16 + y / 16) % 2 == 0 ? 1.0 : -1.0) + 2.0 * rng.normal();
        img[static_cast<std::size_t>(y) * w + x] = static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0));
      }
    }
    return img;
  }
  ImageView view(const std::vector<std::uint8_t>& img) const { return ImageView{img.data(), w, h, w, 1}; }
};

ImageCheckConfig calib_752x480() {
  ImageCheckConfig c;
  c.expected_width = 752;
  c.expected_height = 480;
  return c;
}

TEST(ImageMonitor, LiveFramesAreOk) {
  Registry reg;
  ImageMonitor m(calib_752x480(), &reg, "cam0");
  Camera cam;
  for (int i = 0; i < 30; ++i) {
    const auto img = cam.frame();
    const ImageStatus st = m.feed(cam.view(img), s_to_ns(0.05 * i), i);
    EXPECT_TRUE(st.usable);
    EXPECT_FALSE(st.frozen || st.black || st.saturated);
  }
  EXPECT_EQ(reg.size(), 0) << format_console(reg);
}

TEST(ImageMonitor, FrozenCameraIsCountedOverConsecutiveFrames) {
  Registry reg;
  ImageMonitor m(calib_752x480(), &reg, "cam0");
  Camera cam;
  const auto still = cam.frame();
  m.feed(cam.view(still), 0, 0);
  m.feed(cam.view(still), 1, 1);  // one repeat: tolerated (a re-delivered buffer)
  EXPECT_FALSE(m.frozen());
  EXPECT_EQ(reg.size(), 0);
  for (int i = 2; i < 30; ++i) m.feed(cam.view(still), i, i);  // 30 identical frames
  EXPECT_TRUE(m.frozen());
  EXPECT_EQ(reg.count(Code::kCameraFrozen, Severity::kWarning), 28u) << format_console(reg);
  const auto fresh = cam.frame();
  EXPECT_FALSE(m.feed(cam.view(fresh), 31, 31).frozen);
  EXPECT_FALSE(m.frozen());
}

TEST(ImageMonitor, OnePixelChangeIsNotFrozenWhenSampled) {
  // A change at a sampled pixel breaks the run: the hash covers every sampled byte.
  Registry reg;
  ImageMonitor m(calib_752x480(), &reg, "cam0");
  Camera cam;
  auto img = cam.frame();
  for (int i = 0; i < 5; ++i) {
    img[0] = static_cast<std::uint8_t>(i);
    EXPECT_FALSE(m.feed(cam.view(img), i, i).frozen);
  }
}

TEST(ImageMonitor, BlackAndSaturatedFrames) {
  Registry reg;
  ImageMonitor m(calib_752x480(), &reg, "cam0");
  Camera cam;
  std::vector<std::uint8_t> black(752 * 480, 3), white(752 * 480, 255);
  for (int i = 0; i < 5; ++i) {
    const ImageStatus st = m.feed(cam.view(black), i, i);
    EXPECT_TRUE(st.black);
    EXPECT_FALSE(st.frozen) << "a black run is reported as black, not frozen";
  }
  EXPECT_TRUE(m.feed(cam.view(white), 6, 6).saturated);
  EXPECT_EQ(reg.count(Code::kImageBlack, Severity::kWarning), 5u);
  EXPECT_EQ(reg.count(Code::kImageSaturated, Severity::kWarning), 1u);
  EXPECT_EQ(reg.count(Code::kCameraFrozen), 0u);
}

TEST(ImageMonitor, SixteenBitImages) {
  Registry reg;
  ImageMonitor m(calib_752x480(), &reg, "cam0");
  std::vector<std::uint16_t> dark(752 * 480, 1000);  // 1000 / 65535: below 10 * 257
  const ImageView v{reinterpret_cast<const std::uint8_t*>(dark.data()), 752, 480, 752 * 2, 2};
  EXPECT_TRUE(m.feed(v, 0, 0).black);
  std::vector<std::uint16_t> mid(752 * 480, 30000);
  const ImageView v2{reinterpret_cast<const std::uint8_t*>(mid.data()), 752, 480, 752 * 2, 2};
  const ImageStatus st = m.feed(v2, 1, 1);
  EXPECT_FALSE(st.black || st.saturated);
}

TEST(ImageMonitor, SizeMismatchTooSmallAndInvalidBuffersAreRefused) {
  Registry reg;
  ImageMonitor m(calib_752x480(), &reg, "cam0");
  std::vector<std::uint8_t> small(16 * 16, 100);
  const ImageStatus st = m.feed(ImageView{small.data(), 16, 16, 16, 1}, 0, 0);
  EXPECT_FALSE(st.usable);
  EXPECT_EQ(reg.count(Code::kImageSizeMismatch, Severity::kRefusal), 1u);
  EXPECT_EQ(reg.count(Code::kImageTooSmall, Severity::kRefusal), 1u);
  EXPECT_FALSE(m.feed(ImageView{nullptr, 752, 480, 752, 1}, 1, 1).usable);
  EXPECT_FALSE(m.feed(ImageView{small.data(), 16, 16, 8, 1}, 2, 2).usable);  // stride < width
  EXPECT_FALSE(m.feed(ImageView{small.data(), -1, 16, 16, 1}, 3, 3).usable);
  EXPECT_EQ(reg.count(Code::kImageBuffer, Severity::kRefusal), 3u) << format_console(reg);
  std::vector<std::uint8_t> other(640 * 480, 100);
  EXPECT_FALSE(m.feed(ImageView{other.data(), 640, 480, 640, 1}, 4, 4).usable);
  EXPECT_EQ(reg.count(Code::kImageSizeMismatch), 2u);
}

TEST(ImageMonitor, StrideAndPaddingAreRespected) {
  // Padding bytes past the row end change between frames; they must not count.
  Registry reg;
  ImageMonitor m(ImageCheckConfig{}, &reg, "cam0");
  const int w = 100, h = 80, stride = 128;
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(stride) * h, 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) buf[static_cast<std::size_t>(y) * stride + x] = static_cast<std::uint8_t>(x + y);
  }
  for (int i = 0; i < 5; ++i) {
    for (int y = 0; y < h; ++y) buf[static_cast<std::size_t>(y) * stride + w + 5] = static_cast<std::uint8_t>(i);
    m.feed(ImageView{buf.data(), w, h, stride, 1}, i, i);
  }
  EXPECT_TRUE(m.frozen());
}

}  // namespace
}  // namespace plv::health
