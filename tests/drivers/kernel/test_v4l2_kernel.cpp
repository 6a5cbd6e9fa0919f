// V4l2Camera against the kernel's vivid virtual capture driver: runs in the QEMU guest, skipped where
// /dev/video0 does not exist (the host).
#include <gtest/gtest.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <string>
#include <vector>

#include "plv/drivers/v4l2_camera.hpp"

namespace {
using namespace plv::drivers;
using plv::kNsPerMs;
using plv::platform::Clock;
using plv::platform::ImageBuffer;
using plv::platform::ImageMeta;
using plv::platform::SourceStatus;

#define REQUIRE_VIDEO() \
  if (access("/dev/video0", F_OK) != 0) GTEST_SKIP() << "no /dev/video0 (vivid runs in the QEMU guest)"

V4l2Config config(v4l2::PixelFormat f) {
  V4l2Config c;
  c.formats = {f, f, f};
  c.n_formats = 1;
  c.fps = 30.0;
  return c;
}

TEST(V4l2Kernel, StreamsGreyWithMonotonicStampsAndSequence) {
  REQUIRE_VIDEO();
  std::string err;
  V4l2Config c = config(v4l2::PixelFormat::kGrey);
  c.exposure_ns = 4 * kNsPerMs;
  c.readout_ns = 1 * kNsPerMs;
  // vivid's default, set explicitly: its controls keep what an earlier program (e2e_live.sh) set.
  c.controls = "Timestamp Source=End of Frame";
  auto cam = V4l2Camera::open(c, &err);
  ASSERT_NE(cam, nullptr) << err;
  EXPECT_EQ(cam->controls_applied(), "Timestamp Source=0 (End of Frame)");
  EXPECT_EQ(cam->width(), 640U);
  EXPECT_EQ(cam->height(), 480U);
  EXPECT_GE(cam->buffer_count(), 4U);
  std::vector<std::uint8_t> img(cam->max_image_bytes());
  ImageMeta m;
  plv::TimeNs last = 0;
  std::uint64_t first_seq = 0;
  std::vector<plv::TimeNs> dts;
  const int n = 20;
  for (int i = 0; i < n; ++i) {
    ASSERT_EQ(cam->read(ImageBuffer{img.data(), img.size()}, &m, 1000 * kNsPerMs), SourceStatus::kOk)
        << cam->last_error();
    EXPECT_EQ(m.width, 640U);
    EXPECT_EQ(m.stride, 640U);
    EXPECT_LE(m.t_ns, Clock::now());
    // End-of-frame stamps: mid-exposure is readout + exposure / 2 earlier.
    EXPECT_EQ(cam->stamp_source(), v4l2::StampSource::kEndOfFrame);
    if (i > 0) {
      EXPECT_EQ(m.t_ns, cam->last_buffer_stamp() - 3 * kNsPerMs);
    }
    if (i == 0) first_seq = m.sequence;
    if (i > 0) {
      EXPECT_GT(m.t_ns, last);
      dts.push_back(m.t_ns - last);
    }
    last = m.t_ns;
  }
  // Every sequence number in the span was either delivered or counted as dropped.
  EXPECT_EQ(m.sequence - first_seq + 1, static_cast<std::uint64_t>(n) + cam->v4l2_stats().sequence_gaps);
  EXPECT_EQ(cam->stats().dropped, cam->v4l2_stats().sequence_gaps);
  EXPECT_EQ(cam->v4l2_stats().non_monotonic_stamps, 0U);
  std::sort(dts.begin(), dts.end());
  std::printf("  GREY 640x480: frame interval %.4f s, median stamp step %.2f ms, %llu dropped, source %s\n",
              cam->frame_interval_s(), static_cast<double>(dts[dts.size() / 2]) / 1e6,
              static_cast<unsigned long long>(cam->stats().dropped),
              cam->stamp_source() == v4l2::StampSource::kEndOfFrame ? "end of frame" : "start of exposure");
  EXPECT_GT(*std::max_element(img.begin(), img.end()), *std::min_element(img.begin(), img.end()));
}

TEST(V4l2Kernel, DelayedReadsShowAsCountedDrops) {
  REQUIRE_VIDEO();
  std::string err;
  auto cam = V4l2Camera::open(config(v4l2::PixelFormat::kGrey), &err);
  ASSERT_NE(cam, nullptr) << err;
  std::vector<std::uint8_t> img(cam->max_image_bytes());
  ImageMeta m;
  ASSERT_EQ(cam->read(ImageBuffer{img.data(), img.size()}, &m, 1000 * kNsPerMs), SourceStatus::kOk)
      << cam->last_error();
  const std::uint64_t first = m.sequence;
  // Hold off for 600 ms (~15 frame periods): the 4 queued buffers fill, vivid drops the rest.
  timespec ts{0, 600 * 1000000L};
  nanosleep(&ts, nullptr);
  int delivered = 1;
  for (int i = 0; i < 8; ++i) {
    ASSERT_EQ(cam->read(ImageBuffer{img.data(), img.size()}, &m, 1000 * kNsPerMs), SourceStatus::kOk)
        << cam->last_error();
    ++delivered;
  }
  const std::uint64_t gaps = cam->v4l2_stats().sequence_gaps;
  std::printf("  after a 600 ms stall: %llu frames dropped (sequence %llu..%llu)\n",
              static_cast<unsigned long long>(gaps), static_cast<unsigned long long>(first),
              static_cast<unsigned long long>(m.sequence));
  EXPECT_GE(gaps, 5U);
  EXPECT_EQ(m.sequence - first + 1, static_cast<std::uint64_t>(delivered) + gaps);
  EXPECT_NE(std::string(cam->last_error()).find("dropped"), std::string::npos) << cam->last_error();
}

TEST(V4l2Kernel, YuyvIsConvertedToGrey) {
  REQUIRE_VIDEO();
  std::string err;
  auto cam = V4l2Camera::open(config(v4l2::PixelFormat::kYuyv), &err);
  ASSERT_NE(cam, nullptr) << err;
  EXPECT_EQ(cam->format(), v4l2::PixelFormat::kYuyv);
  std::vector<std::uint8_t> img(cam->max_image_bytes());
  ImageMeta m;
  ASSERT_EQ(cam->read(ImageBuffer{img.data(), img.size()}, &m, 1000 * kNsPerMs), SourceStatus::kOk)
      << cam->last_error();
  EXPECT_GT(*std::max_element(img.begin(), img.end()), *std::min_element(img.begin(), img.end()));
}

TEST(V4l2Kernel, Y10IsUsedOrRefusedByName) {
  REQUIRE_VIDEO();
  std::string err;
  auto cam = V4l2Camera::open(config(v4l2::PixelFormat::kY10), &err);
  if (cam == nullptr) {
    EXPECT_NE(err.find("unsupported pixel format: tried Y10"), std::string::npos) << err;
    EXPECT_NE(err.find("offers"), std::string::npos) << err;
    std::printf("  %s\n", err.c_str());
    return;
  }
  EXPECT_EQ(cam->format(), v4l2::PixelFormat::kY10);
  std::vector<std::uint8_t> img(cam->max_image_bytes());
  ImageMeta m;
  EXPECT_EQ(cam->read(ImageBuffer{img.data(), img.size()}, &m, 1000 * kNsPerMs), SourceStatus::kOk)
      << cam->last_error();
  EXPECT_GT(*std::max_element(img.begin(), img.end()), *std::min_element(img.begin(), img.end()));
  std::printf("  Y10 accepted and streamed through the 10-bit converter\n");
}

TEST(V4l2Kernel, StartOfExposureStampsAreMovedToMidExposure) {
  REQUIRE_VIDEO();
  V4l2Config c = config(v4l2::PixelFormat::kGrey);
  c.exposure_ns = 10 * kNsPerMs;                        // vivid has no exposure control: the configured value is used
  c.controls = "timestamp source = start of exposure";  // names and menu items ignore case
  std::string err;
  auto cam = V4l2Camera::open(c, &err);
  ASSERT_NE(cam, nullptr) << err;
  EXPECT_EQ(cam->controls_applied(), "Timestamp Source=1 (Start of Exposure)");
  std::vector<std::uint8_t> img(cam->max_image_bytes());
  ImageMeta m;
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(cam->read(ImageBuffer{img.data(), img.size()}, &m, 1000 * kNsPerMs), SourceStatus::kOk)
        << cam->last_error();
  }
  EXPECT_EQ(cam->stamp_source(), v4l2::StampSource::kStartOfExposure);
  EXPECT_EQ(m.t_ns, cam->last_buffer_stamp() + 5 * kNsPerMs);  // start of exposure + half of it
  cam.reset();
  c.controls = "Timestamp Source=0";  // back to vivid's default, by value
  cam = V4l2Camera::open(c, &err);
  ASSERT_NE(cam, nullptr) << err;
  EXPECT_EQ(cam->controls_applied(), "Timestamp Source=0 (End of Frame)");
}

TEST(V4l2Kernel, ControlsAreSetByNameOrRefusedByName) {
  REQUIRE_VIDEO();
  V4l2Config c = config(v4l2::PixelFormat::kGrey);
  c.controls = "Test Pattern=16x16 Checkers; Brightness=100";
  std::string err;
  auto cam = V4l2Camera::open(c, &err);
  ASSERT_NE(cam, nullptr) << err;
  EXPECT_EQ(cam->controls_applied(), "Test Pattern=10 (16x16 Checkers); Brightness=100");
  cam.reset();
  struct Case {
    const char* controls;
    const char* expect;
  };
  const Case cases[] = {
      {"No Such Control=1", "control 'No Such Control' not found; the device has: "},
      {"Test Pattern=Plaid", "control 'Test Pattern': no menu item 'Plaid' (items: 75% Colorbar, "},
      {"Brightness=bright", "control 'Brightness': 'bright' is not an integer"},
      {"Brightness=1000", "control 'Brightness': 1000 is outside [0, 255]"},
      {"Brightness", "control 'Brightness': expected Name=value"},
  };
  for (const Case& k : cases) {
    c.controls = k.controls;
    EXPECT_EQ(V4l2Camera::open(c, &err), nullptr) << k.controls;
    EXPECT_NE(err.find("V4L2 camera '/dev/video0': "), std::string::npos) << err;
    EXPECT_NE(err.find(k.expect), std::string::npos) << "got: " << err << "\nfor: " << k.controls;
  }
  // A failed open released the device: it opens again (back to the default pattern).
  c.controls = "Test Pattern=0; Brightness=128";
  cam = V4l2Camera::open(c, &err);
  EXPECT_NE(cam, nullptr) << err;
}

TEST(V4l2Kernel, ReopeningWorksBecauseEveryPathReleasesTheDevice) {
  REQUIRE_VIDEO();
  std::string err;
  for (int i = 0; i < 3; ++i) {
    auto cam = V4l2Camera::open(config(v4l2::PixelFormat::kGrey), &err);
    ASSERT_NE(cam, nullptr) << "open #" << i << ": " << err;
    std::vector<std::uint8_t> small(16);
    ImageMeta m;
    EXPECT_EQ(cam->read(ImageBuffer{small.data(), small.size()}, &m, 100 * kNsPerMs), SourceStatus::kError);
    EXPECT_NE(std::string(cam->last_error()).find("smaller than"), std::string::npos) << cam->last_error();
  }
  // A failed open (bad buffer count is refused before touching the device; a bad format after
  // S_FMT) must release it too.
  V4l2Config bad = config(v4l2::PixelFormat::kGrey);
  bad.width = 0;
  bad.height = 0;
  EXPECT_EQ(V4l2Camera::open(bad, &err), nullptr);
  EXPECT_NE(err.find("the driver offers"), std::string::npos) << err;
  auto cam = V4l2Camera::open(config(v4l2::PixelFormat::kGrey), &err);
  EXPECT_NE(cam, nullptr) << err;
}

}  // namespace
