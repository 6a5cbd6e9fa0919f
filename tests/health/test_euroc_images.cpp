// The image checks on the real EuRoC frames (read in place from ../shared): no finding on the clean
// clips, and a frozen camera (the same real frame 30 times) or a wrong resolution is flagged. Skips when
// the clips are absent.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "plv/drivers/euroc/png_gray.hpp"
#include "plv/health/image_monitor.hpp"
#include "plv/health/report.hpp"

namespace plv::health {
namespace {

std::string euroc_dir() {
  const char* env = std::getenv("PLV_EUROC_DIR");
  return env != nullptr && env[0] != '\0' ? std::string(env) : std::string(PLV_EUROC_DIR);
}

/// The frames' file names from cam0/data.csv (CRLF or LF).
std::vector<std::string> frame_files(const std::string& cam0) {
  std::vector<std::string> out;
  std::ifstream f(cam0 + "/data.csv");
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line.back() == '\r') line.pop_back();
    const auto comma = line.find(',');
    if (comma != std::string::npos) out.push_back(cam0 + "/data/" + line.substr(comma + 1));
  }
  return out;
}

ImageCheckConfig euroc_calibration() {
  ImageCheckConfig c;
  c.expected_width = 752;  // cam0/sensor.yaml resolution
  c.expected_height = 480;
  return c;
}

ImageView view(const cv::Mat& m) {
  return ImageView{m.data, m.cols, m.rows, static_cast<std::ptrdiff_t>(m.step[0]), 1};
}

class EurocImages : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    cam0_ = euroc_dir() + "/" + GetParam() + "/mav0/cam0";
    files_ = frame_files(cam0_);
    if (files_.empty()) GTEST_SKIP() << "EuRoC clips not found at " << euroc_dir() << " (set PLV_EUROC_DIR)";
  }
  std::string cam0_;
  std::vector<std::string> files_;
};

TEST_P(EurocImages, CleanFramesGiveNoFinding) {
  auto reg = std::make_unique<Registry>();
  ImageMonitor m(euroc_calibration(), reg.get(), "cam0");
  for (std::size_t i = 0; i < files_.size(); ++i) {
    cv::Mat img;
    std::string err;
    ASSERT_TRUE(plv::drivers::euroc::read_png_gray8(files_[i], &img, &err)) << err;
    const ImageStatus st = m.feed(view(img), static_cast<TimeNs>(i), static_cast<long>(i));
    EXPECT_TRUE(st.usable);
  }
  EXPECT_EQ(reg->size(), 0) << format_console(*reg);
}

TEST_P(EurocImages, FrozenRealFrameAndWrongResolution) {
  cv::Mat img;
  std::string err;
  ASSERT_TRUE(plv::drivers::euroc::read_png_gray8(files_[files_.size() / 2], &img, &err)) << err;
  auto reg = std::make_unique<Registry>();
  ImageMonitor m(euroc_calibration(), reg.get(), "cam0");
  for (int i = 0; i < 30; ++i) m.feed(view(img), i, i);  // 30 identical frames
  EXPECT_EQ(reg->count(Code::kCameraFrozen, Severity::kWarning), 28u) << format_console(*reg);
  EXPECT_EQ(reg->size(), 1) << format_console(*reg);
  const cv::Mat crop = img(cv::Rect(0, 0, 640, 480)).clone();
  EXPECT_FALSE(m.feed(view(crop), 31, 31).usable);
  EXPECT_EQ(reg->count(Code::kImageSizeMismatch, Severity::kRefusal), 1u);
}

INSTANTIATE_TEST_SUITE_P(Clips, EurocImages, ::testing::Values("MH_05_difficult_clip", "V1_01_easy_clip"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                           return std::string(p.param).substr(0, 5);
                         });

}  // namespace
}  // namespace plv::health
