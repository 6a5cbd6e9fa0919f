// The EuRoC replay sources on a small ASL folder written by the test: frames and IMU samples come out in
// order with the dataset's stamps; a truncated, a missing and a wrongly sized PNG are counted drops with
// a message naming the file; a too-small buffer is a configuration error; realtime pacing holds back a
// sample that is not due; paced, the camera decodes ahead (or, if asked, at release); the real clips load with their
// calibration (skipped when absent).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <vector>

#include "common/temp_dir.hpp"
#include "plv/drivers/euroc/replay_source.hpp"
#include "plv/render/png.hpp"

namespace plv::drivers::euroc {
namespace {

using plv::platform::SourceStatus;

const char* kCamYaml =
    "%YAML:1.0\nsensor_type: camera\nT_BS:\n  cols: 4\n  rows: 4\n  data: [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, "
    "0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]\nrate_hz: 20\nresolution: [32, 24]\ncamera_model: pinhole\n"
    "intrinsics: [30.0, 30.0, 16.0, 12.0]\ndistortion_model: radial-tangential\n"
    "distortion_coefficients: [0.0, 0.0, 0.0, 0.0]\n";
const char* kImuYaml =
    "%YAML:1.0\nrate_hz: 200\ngyroscope_noise_density: 1.6968e-04\ngyroscope_random_walk: 1.9393e-05\n"
    "accelerometer_noise_density: 2.0000e-3\naccelerometer_random_walk: 3.0000e-3\n";

void write(const std::string& path, const std::string& text) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

cv::Mat pattern(int w, int h, int k) {
  cv::Mat m(h, w, CV_8UC1);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) m.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>((r * 7 + c * 3 + k * 11) % 256);
  }
  return m;
}

// PNG bytes of an image (plv_render's encoder: no imgcodecs, so this runs on aarch64 too).
std::string png_of(const cv::Mat& m) {
  std::vector<std::uint8_t> png;
  plv::render::encode_png_gray8(m.ptr<std::uint8_t>(0), m.cols, m.rows, &png);
  return std::string(png.begin(), png.end());
}

/// Frames 0..4 at 50 ms: 0 good, 1 truncated, 2 missing, 3 wrong size, 4 good. IMU at 5 ms.
/// In the test's own folder `tmp` (ctest runs the tests of this file in parallel).
std::string make_folder(const plv::test::TempDir& tmp) {
  const std::string mav0 = tmp.file("mav0");
  std::filesystem::create_directories(mav0 + "/cam0/data");
  write(mav0 + "/cam0/sensor.yaml", kCamYaml);
  write(mav0 + "/imu0/sensor.yaml", kImuYaml);
  std::string csv = "#timestamp [ns],filename\r\n";
  for (int k = 0; k < 5; ++k) csv += std::to_string(k * 50'000'000LL) + "," + std::to_string(k) + ".png\r\n";
  write(mav0 + "/cam0/data.csv", csv);
  write(mav0 + "/cam0/data/0.png", png_of(pattern(32, 24, 0)));
  const std::string png = png_of(pattern(32, 24, 1));
  write(mav0 + "/cam0/data/1.png", png.substr(0, png.size() / 2));
  write(mav0 + "/cam0/data/3.png", png_of(pattern(40, 24, 3)));
  write(mav0 + "/cam0/data/4.png", png_of(pattern(32, 24, 4)));
  std::string imu = "#timestamp,w_x,w_y,w_z,a_x,a_y,a_z\n";
  for (int i = 0; i <= 40; ++i)
    imu += std::to_string(i * 5'000'000LL) + ",0.01,0.02," + std::to_string(i) + ",0,0,9.8\n";
  write(mav0 + "/imu0/data.csv", imu);
  return mav0;
}

TEST(EurocReplaySource, FramesAndDropsInOrder) {
  const plv::test::TempDir tmp;
  const std::string dir = make_folder(tmp);
  EurocSequence seq;
  std::string err;
  ASSERT_TRUE(seq.load(dir, &err)) << err;
  ASSERT_EQ(seq.images.size(), 5u);
  ReplayPacer pacer(false);
  EurocCameraSource cam(seq, &pacer);
  ASSERT_EQ(cam.max_image_bytes(), 32u * 24u);
  std::vector<std::uint8_t> buf(cam.max_image_bytes());
  plv::platform::ImageMeta meta;
  ASSERT_EQ(cam.read({buf.data(), buf.size()}, &meta, 0), SourceStatus::kOk) << cam.last_error();
  EXPECT_EQ(meta.t_ns, 0);
  EXPECT_EQ(meta.width, 32u);
  EXPECT_EQ(meta.stride, 32u);
  EXPECT_EQ(buf[5 * 32 + 3], pattern(32, 24, 0).at<std::uint8_t>(5, 3));
  ASSERT_EQ(cam.read({buf.data(), buf.size()}, &meta, 0), SourceStatus::kOk) << cam.last_error();
  EXPECT_EQ(meta.t_ns, 200'000'000);  // frames 1, 2, 3 dropped
  EXPECT_EQ(cam.last_index(), 4u);
  EXPECT_EQ(buf[7 * 32 + 9], pattern(32, 24, 4).at<std::uint8_t>(7, 9));
  EXPECT_EQ(cam.stats().delivered, 2u);
  EXPECT_EQ(cam.stats().dropped, 3u);
  EXPECT_NE(std::string(cam.last_error()).find(dir + "/cam0/data/3.png: image is 40x24"), std::string::npos)
      << cam.last_error();
  EXPECT_EQ(cam.read({buf.data(), buf.size()}, &meta, 0), SourceStatus::kEnd);
}

TEST(EurocReplaySource, TruncatedPngMessage) {
  const plv::test::TempDir tmp;
  const std::string dir = make_folder(tmp);
  EurocSequence seq;
  std::string err;
  ASSERT_TRUE(seq.load(dir, &err)) << err;
  seq.images.erase(seq.images.begin());  // start at the truncated frame; then the missing one
  seq.images.resize(1);
  ReplayPacer pacer(false);
  EurocCameraSource cam(seq, &pacer);
  std::vector<std::uint8_t> buf(cam.max_image_bytes());
  plv::platform::ImageMeta meta;
  EXPECT_EQ(cam.read({buf.data(), buf.size()}, &meta, 0), SourceStatus::kEnd);
  EXPECT_EQ(cam.stats().dropped, 1u);
  EXPECT_EQ(std::string(cam.last_error()),
            dir + "/cam0/data/1.png: cannot decode the PNG: truncated: the file ends after " +
                std::to_string(std::filesystem::file_size(dir + "/cam0/data/1.png")) + " bytes; frame dropped");
}

TEST(EurocReplaySource, SmallBufferIsAnError) {
  const plv::test::TempDir tmp;
  const std::string dir = make_folder(tmp);
  EurocSequence seq;
  std::string err;
  ASSERT_TRUE(seq.load(dir, &err)) << err;
  ReplayPacer pacer(false);
  EurocCameraSource cam(seq, &pacer);
  std::vector<std::uint8_t> buf(100);
  plv::platform::ImageMeta meta;
  EXPECT_EQ(cam.read({buf.data(), buf.size()}, &meta, 0), SourceStatus::kError);
  EXPECT_EQ(cam.stats().errors, 1u);
  EXPECT_NE(std::string(cam.last_error()).find("too small"), std::string::npos);
}

TEST(EurocReplaySource, ImuSamplesAndRealtimePacing) {
  const plv::test::TempDir tmp;
  const std::string dir = make_folder(tmp);
  EurocSequence seq;
  std::string err;
  ASSERT_TRUE(seq.load(dir, &err)) << err;
  ReplayPacer fast(false);
  EurocImuSource imu(seq, &fast, 4);
  plv::platform::ImuSample s;
  for (int i = 0; i <= 40; ++i) {
    ASSERT_EQ(imu.read(&s, 0), SourceStatus::kOk);
    EXPECT_EQ(s.t_ns, i * 5'000'000LL);
    EXPECT_DOUBLE_EQ(s.gyro_rad_s[2], i);
    EXPECT_DOUBLE_EQ(s.accel_m_s2[2], 9.8);
    EXPECT_EQ(s.sequence, static_cast<std::uint64_t>(i + 2));  // CSV line
  }
  EXPECT_EQ(imu.read(&s, 0), SourceStatus::kEnd);
  EXPECT_EQ(imu.stats().delivered, 41u);
  EXPECT_EQ(imu.stats().dropped, 4u);

  // Realtime: the first sample anchors the clock; one 5 ms later is not due on a zero-timeout poll, and
  // is delivered (not lost) once waited for.
  ReplayPacer rt(true);
  EurocImuSource live(seq, &rt);
  ASSERT_EQ(live.read(&s, 0), SourceStatus::kOk);
  ASSERT_EQ(live.read(&s, 0), SourceStatus::kTimeout);
  ASSERT_EQ(live.read(&s, 1'000'000'000), SourceStatus::kOk);
  EXPECT_EQ(s.t_ns, 5'000'000);
}

// Paced, the camera decodes the next frame into the caller's buffer before its release time: a read
// that times out has already written it (and counted the drops before it); the next read with the same
// buffer returns it without decoding again, one with another buffer decodes into that one.
TEST(EurocReplaySource, PacedCameraDecodesAheadIntoTheBuffer) {
  const plv::test::TempDir tmp;
  const std::string dir = make_folder(tmp);
  EurocSequence seq;
  std::string err;
  ASSERT_TRUE(seq.load(dir, &err)) << err;
  for (const bool same_buffer : {true, false}) {
    SCOPED_TRACE(same_buffer ? "same buffer" : "another buffer");
    ReplayPacer rt(true);
    EurocCameraSource cam(seq, &rt);
    ASSERT_TRUE(cam.decode_ahead());
    std::vector<std::uint8_t> a(cam.max_image_bytes()), b(cam.max_image_bytes());
    plv::platform::ImageMeta meta;
    ASSERT_EQ(cam.read({a.data(), a.size()}, &meta, 0), SourceStatus::kOk);  // frame 0 anchors the pacer
    EXPECT_EQ(a[7 * 32 + 9], pattern(32, 24, 0).at<std::uint8_t>(7, 9));
    // Frame 4 is due 200 ms after frame 0: not yet; but it is decoded into a, after the three drops.
    ASSERT_EQ(cam.read({a.data(), a.size()}, &meta, 0), SourceStatus::kTimeout);
    EXPECT_EQ(a[7 * 32 + 9], pattern(32, 24, 4).at<std::uint8_t>(7, 9));
    EXPECT_EQ(cam.stats().dropped, 3u);
    EXPECT_EQ(cam.stats().delivered, 1u);
    std::vector<std::uint8_t>& dst = same_buffer ? a : b;
    ASSERT_EQ(cam.read({dst.data(), dst.size()}, &meta, 1'000'000'000), SourceStatus::kOk);
    EXPECT_EQ(meta.t_ns, 200'000'000);
    EXPECT_EQ(meta.width, 32u);
    EXPECT_EQ(cam.last_index(), 4u);
    EXPECT_EQ(dst, a);
    EXPECT_EQ(cam.stats().dropped, 3u) << "drops are not counted again";
    EXPECT_EQ(cam.stats().delivered, 2u);
    EXPECT_EQ(cam.read({dst.data(), dst.size()}, &meta, 0), SourceStatus::kEnd);
  }
}

// set_decode_ahead(false): the old behaviour, a paced read decodes only once the frame is due.
TEST(EurocReplaySource, PacedCameraCanDecodeAtRelease) {
  const plv::test::TempDir tmp;
  const std::string dir = make_folder(tmp);
  EurocSequence seq;
  std::string err;
  ASSERT_TRUE(seq.load(dir, &err)) << err;
  ReplayPacer rt(true);
  EurocCameraSource cam(seq, &rt);
  cam.set_decode_ahead(false);
  std::vector<std::uint8_t> a(cam.max_image_bytes());
  plv::platform::ImageMeta meta;
  ASSERT_EQ(cam.read({a.data(), a.size()}, &meta, 0), SourceStatus::kOk);
  const std::vector<std::uint8_t> frame0 = a;
  ASSERT_EQ(cam.read({a.data(), a.size()}, &meta, 0), SourceStatus::kTimeout);
  EXPECT_EQ(a, frame0) << "nothing decoded before the release time";
  EXPECT_EQ(cam.stats().dropped, 0u);
  ASSERT_EQ(cam.read({a.data(), a.size()}, &meta, 1'000'000'000), SourceStatus::kOk);
  EXPECT_EQ(meta.t_ns, 200'000'000);
  EXPECT_EQ(a[7 * 32 + 9], pattern(32, 24, 4).at<std::uint8_t>(7, 9));
  EXPECT_EQ(cam.stats().dropped, 3u);
}

TEST(EurocReplaySource, RealClipsLoad) {
  for (const char* clip : {"MH_05_difficult_clip", "V1_01_easy_clip"}) {
    const std::string dir = std::string(PLV_EUROC_DIR) + "/" + clip;
    if (!std::ifstream(dir + "/mav0/cam0/data.csv")) GTEST_SKIP() << "EuRoC clips not found at " << PLV_EUROC_DIR;
    EurocSequence seq;
    std::string err;
    ASSERT_TRUE(seq.load(dir, &err)) << err;
    EXPECT_EQ(seq.log.dropped_rows, 0u) << (seq.log.messages.empty() ? "" : seq.log.messages[0]);
    EXPECT_EQ(seq.log.gaps, 0u);
    EXPECT_EQ(seq.cam.width, 752);
    EXPECT_NEAR(seq.cam.fx, 458.654, 1e-9);
    EXPECT_DOUBLE_EQ(seq.imu_calib.accel_random_walk, 3.0e-3);
    EXPECT_EQ(seq.body.comment, "Asctec Firefly MAV");
    EXPECT_GT(seq.imu.size(), 900u);
    EXPECT_FALSE(seq.gt.empty());
    EXPECT_GE(seq.images.size(), 95u);
  }
}

}  // namespace
}  // namespace plv::drivers::euroc
