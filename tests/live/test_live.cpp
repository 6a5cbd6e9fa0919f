// plv_live's YAML configuration (every malformed input a file:line error) and the ASL recorder
// (layout, exact round trip of the IMU rows, refusal to overwrite).
#include <gtest/gtest.h>
#include <unistd.h>

#include <time.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "asl_recorder.hpp"
#include "common/temp_dir.hpp"
#include "live_config.hpp"
#include "png_writer.hpp"
#include "record_only.hpp"

namespace {
using namespace plv::live;

const char* kGood = R"(# live rig
camera:
  device: /dev/video2
  width: 752
  height: 480
  fps: 20
  format: Y10
  exposure_us: 2000   # 2 ms
  controls: Gain=5; Test Pattern=16x16 Checkers
imu:
  type: adis16448
  spi_device: "/dev/spidev1.0"
  rate_hz: 400
record:
  path: /tmp/run
run:
  duration_s: 3.5
  variant: pl-msckf
  rate_hz: 400
  out: /tmp/run_out
)";

TEST(LiveConfig, ReadsAllSections) {
  LiveConfig c;
  std::string err;
  ASSERT_TRUE(parse_live_config(kGood, "good.yaml", &c, &err)) << err;
  EXPECT_EQ(c.camera.device, "/dev/video2");
  EXPECT_EQ(c.camera.width, 752U);
  EXPECT_EQ(c.camera.n_formats, 1U);
  EXPECT_EQ(c.camera.formats[0], plv::drivers::v4l2::PixelFormat::kY10);
  EXPECT_EQ(c.camera.exposure_ns, 2'000'000);
  EXPECT_EQ(c.camera.controls, "Gain=5; Test Pattern=16x16 Checkers");
  EXPECT_EQ(c.imu, ImuKind::kAdis16448);
  EXPECT_EQ(c.spi.path, "/dev/spidev1.0");
  EXPECT_EQ(c.adis.poll_period_ns, 2'500'000);
  EXPECT_EQ(c.record_path, "/tmp/run");
  EXPECT_DOUBLE_EQ(c.duration_s, 3.5);
  EXPECT_EQ(c.variant, "pl-msckf");
  EXPECT_DOUBLE_EQ(c.rate_hz, 400.0);
  EXPECT_EQ(c.out_dir, "/tmp/run_out");
}

TEST(LiveConfig, ErrorsNameFileLineAndKey) {
  struct Case {
    const char* text;
    const char* expect;
  };
  const Case cases[] = {
      {"camera:\n  widht: 10\n", "bad.yaml:2: unknown key 'camera.widht'"},
      {"camera:\n  width: ten\n", "bad.yaml:2: camera.width: expected a number"},
      {"camera:\n  width: 0\n", "camera.width: expected a number in [1, 16384]"},
      {"camera:\n  format: RGB3\n", "camera.format: expected GREY, Y10, YUYV or auto"},
      {"camera:\n  controls: Gain\n", "bad.yaml:2: camera.controls: control 'Gain': expected Name=value"},
      {"imu:\n  type: serial\n", "imu.type: expected can or adis16448"},
      {"imu:\n  fd: yes\n", "imu.fd: expected true or false"},
      {"imu:\n  base_id: 0x800\n", "imu.base_id: expected a number"},
      {"width: 5\n", "bad.yaml:1: top-level 'width' must be a section"},
      {"  width: 5\n", "bad.yaml:1: top-level 'width' must be a section"},             // YAML: an indented document
      {"camera:\n  just text\n", "bad.yaml:1: top-level 'camera' must be a section"},  // camera: "just text"
      {"camera:\n  width: 5\n  width: 6\n", "bad.yaml:3: duplicate key 'camera.width' (first on line 2)"},
      {"run:\n  rate_hz: 0.5\n", "bad.yaml:2: run.rate_hz: expected a number in [1, 2000]"},
  };
  for (const Case& k : cases) {
    LiveConfig c;
    std::string err;
    EXPECT_FALSE(parse_live_config(k.text, "bad.yaml", &c, &err)) << k.text;
    EXPECT_NE(err.find(k.expect), std::string::npos) << "got: " << err << "\nfor: " << k.text;
  }
  LiveConfig c;
  std::string err;
  EXPECT_FALSE(load_live_config("/nonexistent/live.yaml", &c, &err));
  EXPECT_NE(err.find("/nonexistent/live.yaml: cannot open"), std::string::npos) << err;
}

TEST(LiveConfig, FuzzedInputNeverCrashes) {
  std::mt19937 rng(7);
  const std::string alphabet = "camera:imu \n\t#\"'0x12.5-e_abcdefwidth";
  int accepted = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string t = kGood;
    for (int k = 0; k < 4; ++k) t[rng() % t.size()] = alphabet[rng() % alphabet.size()];
    LiveConfig c;
    std::string err;
    if (parse_live_config(t, "fuzz.yaml", &c, &err)) {
      ++accepted;
    } else {
      EXPECT_EQ(err.rfind("fuzz.yaml:", 0), 0U) << err;
    }
  }
  EXPECT_LT(accepted, 3000);
}

TEST(LiveConfig, YamlDetailsANewUserMeets) {
  LiveConfig c;
  std::string err;
  // A UTF-8 byte-order mark (editors on some systems write one) is not part of the first key.
  ASSERT_TRUE(parse_live_config(std::string("\xEF\xBB\xBF") + kGood, "bom.yaml", &c, &err)) << err;
  EXPECT_EQ(c.camera.device, "/dev/video2");
  // '#' starts a comment only after a space; inside quotes it is text.
  ASSERT_TRUE(
      parse_live_config("camera:\n  device: /dev/v4l/by-id/cam#1   # comment\n"
                        "  calibration: \"/data/rig #2/cam0.yaml\"\nrecord:\n  path: 'run # 3'\n",
                        "hash.yaml", &c, &err))
      << err;
  EXPECT_EQ(c.camera.device, "/dev/v4l/by-id/cam#1");
  EXPECT_EQ(c.camera_calibration, "/data/rig #2/cam0.yaml");
  EXPECT_EQ(c.record_path, "run # 3");
  // Empty text and an empty section keep the defaults.
  LiveConfig d;
  ASSERT_TRUE(parse_live_config("# nothing yet\nrecord:\n", "empty.yaml", &d, &err)) << err;
  EXPECT_EQ(d.out_dir, "plv_live_out");
  EXPECT_TRUE(d.record_path.empty());

  struct Case {
    const char* text;
    const char* expect;
  };
  const Case cases[] = {
      {"camera:\n  width: [752, 480]\n", "bad.yaml:2: camera.width: expected a single value, found a list"},
      {"camera:\n  width: \"wide\"\n", "bad.yaml:2: camera.width: expected a number in [1, 16384], got 'wide'"},
      {"camera:\n  width:\n", "bad.yaml:2: camera.width: expected a number in [1, 16384], got ''"},
      {"run:\n  duration_s: .nan\n", "bad.yaml:2: run.duration_s: expected a number"},
      {"run:\n  duration_s: inf\n", "bad.yaml:2: run.duration_s: expected a number"},
      {"cam:\n  width: 5\n", "bad.yaml:1: unknown section 'cam' (camera, imu, record, run)"},
      {"camera:\n  width: 5\ncamera:\n  height: 4\n", "bad.yaml:3: duplicate key 'camera' (first on line 1)"},
      {"camera:\n  device: [/dev/video0\n", "bad.yaml:3: a '[' list is not closed with ']'"},
      {"camera:\n  device: x\x01\n", "bad.yaml:2: control character 0x01"},
      {"camera:\n  width: 5\n---\nrun:\n  rate_hz: 2\n", "bad.yaml:3: more YAML after the document"},
      {",", "bad.yaml:1: more YAML after the document"},
      {"- camera\n", "bad.yaml:1: the file must be a mapping of 'key: value', found a list"},
  };
  for (const Case& k : cases) {
    LiveConfig e;
    EXPECT_FALSE(parse_live_config(k.text, "bad.yaml", &e, &err)) << k.text;
    EXPECT_EQ(err.rfind(k.expect, 0), 0U) << "got: " << err << "\nexpected: " << k.expect;
  }

  const plv::test::TempDir tmp;
  EXPECT_FALSE(load_live_config(tmp.path(), &c, &err));
  EXPECT_EQ(err, tmp.path() + ": is a directory, not a YAML file");
}

TEST(LiveConfig, TruncatedOrByteFlippedFilesGiveCleanErrors) {
  std::mt19937 rng(11);
  const std::string good = kGood;
  int accepted = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string t = good;
    if (i % 2 == 0) {
      t.resize(rng() % (good.size() + 1));  // truncation
    } else {
      for (int k = 0; k < 3; ++k) t[rng() % t.size()] = static_cast<char>(rng() % 256);  // byte flips
    }
    LiveConfig c;
    std::string err;
    if (parse_live_config(t, "cut.yaml", &c, &err)) {
      ++accepted;
    } else {
      EXPECT_EQ(err.rfind("cut.yaml", 0), 0U) << err;
    }
  }
  // Truncations at a line end (or in a comment) are valid configs with defaults for the rest.
  EXPECT_GT(accepted, 0);
  EXPECT_LT(accepted, 3000);
}

bool fake_png(const std::string& path, const std::uint8_t* grey, std::uint32_t w, std::uint32_t h, std::string* error) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(grey), static_cast<std::streamsize>(w) * h);
  if (!f) *error = path + ": write failed";
  return static_cast<bool>(f);
}

std::string read_all(const std::string& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(AslRecorder, WritesTheAslLayoutExactly) {
  const plv::test::TempDir tmp;
  const std::string& root = tmp.path();
  ASSERT_FALSE(root.empty());
  std::string err;
  auto rec = AslRecorder::create(root, fake_png, "", "", &err);
  ASSERT_NE(rec, nullptr) << err;
  plv::platform::ImuSample s;
  s.t_ns = 1403636579758555392;
  s.gyro_rad_s = {0.1, -1.0 / 3.0, 2e-9};
  s.accel_m_s2 = {9.80665, 0.0, -1e300};
  ASSERT_TRUE(rec->add_imu(s, &err)) << err;
  const std::uint8_t px[6] = {1, 2, 3, 4, 5, 6};
  plv::platform::ImageMeta m{1403636579763555584, 3, 2, 3, 7};
  ASSERT_TRUE(rec->add_image(m, px, &err)) << err;
  m.stride = 4;
  EXPECT_FALSE(rec->add_image(m, px, &err));
  ASSERT_TRUE(rec->finish(&err)) << err;
  const std::string imu = read_all(root + "/mav0/imu0/data.csv");
  const std::string cam = read_all(root + "/mav0/cam0/data.csv");
  EXPECT_EQ(cam, "#timestamp [ns],filename\n1403636579763555584,1403636579763555584.png\n");
  EXPECT_EQ(read_all(root + "/mav0/cam0/data/1403636579763555584.png"), std::string("\1\2\3\4\5\6"));
  // The IMU row parses back to the very same doubles.
  const std::string row = imu.substr(imu.find('\n') + 1);
  long long t = 0;
  double v[6];
  ASSERT_EQ(std::sscanf(row.c_str(), "%lld,%lf,%lf,%lf,%lf,%lf,%lf", &t, &v[0], &v[1], &v[2], &v[3], &v[4], &v[5]), 7);
  EXPECT_EQ(t, s.t_ns);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(v[i], s.gyro_rad_s[i]);
    EXPECT_EQ(v[3 + i], s.accel_m_s2[i]);
  }
  // Never overwrites a recording.
  EXPECT_EQ(AslRecorder::create(root, fake_png, "", "", &err), nullptr);
  EXPECT_NE(err.find("exists already"), std::string::npos) << err;
  EXPECT_EQ(AslRecorder::create(root + "/other", fake_png, "/nonexistent/cam.yaml", "", &err), nullptr);
  EXPECT_NE(err.find("cannot open calibration file"), std::string::npos) << err;
}

TEST(PngWriter, DecodesToTheSamePixels) {
  const plv::test::TempDir tmp;
  ASSERT_FALSE(tmp.path().empty());
  // 400 x 300 = 120 300 raw bytes: two stored deflate blocks.
  const std::uint32_t w = 400, h = 300;
  std::vector<std::uint8_t> img(w * h);
  std::mt19937 rng(3);
  for (auto& p : img) p = static_cast<std::uint8_t>(rng());
  const std::string path = tmp.file("a.png");
  std::string err;
  ASSERT_TRUE(write_grey_png(path, img.data(), w, h, &err)) << err;
  const cv::Mat back = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(back.empty()) << "OpenCV could not decode " << path;
  ASSERT_EQ(back.type(), CV_8UC1);
  ASSERT_EQ(back.cols, static_cast<int>(w));
  ASSERT_EQ(back.rows, static_cast<int>(h));
  for (std::uint32_t y = 0; y < h; ++y) {
    for (std::uint32_t x = 0; x < w; ++x) ASSERT_EQ(back.at<std::uint8_t>(y, x), img[y * w + x]) << x << "," << y;
  }
  EXPECT_FALSE(write_grey_png(tmp.file("no/such/dir.png"), img.data(), w, h, &err));
  EXPECT_NE(err.find("cannot create"), std::string::npos) << err;
  EXPECT_FALSE(write_grey_png(path, img.data(), 0, h, &err));
}

}  // namespace

namespace {

TEST(LiveConfig, TheExampleFileParses) {
  plv::live::LiveConfig c;
  std::string err;
  ASSERT_TRUE(plv::live::load_live_config(PLV_LIVE_EXAMPLE, &c, &err)) << err;
  EXPECT_FALSE(c.camera_calibration.empty());
  EXPECT_FALSE(c.imu_calibration.empty());
  EXPECT_EQ(c.variant, "plv-iekf");
  // The file's values (what the earlier hand-written reader gave, compared field by field when the
  // reader moved to yaml-cpp).
  EXPECT_EQ(c.camera.device, "/dev/video0");
  EXPECT_EQ(c.camera.width, 752U);
  EXPECT_EQ(c.camera.height, 480U);
  EXPECT_EQ(c.camera.exposure_ns, 5'000'000);
  EXPECT_EQ(c.camera.n_formats, 3U);  // format: auto
  EXPECT_EQ(c.can.interface, "can0");
  EXPECT_FALSE(c.can.fd);
  EXPECT_EQ(c.can.base_id, 0x100U);
  EXPECT_EQ(c.camera_calibration, "../shared/data/euroc/V1_01_easy_clip/mav0/cam0/sensor.yaml");
  EXPECT_TRUE(c.record_path.empty());
  EXPECT_EQ(c.duration_s, 10.0);
  EXPECT_EQ(c.rate_hz, 200.0);
  EXPECT_EQ(c.out_dir, "plv_live_out");
}

}  // namespace

// --record-only (record_only.hpp) with fake sources in place of the devices: a 200 Hz IMU and a 20 Hz
// camera, stamped on CLOCK_MONOTONIC as the drivers do, stopped by the configured duration. Everything
// they delivered is in the folder (the readers' queues are drained after they stop), pixels exact.
namespace {

class FakeImu final : public plv::platform::ImuSource {
 public:
  plv::platform::SourceStatus read(plv::platform::ImuSample* out, plv::TimeNs timeout_ns) override {
    const plv::TimeNs now = plv::platform::now_ns();
    if (next_ == 0) next_ = now;
    if (next_ > now + timeout_ns) {
      sleep_to(now + timeout_ns);
      return plv::platform::SourceStatus::kTimeout;
    }
    sleep_to(next_);
    out->t_ns = next_;
    out->gyro_rad_s = {0.001 * static_cast<double>(n_), 0.02, -0.03};
    out->accel_m_s2 = {0.1, 0.2, 9.81};
    out->sequence = n_++;
    next_ += 5'000'000;
    ++stats_.delivered;
    return plv::platform::SourceStatus::kOk;
  }
  plv::platform::SourceStats stats() const override { return stats_; }
  const char* last_error() const override { return ""; }
  static void sleep_to(plv::TimeNs t) {
    const timespec ts = plv::platform::to_timespec(t);
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
  }

 private:
  plv::TimeNs next_ = 0;
  std::uint64_t n_ = 0;
  plv::platform::SourceStats stats_;
};

class FakeCamera final : public plv::platform::CameraSource {
 public:
  static constexpr std::uint32_t kW = 64, kH = 48;
  std::size_t max_image_bytes() const override { return kW * kH; }
  plv::platform::SourceStatus read(plv::platform::ImageBuffer dst, plv::platform::ImageMeta* meta,
                                   plv::TimeNs timeout_ns) override {
    const plv::TimeNs now = plv::platform::now_ns();
    if (next_ == 0) next_ = now;
    if (next_ > now + timeout_ns) {
      FakeImu::sleep_to(now + timeout_ns);
      return plv::platform::SourceStatus::kTimeout;
    }
    FakeImu::sleep_to(next_);
    for (std::uint32_t i = 0; i < kW * kH; ++i) dst.data[i] = pixel(n_, i);
    *meta = plv::platform::ImageMeta{next_, kW, kH, kW, n_};
    ++n_;
    next_ += 50'000'000;
    ++stats_.delivered;
    return plv::platform::SourceStatus::kOk;
  }
  plv::platform::SourceStats stats() const override { return stats_; }
  const char* last_error() const override { return ""; }
  static std::uint8_t pixel(std::uint64_t frame, std::uint32_t i) {
    return static_cast<std::uint8_t>((i * 7 + frame * 13) & 0xFF);
  }

 private:
  plv::TimeNs next_ = 0;
  std::uint64_t n_ = 0;
  plv::platform::SourceStats stats_;
};

TEST(RecordOnly, RecordsEverythingTheSourcesDelivered) {
  const plv::test::TempDir tmp;
  const std::string root = tmp.file("rec");  // run_record_only creates it
  plv::live::LiveConfig cfg;
  cfg.record_path = root;
  cfg.duration_s = 1.0;
  FakeImu imu;
  FakeCamera cam;
  std::atomic<bool> stop{false};
  ASSERT_EQ(plv::live::run_record_only(cfg, imu, cam, stop), 0);
  EXPECT_GE(imu.stats().delivered, 150u);  // 1 s at 200 Hz, minus start-up
  EXPECT_GE(cam.stats().delivered, 15u);

  std::ifstream imu_csv(root + "/mav0/imu0/data.csv");
  ASSERT_TRUE(imu_csv) << root;
  std::string line;
  std::uint64_t rows = 0;
  std::getline(imu_csv, line);  // header
  while (std::getline(imu_csv, line)) ++rows;
  EXPECT_EQ(rows, imu.stats().delivered);
  std::ifstream cam_csv(root + "/mav0/cam0/data.csv");
  ASSERT_TRUE(cam_csv);
  std::getline(cam_csv, line);
  std::uint64_t frames = 0;
  while (std::getline(cam_csv, line)) {
    const std::string file = line.substr(line.find(',') + 1);
    const cv::Mat img = cv::imread(root + "/mav0/cam0/data/" + file, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(img.cols, static_cast<int>(FakeCamera::kW)) << file;
    ASSERT_EQ(img.rows, static_cast<int>(FakeCamera::kH)) << file;
    for (std::uint32_t i = 0; i < FakeCamera::kW * FakeCamera::kH; i += 97) {
      ASSERT_EQ(img.data[i], FakeCamera::pixel(frames, i)) << file << " pixel " << i;
    }
    ++frames;
  }
  EXPECT_EQ(frames, cam.stats().delivered);
}

}  // namespace
