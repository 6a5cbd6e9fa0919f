#pragma once
// One simulated run: truth, IMU samples and camera frames with point, line and vanishing-point
// observations (paper Sec. VII-A). Everything is a pure function of (SimConfig, seed, run): the
// landmarks depend on the seed only; the IMU noise, bias walk, pixel, line and VP noise and the
// initial error on (seed, run), each from its own stream.
#include <cstdint>
#include <optional>
#include <vector>

#include "plv/estimator/imu.hpp"
#include "plv/estimator/line_tracks.hpp"
#include "plv/estimator/state.hpp"
#include "plv/estimator/types.hpp"
#include "plv/sim/camera.hpp"
#include "plv/sim/imu_sim.hpp"
#include "plv/sim/initial_state.hpp"
#include "plv/sim/landmarks.hpp"
#include "plv/sim/line_landmarks.hpp"
#include "plv/sim/trajectory.hpp"

namespace plv::sim {

struct SimConfig {
  TrajectoryConfig trajectory;
  LandmarkConfig landmarks;
  CameraConfig camera;
  ImuSimConfig imu;
  InitialPrior prior;                ///< P0 the initial error is drawn from
  int imu_per_frame = 10;            ///< camera on every 10th IMU sample: 10 Hz (paper)
  TimeNs t0_ns = 1'000'000'000;      ///< time stamp of the first IMU sample and the first frame
  bool pixel_noise = true;           ///< add N(0, sigma_norm^2) to the normalised coordinates
  LineLandmarkConfig lines;          ///< paper: 140 lines on a 14 m square wall
  double min_line_length_px = 30.0;  ///< shorter visible segments are not observed
  /// VP noise: the VP of a structural line is its direction's image h = (d1, d2) / d3; an angular
  /// error of vp_sigma_rad (0.25 deg, 2 px at the image centre) becomes, on the normalised plane,
  /// N(0, s^2 I) with s = vp_sigma_rad (1 + |h|^2), the value given to the filter with the observation.
  double vp_sigma_rad = 2.0 / 458.0;
  /// A VP is observed only while the direction is within this angle of the optical axis (beyond it the
  /// VP runs off to infinity on the normalised plane): cos 80 deg, |h| <= 5.7.
  double vp_min_cos_axis = 0.1736;
};

/// A point observation as the filter takes it: undistorted normalised coordinates in camera frame C.
/// The track id is the landmark index.
struct PointMeasurement {
  std::uint64_t track_id = 0;
  Vec2 uv = Vec2::Zero();
};

struct SimFrame {
  TimeNs t_ns = 0;
  int imu_index = 0;  ///< index of the IMU sample taken at the same instant
  ImuState truth;     ///< true IMU state (with the true biases) at t_ns
  int obs_begin = 0;  ///< observations are SimDataset::observations[obs_begin, obs_begin + obs_count)
  int obs_count = 0;
  int line_begin = 0;  ///< line observations are SimDataset::line_observations[line_begin, + line_count)
  int line_count = 0;
};

struct SimDataset {
  std::vector<Vec3> landmarks;                     ///< p_f_in_G, index = track id
  std::vector<ImuSample> imu;                      ///< in time order, imu[0].t_ns = t0_ns
  std::vector<SimFrame> frames;                    ///< frames[0] is at t0_ns
  std::vector<PointMeasurement> observations;      ///< all frames' observations, in frame order
  std::vector<LineLandmark> line_landmarks;        ///< index = line track id
  std::vector<LineObservation> line_observations;  ///< all frames' line observations, in frame order
  ImuState truth0;                                 ///< truth at t0 (== frames[0].truth)
  Vec<15> initial_error = Vec<15>::Zero();         ///< e ~ N(0, P0); see perturbed_estimate()

  const PointMeasurement* frame_obs(const SimFrame& f) const { return observations.data() + f.obs_begin; }
  const LineObservation* frame_lines(const SimFrame& f) const { return line_observations.data() + f.line_begin; }
};

/// Number of IMU samples of the scenario (loops * period * rate, plus the one at t0).
int imu_sample_count(const SimConfig& cfg);

/// The true IMU state at trajectory time t_s with the given biases.
ImuState truth_state(const CircleTrajectory& traj, TimeNs t0_ns, TimeNs t_ns, const ImuBias& bias);

/// Line observation of landmark l seen from camera pose (R_G_C, p_C_in_G), noise-free, or nothing if
/// not visible: clipped endpoints; for a structural line the VP when vp_min_cos_axis allows, with its
/// per-observation sigma.
std::optional<LineObservation> observe_line(const SimConfig& cfg, const Mat3& R_G_C, const Vec3& p_C_in_G,
                                            const LineLandmark& l, std::uint64_t track_id);

/// Simulate run `run` of a study seeded with `seed`.
SimDataset simulate_run(const SimConfig& cfg, std::uint64_t seed, std::uint64_t run);

}  // namespace plv::sim
