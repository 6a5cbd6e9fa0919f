// The renderer against independent code: the front end's camera model and sensor.yaml parser, its
// EuRoC reader, and OpenCV's PNG decoder.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "common/temp_dir.hpp"
#include "plv/camera/euroc_cam0.hpp"
#include "plv/drivers/euroc/dataset.hpp"
#include "plv/frontend/camera_yaml.hpp"
#include "plv/render/sequence.hpp"

namespace plv::render {
namespace fs = std::filesystem;
namespace {

// The camera model's two evaluations (plv/camera/camera_model.hpp): the renderer's (expanded polynomial,
// Newton inversion) and the front end's (Horner form, Gauss-Newton with branch checks) agree to rounding.
TEST(RenderAgainstFrontend, CameraModelAgrees) {
  const CameraModel c = euroc_cam0();
  for (double x = -0.9; x <= 0.9; x += 0.15)
    for (double y = -0.6; y <= 0.6; y += 0.1) {
      EXPECT_NEAR((c.pixel_from_normalised_radtan(Vec2(x, y)) - c.pixel_from_normalised(Vec2(x, y))).norm(), 0.0, 1e-9);
    }
  for (int v = 0; v < c.height; v += 53)
    for (int u = 0; u < c.width; u += 47) {
      Vec2 a, b;
      ASSERT_TRUE(c.normalised_from_pixel_newton(Vec2(u, v), &a));
      ASSERT_TRUE(c.normalised_from_pixel(Vec2(u, v), &b));
      EXPECT_NEAR((a - b).norm(), 0.0, 1e-7) << u << "," << v;
    }
}

TEST(RenderAgainstFrontend, CameraYamlMatchesEurocAndParses) {
  const std::string euroc = std::string(PLV_EUROC_DIR) + "/MH_05_difficult_clip/mav0/cam0/sensor.yaml";
  if (!fs::exists(euroc)) GTEST_SKIP() << "EuRoC clips not found at " << PLV_EUROC_DIR;
  CameraModel real;
  std::string err;
  ASSERT_TRUE(plv::frontend::load_camera_yaml(euroc, &real, &err)) << err;
  const CameraModel c = euroc_cam0();
  EXPECT_EQ(c.width, real.width);
  EXPECT_EQ(c.height, real.height);
  EXPECT_EQ(c.fx, real.fx);
  EXPECT_EQ(c.fy, real.fy);
  EXPECT_EQ(c.cx, real.cx);
  EXPECT_EQ(c.cy, real.cy);
  EXPECT_EQ(real.distortion, Distortion::kRadialTangential);
  EXPECT_EQ(c.coeffs, real.coeffs);
  EXPECT_NEAR((c.R_I_C - real.R_I_C).norm(), 0.0, 1e-14);
  EXPECT_EQ(c.p_C_in_I, real.p_C_in_I);
}

TEST(RenderAgainstFrontend, RenderedFolderLoadsWithTheEurocReader) {
  const plv::test::TempDir tmp;  // removed however the test ends
  const fs::path dir = fs::path(tmp.file("seq"));
  SequenceConfig cfg;
  cfg.seconds = 0.5;
  cfg.seed = 3;
  std::string err;
  ASSERT_TRUE(write_sequence(dir.string(), cfg, nullptr, &err)) << err;
  plv::drivers::euroc::EurocSequence s;
  ASSERT_TRUE(s.load((dir / "mav0").string(), &err)) << err;
  EXPECT_EQ(s.cam.width, 752);
  EXPECT_EQ(s.cam.fx, cfg.camera.fx);
  EXPECT_EQ(s.cam.coeffs, cfg.camera.coeffs);
  EXPECT_NEAR((s.cam.R_I_C - cfg.camera.R_I_C).norm(), 0.0, 1e-14);
  ASSERT_EQ(s.images.size(), 10U);
  EXPECT_EQ(s.gt.size(), 101U);
  EXPECT_EQ(s.imu.size(), 101U);
  // The ground truth the reader sees is the configuration's.
  SequenceData d;
  ASSERT_TRUE(make_sequence_data(cfg, &d, &err));
  EXPECT_EQ(s.gt[50].p_I_in_G, d.truth[50].p_I_in_G);
  EXPECT_NEAR(s.gt[50].q_G_I.angularDistance(Eigen::Quaterniond(d.truth[50].R_G_I)), 0.0, 1e-12);
  for (const auto& im : s.images) {
    const cv::Mat m = cv::imread(im.path, cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(m.empty()) << im.path;
    EXPECT_EQ(m.cols, 752);
    EXPECT_EQ(m.rows, 480);
    EXPECT_EQ(m.type(), CV_8UC1);
    cv::Scalar mean, sd;
    cv::meanStdDev(m, mean, sd);
    EXPECT_GT(sd[0], 20.0) << "a textured image";
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace plv::render
