#include "plv/health/calibration_checks.hpp"

#include <algorithm>
#include <cmath>

namespace plv::health {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

/// Distorted radius of undistorted radius r (radtan: radial part; equidistant: r is the angle theta).
double distorted_radius(DistortionModel m, const std::array<double, 4>& k, double r) {
  const double r2 = r * r;
  if (m == DistortionModel::kEquidistant) return r * (1.0 + r2 * (k[0] + r2 * (k[1] + r2 * (k[2] + r2 * k[3]))));
  if (m == DistortionModel::kRadialTangential) return r * (1.0 + r2 * (k[0] + r2 * k[1]));
  return r;
}

bool finite_input(const CalibrationInput& c) {
  bool ok = std::isfinite(c.fx) && std::isfinite(c.fy) && std::isfinite(c.cx) && std::isfinite(c.cy) &&
            c.R_I_C.allFinite() && c.p_C_in_I.allFinite();
  for (double k : c.coeffs) ok = ok && std::isfinite(k);
  if (c.has_imu_T_BS) ok = ok && c.imu_T_BS.allFinite();
  return ok;
}

/// Largest entry of |R^T R - I| and |det R - 1|.
double rotation_error(const Mat3& R) {
  const double ortho = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
  return std::max(ortho, std::fabs(R.determinant() - 1.0));
}

void check_focal(const CalibrationInput& c, const CalibrationCheckConfig& cfg, Registry& reg) {
  const bool fisheye = c.distortion == DistortionModel::kEquidistant;
  const double max_fov = (fisheye ? cfg.max_fov_fisheye_deg : cfg.max_fov_pinhole_deg) / kDeg;
  const double min_fov = cfg.min_fov_deg / kDeg;
  const char* axis[2] = {"fx", "fy"};
  const double f[2] = {c.fx, c.fy};
  const double size[2] = {static_cast<double>(c.width), static_cast<double>(c.height)};
  bool in_range = true;
  for (int i = 0; i < 2; ++i) {
    const double f_max = size[i] / (2.0 * std::tan(0.5 * min_fov));
    const double f_min = fisheye ? size[i] / max_fov : size[i] / (2.0 * std::tan(0.5 * max_fov));
    if (f[i] >= f_min && f[i] <= f_max) continue;
    in_range = false;
    reg.record(Code::kCalibFocal, Severity::kRefusal, c.source, kNoTime,
               "%s = %.6g px for %.0f px: expected %.4g .. %.4g px (field of view %.3g .. %.3g deg for a %s lens)",
               axis[i], f[i], size[i], f_min, f_max, cfg.min_fov_deg, max_fov * kDeg, fisheye ? "fisheye" : "pinhole");
  }
  if (in_range && std::fabs(c.fx / c.fy - 1.0) > cfg.max_aspect_error) {
    reg.record(Code::kCalibAspect, Severity::kWarning, c.source, kNoTime,
               "fx / fy = %.4g: expected square pixels within %.0f %% (fx and fy swapped with other values?)",
               c.fx / c.fy, 100.0 * cfg.max_aspect_error);
  }
}

void check_principal_point(const CalibrationInput& c, const CalibrationCheckConfig& cfg, Registry& reg) {
  const double w = c.width, h = c.height;
  if (c.cx < 0.0 || c.cx > w - 1.0 || c.cy < 0.0 || c.cy > h - 1.0) {
    reg.record(Code::kCalibPrincipalPoint, Severity::kRefusal, c.source, kNoTime,
               "principal point (%.6g, %.6g) px: expected inside the %dx%d image", c.cx, c.cy, c.width, c.height);
    return;
  }
  const double dx = std::fabs(c.cx - 0.5 * (w - 1.0)) / w;
  const double dy = std::fabs(c.cy - 0.5 * (h - 1.0)) / h;
  if (dx > cfg.max_centre_offset || dy > cfg.max_centre_offset) {
    reg.record(Code::kCalibPrincipalOffCentre, Severity::kWarning, c.source, kNoTime,
               "principal point (%.6g, %.6g) px is %.0f %% / %.0f %% of the size from the centre of the %dx%d "
               "image: expected within %.0f %% (cx and cy swapped, or a crop?)",
               c.cx, c.cy, 100.0 * dx, 100.0 * dy, c.width, c.height, 100.0 * cfg.max_centre_offset);
  }
}

void check_distortion(const CalibrationInput& c, const CalibrationCheckConfig& cfg, Registry& reg) {
  if (c.distortion == DistortionModel::kNone) return;
  for (int i = 0; i < 4; ++i) {
    if (std::fabs(c.coeffs[i]) <= cfg.max_coefficient) continue;
    reg.record(Code::kCalibDistortion, Severity::kRefusal, c.source, kNoTime,
               "distortion coefficient %d = %.6g: expected |k| <= %.3g", i, c.coeffs[i], cfg.max_coefficient);
    return;
  }
  if (c.distortion == DistortionModel::kRadialTangential &&
      (std::fabs(c.coeffs[2]) > cfg.max_tangential || std::fabs(c.coeffs[3]) > cfg.max_tangential)) {
    reg.record(Code::kCalibDistortion, Severity::kRefusal, c.source, kNoTime,
               "tangential coefficients p1 = %.6g, p2 = %.6g: expected |p| <= %.3g", c.coeffs[2], c.coeffs[3],
               cfg.max_tangential);
    return;
  }
  if (!(c.fx > 0.0) || !(c.fy > 0.0)) return;  // the focal finding covers it
  // The distortion must be invertible over the image: walk the undistorted radius out from 0 until it
  // reaches the farthest corner's distorted radius; the radial map must rise all the way.
  const double ux = std::max(c.cx, c.width - 1.0 - c.cx) / c.fx;
  const double uy = std::max(c.cy, c.height - 1.0 - c.cy) / c.fy;
  const double r_corner = std::sqrt(ux * ux + uy * uy);
  const bool fisheye = c.distortion == DistortionModel::kEquidistant;
  const double r_limit = fisheye ? 0.5 * cfg.max_fov_fisheye_deg / kDeg : 20.0 * r_corner;
  const int steps = 4000;
  const double dr = std::max(r_corner, r_limit) / steps;
  double prev = 0.0;
  for (int i = 1; i <= steps; ++i) {
    const double r = i * dr;
    const double d = distorted_radius(c.distortion, c.coeffs, r);
    if (!(d > prev)) {
      reg.record(Code::kCalibDistortion, Severity::kRefusal, c.source, kNoTime,
                 "distortion (%.4g, %.4g, %.4g, %.4g) folds over at undistorted radius %.4g, inside the image "
                 "(corner at distorted radius %.4g): expected a monotonic radial map over the image",
                 c.coeffs[0], c.coeffs[1], c.coeffs[2], c.coeffs[3], r, r_corner);
      return;
    }
    if (d >= r_corner) return;
    prev = d;
  }
  reg.record(Code::kCalibDistortion, Severity::kRefusal, c.source, kNoTime,
             "distortion (%.4g, %.4g, %.4g, %.4g) never reaches the image corner (distorted radius %.4g) within "
             "undistorted radius %.4g: expected the image inside the model's field of view",
             c.coeffs[0], c.coeffs[1], c.coeffs[2], c.coeffs[3], r_corner, r_limit);
}

void check_extrinsics(const CalibrationInput& c, const CalibrationCheckConfig& cfg, Registry& reg) {
  const double e = rotation_error(c.R_I_C);
  if (e > cfg.rotation_tolerance) {
    reg.record(Code::kCalibRotation, Severity::kRefusal, c.source, kNoTime,
               "R_I_C is not a rotation (det %.6g, max |R^T R - I| or |det - 1| %.3g): expected orthonormal with "
               "det +1 within %.1g",
               c.R_I_C.determinant(), e, cfg.rotation_tolerance);
  }
  const double lever = c.p_C_in_I.norm();
  if (lever > cfg.max_lever_arm_m) {
    reg.record(Code::kCalibLeverArm, Severity::kRefusal, c.source, kNoTime,
               "lever arm |p_C_in_I| = %.6g m: expected <= %.3g m for a camera-IMU module (in millimetres it "
               "would be %.4g m)",
               lever, cfg.max_lever_arm_m, lever * 1e-3);
  }
}

void check_imu_body(const CalibrationInput& c, const CalibrationCheckConfig& cfg, Registry& reg) {
  if (!c.has_imu_T_BS) return;
  const Mat4& T = c.imu_T_BS;
  const Mat3 R = T.topLeftCorner<3, 3>();
  const bool rigid = rotation_error(R) <= cfg.rotation_tolerance &&
                     (T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() <= cfg.identity_tolerance;
  if (!rigid) {
    reg.record(Code::kCalibImuBodyTransform, Severity::kRefusal, c.source, kNoTime,
               "the IMU's T_BS is not a rigid transform (rotation error %.3g, last row %.4g %.4g %.4g %.4g): "
               "expected [R p; 0 0 0 1] with R a rotation",
               rotation_error(R), T(3, 0), T(3, 1), T(3, 2), T(3, 3));
    return;
  }
  if ((T - Mat4::Identity()).cwiseAbs().maxCoeff() <= cfg.identity_tolerance) return;
  const double angle = std::acos(std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0)) * kDeg;
  const double t = T.topRightCorner<3, 1>().norm();
  if (c.imu_T_BS_applied) {
    reg.record(Code::kCalibImuBodyTransform, Severity::kWarning, c.source, kNoTime,
               "the IMU's T_BS is not identity (rotation %.4g deg, translation %.4g m): applied to the IMU samples",
               angle, t);
  } else {
    reg.record(Code::kCalibImuBodyTransform, Severity::kRefusal, c.source, kNoTime,
               "the IMU's T_BS is not identity (rotation %.4g deg, translation %.4g m): expected identity (the IMU "
               "is the body frame) or a reader that applies it; it would be ignored",
               angle, t);
  }
}

}  // namespace

bool check_calibration(const CalibrationInput& c, const CalibrationCheckConfig& cfg, Registry& reg) {
  const std::uint64_t before = reg.refusals();
  if (!finite_input(c)) {
    reg.record(Code::kCalibNonFinite, Severity::kRefusal, c.source, kNoTime,
               "a calibration value is NaN or infinite: expected finite intrinsics, distortion and extrinsics");
    return false;
  }
  if (c.width < cfg.min_size_px || c.height < cfg.min_size_px) {
    reg.record(Code::kCalibImageTooSmall, Severity::kRefusal, c.source, kNoTime,
               "resolution %dx%d px: expected at least %d px each way for the tracker", c.width, c.height,
               cfg.min_size_px);
    return false;  // the image-relative bounds below are meaningless
  }
  check_focal(c, cfg, reg);
  check_principal_point(c, cfg, reg);
  check_distortion(c, cfg, reg);
  check_extrinsics(c, cfg, reg);
  check_imu_body(c, cfg, reg);
  return reg.refusals() == before;
}

bool check_image_size(const CalibrationInput& c, int width, int height, const char* image_source, Registry& reg) {
  if (width == c.width && height == c.height) return true;
  reg.record(Code::kImageSizeMismatch, Severity::kRefusal, image_source, kNoTime,
             "image is %dx%d px: expected the calibration's resolution %dx%d (%s)", width, height, c.width, c.height,
             c.source);
  return false;
}

}  // namespace plv::health
