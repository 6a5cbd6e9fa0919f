#pragma once
// Sanity checks of a loaded calibration (docs/health.md "Calibration"): every bound is derived there.
// Plain input struct, so the apps fill it from whatever they loaded (plv::CameraModel, sensor.yaml).
#include <array>

#include "plv/estimator/types.hpp"
#include "plv/health/registry.hpp"

namespace plv::health {

enum class DistortionModel { kNone, kRadialTangential, kEquidistant };

struct CalibrationInput {
  int width = 0, height = 0;  ///< [px] resolution
  double fx = 0, fy = 0, cx = 0, cy = 0;
  DistortionModel distortion = DistortionModel::kRadialTangential;
  std::array<double, 4> coeffs{0, 0, 0, 0};  ///< radtan: k1 k2 p1 p2; equidistant: k1 k2 k3 k4
  Mat3 R_I_C = Mat3::Identity();             ///< camera to IMU
  Vec3 p_C_in_I = Vec3::Zero();
  bool has_imu_T_BS = false;  ///< the IMU's sensor.yaml gives T_BS (IMU to body)
  Mat4 imu_T_BS = Mat4::Identity();
  bool imu_T_BS_applied = false;       ///< the caller applies a non-identity imu_T_BS (else it is a refusal)
  const char* source = "calibration";  ///< file name(s) for messages
};

struct CalibrationCheckConfig {
  int min_size_px = 64;  ///< as ImageCheckConfig::min_size_px (the tracker's pyramid and window)
  /// Horizontal field of view bounds: below 5 deg there is no parallax to triangulate with; a pinhole
  /// (radial-tangential) image cannot reach 180 deg, we allow up to 170; a fisheye (equidistant) lens up
  /// to 250 deg.
  double min_fov_deg = 5.0;
  double max_fov_pinhole_deg = 170.0;
  double max_fov_fisheye_deg = 250.0;
  double max_aspect_error = 0.1;     ///< |fx / fy - 1|: square pixels within 10 %
  double max_centre_offset = 0.2;    ///< principal point within 20 % of the size from the centre
  double max_tangential = 0.1;       ///< |p1|, |p2|: decentering is 1e-3 in real lenses
  double max_coefficient = 10.0;     ///< any |k| beyond this is not a lens
  double rotation_tolerance = 1e-3;  ///< max |R^T R - I| entry and |det R - 1|
  double max_lever_arm_m = 1.0;      ///< camera + IMU module; millimetres read as metres give > 1 m
  double identity_tolerance = 1e-6;  ///< imu_T_BS counts as identity within this (entries)
};

/// All calibration rules; findings go to reg. Returns true if no refusal was added.
bool check_calibration(const CalibrationInput& c, const CalibrationCheckConfig& cfg, Registry& reg);

/// Image size against the calibration (refusal on mismatch). Returns true if they match.
bool check_image_size(const CalibrationInput& c, int width, int height, const char* image_source, Registry& reg);

}  // namespace plv::health
