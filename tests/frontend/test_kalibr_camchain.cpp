// Kalibr camchain-imucam.yaml reader: the layout Kalibr writes (EuRoC cam0's calibration as Kalibr
// would print it: T_cam_imu is the inverse of EuRoC's T_BS), read directly and through
// load_camera_yaml; every refusal names file, line and reason; a fuzz run only ever gives a model or
// an error.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <string>

#include "plv/frontend/camera_yaml.hpp"
#include "plv/frontend/kalibr_camchain.hpp"

namespace {

using plv::CameraModel;
using plv::frontend::parse_camera_yaml;
using plv::frontend::parse_kalibr_camchain;

// EuRoC cam0's T_BS (T_I_C), as in its sensor.yaml.
Eigen::Matrix4d euroc_T_I_C() {
  Eigen::Matrix4d T;
  T << 0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975, 0.999557249008, 0.0149672133247,
      0.025715529948, -0.064676986768, -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949, 0, 0, 0, 1;
  return T;
}

std::string row(const Eigen::Matrix4d& T, int r) {
  char b[200];
  std::snprintf(b, sizeof b, "  - [%.17g, %.17g, %.17g, %.17g]\n", T(r, 0), T(r, 1), T(r, 2), T(r, 3));
  return b;
}

/// A camchain as Kalibr writes it, with `extra` lines appended to cam0's block.
std::string camchain(const std::string& dm = "radtan", const std::string& extra = "") {
  const Eigen::Matrix4d T_C_I = euroc_T_I_C().inverse();
  std::string s = "cam0:\n  T_cam_imu:\n";
  for (int r = 0; r < 4; ++r) s += "  " + row(T_C_I, r);
  s += "  cam_overlaps: []\n  camera_model: pinhole\n";
  s += "  distortion_coeffs: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n";
  s += "  distortion_model: " + dm + "\n";
  s += "  intrinsics: [458.654, 457.296, 367.215, 248.375]\n  resolution: [752, 480]\n";
  s += "  rostopic: /cam0/image_raw\n  timeshift_cam_imu: 0.0002\n" + extra;
  return s;
}

TEST(KalibrCamchain, ReadsCam0AndInvertsTCamImu) {
  CameraModel m;
  std::string err;
  ASSERT_TRUE(parse_kalibr_camchain(camchain(), "camchain.yaml", "cam0", &m, &err)) << err;
  EXPECT_EQ(m.width, 752);
  EXPECT_EQ(m.height, 480);
  EXPECT_DOUBLE_EQ(m.fx, 458.654);
  EXPECT_DOUBLE_EQ(m.cy, 248.375);
  EXPECT_DOUBLE_EQ(m.coeffs[0], -0.28340811);
  EXPECT_EQ(m.distortion, plv::Distortion::kRadialTangential);
  const Eigen::Matrix4d T = euroc_T_I_C();
  EXPECT_LT((m.R_I_C - T.topLeftCorner<3, 3>()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((m.p_C_in_I - T.topRightCorner<3, 1>()).cwiseAbs().maxCoeff(), 1e-9);
  // The same through the general camera reader (it recognises the layout).
  CameraModel g;
  ASSERT_TRUE(parse_camera_yaml(camchain(), "camchain.yaml", &g, &err)) << err;
  EXPECT_EQ(g.R_I_C, m.R_I_C);
  EXPECT_EQ(g.p_C_in_I, m.p_C_in_I);
  EXPECT_TRUE(plv::frontend::looks_like_kalibr_camchain(camchain()));
  EXPECT_FALSE(plv::frontend::looks_like_kalibr_camchain("resolution: [752, 480]\n"));
}

TEST(KalibrCamchain, DistortionModels) {
  CameraModel m;
  std::string err;
  ASSERT_TRUE(parse_kalibr_camchain(camchain("equidistant"), "c", "cam0", &m, &err)) << err;
  EXPECT_EQ(m.distortion, plv::Distortion::kEquidistant);
  EXPECT_FALSE(parse_kalibr_camchain(camchain("none"), "c", "cam0", &m, &err));  // non-zero coefficients
  EXPECT_NE(err.find("non-zero"), std::string::npos) << err;
  EXPECT_FALSE(parse_kalibr_camchain(camchain("fov"), "c", "cam0", &m, &err));
  EXPECT_NE(err.find("'fov' is not supported"), std::string::npos) << err;
}

TEST(KalibrCamchain, RefusalsNameLineAndReason) {
  CameraModel m;
  std::string err;
  const auto refuses = [&](const std::string& text, const std::string& camera, const std::string& what) {
    SCOPED_TRACE(what);
    CameraModel before;
    before.fx = 7;
    m = before;
    EXPECT_FALSE(parse_kalibr_camchain(text, "kc.yaml", camera, &m, &err));
    EXPECT_EQ(m.fx, 7) << "output changed on failure";
    EXPECT_EQ(err.rfind("kc.yaml:", 0), 0u) << err;
    EXPECT_NE(err.find(what), std::string::npos) << err;
  };
  refuses(camchain(), "cam1", "no camera 'cam1'");
  refuses(camchain("radtan", "  timeshift_cam_imu: 0.004\n"), "cam0", "duplicate key");
  std::string t = camchain();
  t.replace(t.find("timeshift_cam_imu: 0.0002"), 25, "timeshift_cam_imu: 0.0042");
  refuses(t, "cam0", "over the 0.001 s");
  t = camchain();
  t.replace(t.find("camera_model: pinhole"), 21, "camera_model: omni");
  refuses(t, "cam0", "only pinhole");
  t = camchain();
  t.replace(t.find("[458.654, 457.296"), 17, "[-458.654, 457.296");
  refuses(t, "cam0", "must be positive");
  t = camchain();
  t.replace(t.find("resolution: [752, 480]"), 22, "resolution: [752.5, 480]");
  refuses(t, "cam0", "two integers");
  t = camchain();
  const std::size_t r = t.find("  - [") + 5;
  t.insert(r, "2.0, ");  // a row of 5 numbers
  refuses(t, "cam0", "row 1");
  t = camchain();
  t.replace(t.find("  T_cam_imu:"), 12, "  T_imu_cam:");
  refuses(t, "cam0", "missing key 'cam0.T_cam_imu'");
  refuses("- a\n- b\n", "cam0", "must be a mapping");
}

TEST(KalibrCamchain, ScaledRotationIsRefused) {
  Eigen::Matrix4d T = euroc_T_I_C().inverse();
  T.topLeftCorner<3, 3>() *= 1.01;
  std::string s = "cam0:\n  T_cam_imu:\n";
  for (int r = 0; r < 4; ++r) s += "  " + row(T, r);
  s += "  camera_model: pinhole\n  distortion_coeffs: [0, 0, 0, 0]\n  distortion_model: radtan\n";
  s += "  intrinsics: [458, 457, 367, 248]\n  resolution: [752, 480]\n";
  CameraModel m;
  std::string err;
  EXPECT_FALSE(parse_kalibr_camchain(s, "kc.yaml", "cam0", &m, &err));
  EXPECT_NE(err.find("not a rotation"), std::string::npos) << err;
}

TEST(KalibrCamchain, FuzzMutationsGiveAModelOrAnError) {
  const std::string base = camchain();
  std::mt19937 rng(12345);
  int ok = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string t = base;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t pos = rng() % t.size();
      switch (rng() % 3) {
        case 0: t[pos] = static_cast<char>(rng() % 128); break;
        case 1: t.erase(pos, 1 + rng() % 8); break;
        default: t.resize(pos); break;
      }
      if (t.empty()) t = "x";
    }
    CameraModel m;
    std::string err;
    if (parse_kalibr_camchain(t, "fuzz", "cam0", &m, &err)) {
      ++ok;
      EXPECT_GT(m.fx, 0);
      EXPECT_GT(m.width, 0);
      EXPECT_LT((m.R_I_C.transpose() * m.R_I_C - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-9);
    } else {
      EXPECT_FALSE(err.empty());
    }
  }
  EXPECT_LT(ok, 3000);
}

}  // namespace
