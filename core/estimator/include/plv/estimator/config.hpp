#pragma once
// Filter configuration.
#include "plv/estimator/imu.hpp"
#include "plv/estimator/line_geometry.hpp"
#include "plv/estimator/state.hpp"

namespace plv {

/// The default focal length (px) behind FilterConfig's measurement sigmas: EuRoC cam0's (fu = 458.654,
/// fv = 457.296 px). The replay and live configurations set the sigmas from the calibration's own
/// focal length (apps/replay/vio_config.cpp, filter_config()); the simulation from its camera.
inline constexpr double kDefaultFocalLengthPx = 458.0;

struct FilterConfig {
  ErrorForm error_form = ErrorForm::kRightInvariant;
  ImuNoise imu_noise;
  Vec3 gravity_in_G = Vec3(0.0, 0.0, -9.81);
  Extrinsics T_I_C;  ///< camera-to-IMU extrinsics from calibration
  double pixel_sigma_norm =
      1.0 / kDefaultFocalLengthPx;                       ///< feature noise on the normalised image plane (1 px / focal)
  double line_sigma_norm = 1.0 / kDefaultFocalLengthPx;  ///< endpoint-to-line distance noise, normalised plane
  double vp_sigma_norm = 2.0 / kDefaultFocalLengthPx;    ///< vanishing-point noise, normalised plane (2 px / focal)
  bool use_lines = false;                                ///< line measurements (PL- and PLV- variants)
  bool use_vps = false;                                  ///< vanishing-point measurements of structural lines (PLV-)
  LineErrorForm line_error_form = LineErrorForm::kGlobal;  ///< eq. 31 (equivalent, Proposition 2)
  int min_track_length = 5;                                ///< tracks need at least this many views (paper: 5)
  double chi2_probability = 0.95;                          ///< per-track Mahalanobis gate
  TimeNs max_imu_gap_ns = 50'000'000;                      ///< a larger gap between IMU samples is rejected and counted
  double min_depth_m = 0.1;                   ///< triangulated points closer than this in any view are rejected
  double max_depth_m = 60.0;                  ///< ... and farther than this
  double max_reprojection_norm = 8.0;         ///< RMS reprojection error bound after triangulation, in sigmas
  double min_parallax_rad = 0.5 * kDegToRad;  ///< triangulation parallax bound
};

}  // namespace plv
