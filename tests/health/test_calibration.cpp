// Calibration checks: the EuRoC cam0 + imu0 calibration passes; each implausible value is flagged.
#include <gtest/gtest.h>

#include "plv/health/calibration_checks.hpp"
#include "plv/health/report.hpp"

namespace plv::health {
namespace {

/// EuRoC cam0/sensor.yaml (MH_05, V1_01: same values).
CalibrationInput euroc() {
  CalibrationInput c;
  c.width = 752;
  c.height = 480;
  c.fx = 458.654;
  c.fy = 457.296;
  c.cx = 367.215;
  c.cy = 248.375;
  c.distortion = DistortionModel::kRadialTangential;
  c.coeffs = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};
  Mat4 T;
  T << 0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975, 0.999557249008, 0.0149672133247,
      0.025715529948, -0.064676986768, -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949, 0.0, 0.0,
      0.0, 1.0;
  c.R_I_C = T.topLeftCorner<3, 3>();
  c.p_C_in_I = T.topRightCorner<3, 1>();
  c.has_imu_T_BS = true;
  c.imu_T_BS = Mat4::Identity();
  c.source = "cam0/sensor.yaml";
  return c;
}

struct Checked {
  Registry reg;
  bool ok = false;
};

std::unique_ptr<Checked> check(const CalibrationInput& c) {
  auto r = std::make_unique<Checked>();
  r->ok = check_calibration(c, CalibrationCheckConfig{}, r->reg);
  return r;
}

void expect_only(const CalibrationInput& c, Code code, Severity sev) {
  const auto r = check(c);
  ASSERT_EQ(r->reg.size(), 1) << format_console(r->reg);
  EXPECT_EQ(r->reg[0].code, code) << format_console(r->reg);
  EXPECT_EQ(r->reg[0].severity, sev) << format_console(r->reg);
  EXPECT_EQ(r->ok, sev != Severity::kRefusal);
}

TEST(Calibration, EurocPasses) {
  const auto r = check(euroc());
  EXPECT_EQ(r->reg.size(), 0) << format_console(r->reg);
  EXPECT_TRUE(r->ok);
}

TEST(Calibration, FocalLength) {
  auto c = euroc();
  c.fx = 1e-300;
  expect_only(c, Code::kCalibFocal, Severity::kRefusal);
  c = euroc();
  c.fx = c.fy = 20000.0;  // 2 deg field of view
  expect_only(c, Code::kCalibFocal, Severity::kRefusal);
  c = euroc();
  c.fx = c.fy = 30.0;  // a pinhole image of 170+ deg
  const auto r = check(c);
  EXPECT_GE(r->reg.count(Code::kCalibFocal, Severity::kRefusal), 1u) << format_console(r->reg);
  c.distortion = DistortionModel::kEquidistant;  // a fisheye may: 752 / 200 px = 215 deg
  c.coeffs = {0, 0, 0, 0};
  c.fx = c.fy = 200.0;
  const auto f = check(c);
  EXPECT_EQ(f->reg.count(Code::kCalibFocal), 0u) << format_console(f->reg);
  c = euroc();
  c.fy = 1.3 * c.fx;
  expect_only(c, Code::kCalibAspect, Severity::kWarning);
}

TEST(Calibration, PrincipalPoint) {
  auto c = euroc();
  c.cx = 800.0;
  expect_only(c, Code::kCalibPrincipalPoint, Severity::kRefusal);
  c = euroc();
  c.cy = -1.0;
  expect_only(c, Code::kCalibPrincipalPoint, Severity::kRefusal);
  c = euroc();
  c.cx = 248.375;  // cx and cy swapped
  c.cy = 367.215;
  expect_only(c, Code::kCalibPrincipalOffCentre, Severity::kWarning);
}

TEST(Calibration, Distortion) {
  auto c = euroc();
  c.coeffs[0] = -1.5;  // folds over inside the image
  expect_only(c, Code::kCalibDistortion, Severity::kRefusal);
  c = euroc();
  c.coeffs[2] = 0.5;
  expect_only(c, Code::kCalibDistortion, Severity::kRefusal);
  c = euroc();
  c.coeffs[1] = 1e6;
  expect_only(c, Code::kCalibDistortion, Severity::kRefusal);
  c = euroc();
  c.distortion = DistortionModel::kNone;
  c.coeffs = {0, 0, 0, 0};
  EXPECT_EQ(check(c)->reg.size(), 0);
  // A real fisheye (Kalibr equidistant, TUM-VI-like) passes.
  c = euroc();
  c.width = c.height = 512;
  c.fx = c.fy = 190.0;
  c.cx = c.cy = 256.0;
  c.distortion = DistortionModel::kEquidistant;
  c.coeffs = {0.0034, 0.0007, -0.0021, 0.0002};
  EXPECT_EQ(check(c)->reg.size(), 0) << format_console(check(c)->reg);
}

TEST(Calibration, ExtrinsicRotationAndLeverArm) {
  auto c = euroc();
  c.R_I_C(0, 0) += 0.01;
  expect_only(c, Code::kCalibRotation, Severity::kRefusal);
  c = euroc();
  c.R_I_C.col(0) = -c.R_I_C.col(0);  // a reflection: orthonormal, det -1
  expect_only(c, Code::kCalibRotation, Severity::kRefusal);
  c = euroc();
  c.p_C_in_I *= 1000.0;  // millimetres
  expect_only(c, Code::kCalibLeverArm, Severity::kRefusal);
}

TEST(Calibration, ImuBodyTransform) {
  auto c = euroc();
  c.imu_T_BS.topLeftCorner<3, 3>() = Eigen::AngleAxisd(0.5, Vec3::UnitZ()).toRotationMatrix();
  expect_only(c, Code::kCalibImuBodyTransform, Severity::kRefusal);  // would be silently ignored
  c.imu_T_BS_applied = true;
  expect_only(c, Code::kCalibImuBodyTransform, Severity::kWarning);
  c.imu_T_BS(3, 0) = 0.5;  // not rigid
  expect_only(c, Code::kCalibImuBodyTransform, Severity::kRefusal);
}

TEST(Calibration, SizeAndNonFinite) {
  auto c = euroc();
  c.width = c.height = 16;
  expect_only(c, Code::kCalibImageTooSmall, Severity::kRefusal);
  c = euroc();
  c.cy = std::nan("");
  expect_only(c, Code::kCalibNonFinite, Severity::kRefusal);
  Registry reg;
  EXPECT_TRUE(check_image_size(euroc(), 752, 480, "cam0", reg));
  EXPECT_FALSE(check_image_size(euroc(), 640, 480, "cam0", reg));
  EXPECT_EQ(reg.count(Code::kImageSizeMismatch, Severity::kRefusal), 1u);
}

}  // namespace
}  // namespace plv::health
