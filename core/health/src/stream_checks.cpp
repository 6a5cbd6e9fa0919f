#include "plv/health/stream_checks.hpp"

namespace plv::health {

bool check_streams(const StreamInput& in, const StreamCheckConfig& cfg, Registry& reg) {
  const std::uint64_t refusals_before = reg.refusals();
  const char* imu_src = in.imu_source != nullptr ? in.imu_source : "imu";
  const char* cam_src = in.cam_source != nullptr ? in.cam_source : "camera";
  const std::size_t n_imu = in.imu != nullptr ? in.imu_count : 0;
  const std::size_t n_cam = in.frames != nullptr ? in.frame_count : 0;
  if (n_imu == 0) {
    reg.record(Code::kImuEmpty, Severity::kRefusal, imu_src, kNoTime, "no IMU sample: expected a stream at %.6g Hz",
               cfg.imu.stamps.rate_hz);
  }
  if (n_cam == 0) {
    reg.record(Code::kCameraEmpty, Severity::kRefusal, cam_src, kNoTime,
               "no camera frame: expected a stream at %.6g Hz", cfg.camera.rate_hz);
  }

  CoverageConfig cov = cfg.coverage;
  // One nominal IMU period, when the declared rate is a plausible IMU rate.
  const double r = cfg.imu.stamps.rate_hz;
  if (r * cfg.imu.stamps.max_period_s >= 1.0 && r * cfg.imu.stamps.min_period_s <= 1.0) cov.tolerance_s = 1.0 / r;
  CoverageMonitor coverage(CoverageMonitor::Mode::kFile, cov, &reg, imu_src, cam_src);

  ImuMonitor imu(cfg.imu, &reg, imu_src);
  for (std::size_t i = 0; i < n_imu; ++i) {
    imu.feed(in.imu[i], static_cast<long>(i));
    coverage.on_imu(in.imu[i].t_ns);  // the span of the stamps, whatever the values
  }
  imu.finish();

  StampMonitor cam(cfg.camera, camera_stamp_codes(), &reg, cam_src);
  for (std::size_t i = 0; i < n_cam; ++i) {
    if (cam.feed(in.frames[i], static_cast<long>(i))) coverage.on_frame(in.frames[i]);
  }
  cam.finish();
  coverage.finish();
  // The filter propagates between frames with the IMU: it needs several samples per frame interval.
  const double p_imu = imu.stamps().period_ns();
  const double p_cam = cam.period_ns();
  if (p_imu > 0.0 && p_cam > 0.0 && !imu.stamps().units_wrong() && !cam.units_wrong() && 2.0 * p_imu > p_cam) {
    reg.record(Code::kImuRateMismatch, Severity::kWarning, imu_src, kNoTime,
               "IMU at %.4g Hz against the camera (%s) at %.4g Hz: expected at least 2 IMU samples per frame "
               "interval",
               1e9 / p_imu, cam_src, 1e9 / p_cam);
  }
  return reg.refusals() == refusals_before;
}

}  // namespace plv::health
