#include "plv/app/euroc_vio.hpp"

namespace plv::replay {

using plv::drivers::euroc::EurocSequence;
using plv::drivers::euroc::GroundTruthState;
using plv::drivers::euroc::kMaxGroundTruthGapNs;

plv::vio::Calibration calibration_of(const plv::CameraModel& cam, const plv::drivers::euroc::ImuCalibration& imu) {
  plv::vio::Calibration c;
  c.cam = cam;
  c.imu_noise.gyro_noise_density = imu.gyro_noise_density;
  c.imu_noise.gyro_random_walk = imu.gyro_random_walk;
  c.imu_noise.accel_noise_density = imu.accel_noise_density;
  c.imu_noise.accel_random_walk = imu.accel_random_walk;
  c.imu_rate_hz = imu.rate_hz;
  return c;
}

plv::vio::Calibration calibration_of(const EurocSequence& seq) { return calibration_of(seq.cam, seq.imu_calib); }

plv::vio::GroundTruth ground_truth_of(const EurocSequence& seq) {
  plv::vio::GroundTruth g;
  g.state_at = [&seq](std::int64_t t_ns, ImuState* x) {
    GroundTruthState s;
    if (!interpolate_state(seq.gt, t_ns, kMaxGroundTruthGapNs, &s)) return false;
    x->t_ns = t_ns;
    x->R_G_I = s.q_G_I.toRotationMatrix();
    x->p_I_in_G = s.p_I_in_G;
    x->v_I_in_G = s.v_I_in_G;
    x->b_g = s.b_g;
    x->b_a = s.b_a;
    return true;
  };
  for (const auto& im : seq.images) {
    GroundTruthState s;
    if (interpolate_state(seq.gt, im.t_ns, kMaxGroundTruthGapNs, &s)) {
      g.frontend_gyro_bias = s.b_g;
      break;
    }
  }
  return g;
}

plv::vio::EngineOptions engine_options(const EurocSequence& seq, const std::string& variant, plv::vio::InitMethod init,
                                       std::size_t max_frames) {
  plv::vio::EngineOptions o;
  o.variant = variant;
  o.init = init;
  o.max_frames = max_frames;
  if (init == plv::vio::InitMethod::kGroundTruth) o.ground_truth = ground_truth_of(seq);
  return o;
}

}  // namespace plv::replay
