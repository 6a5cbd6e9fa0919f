#pragma once
// IMU measurement synthesis (docs/simulation.md):
//   w_k = w_true(t_k) + b_g,k + n_g,   n_g ~ N(0, sigma_g^2 / dt I)      (noise density sigma_g)
//   a_k = R_G_I(t_k)^T (a_true(t_k) - g) + b_a,k + n_a,   n_a ~ N(0, sigma_a^2 / dt I)
//   b_g,k+1 = b_g,k + N(0, sigma_wg^2 dt I),   b_a,k+1 = b_a,k + N(0, sigma_wa^2 dt I)
// with the EuRoC ADIS16448 values (mav0/imu0/sensor.yaml) as defaults (plv::ImuNoise).
#include <functional>
#include <vector>

#include "plv/estimator/imu.hpp"
#include "plv/estimator/types.hpp"
#include "plv/sim/rng.hpp"
#include "plv/sim/trajectory.hpp"

namespace plv::sim {

struct ImuSimConfig {
  double rate_hz = 100.0;  ///< paper: 100 Hz IMU
  ImuNoise noise;          ///< EuRoC ADIS16448 (plv::ImuNoise defaults)
  Vec3 gravity_in_G = Vec3(0.0, 0.0, -9.81);
  Vec3 b_g0 = Vec3::Zero();  ///< true gyroscope bias at the start [rad/s]
  Vec3 b_a0 = Vec3::Zero();  ///< true accelerometer bias at the start [m/s^2]
  bool white_noise = true;   ///< add n_g, n_a
  bool bias_walk = true;     ///< let the true biases random-walk

  TimeNs dt_ns() const { return s_to_ns(1.0 / rate_hz); }
};

/// True biases in force at a sample.
struct ImuBias {
  Vec3 b_g = Vec3::Zero();
  Vec3 b_a = Vec3::Zero();
};

/// Noise-free specific force and angular rate of a trajectory state (what an ideal IMU measures).
void ideal_imu(const TrajectoryState& s, const Vec3& gravity_in_G, Vec3& w_I, Vec3& f_I);

/// Samples k = 0 .. count-1 at t0_ns + k dt_ns; trajectory time is (t - t0) seconds. The true bias
/// of every sample goes to `biases` if given. White noise is drawn from `noise_rng` (6 normals per
/// sample: gyro xyz then accel xyz), the bias walk from `walk_rng` (6 per sample, same order).
std::vector<ImuSample> simulate_imu(const CircleTrajectory& traj, const ImuSimConfig& cfg, TimeNs t0_ns, int count,
                                    Rng& noise_rng, Rng& walk_rng, std::vector<ImuBias>* biases = nullptr);

/// The same for any trajectory: `truth(t_s)` gives the state t_s seconds after the first sample
/// (used by the image-level renderer, core/render, with its room trajectory).
std::vector<ImuSample> simulate_imu(const std::function<TrajectoryState(double)>& truth, const ImuSimConfig& cfg,
                                    TimeNs t0_ns, int count, Rng& noise_rng, Rng& walk_rng,
                                    std::vector<ImuBias>* biases = nullptr);

}  // namespace plv::sim
