#pragma once
// Does the IMU cover the camera? (docs/health.md "Coverage"). Frames before the first IMU sample cannot be
// propagated, frames after the last one only extrapolated; streams that do not overlap at all are on
// different clocks. Allocation-free.
//
// Two modes. kFile: every IMU stamp is fed before the frames (a loaded file); the findings are recorded at
// finish() with counts: frames before / after the IMU span (warnings; a refusal when more than half of the
// frames are uncovered), no overlap (refusal, with the offset). kLive: stamps arrive interleaved and the IMU
// may lag the camera by its latency; a frame before the first IMU sample is a warning at once, a frame more
// than max_offset_s away from the newest IMU sample is a refusal at once (another clock or a stalled IMU),
// and finish() counts the last frames that no IMU sample ever reached.
#include <array>
#include <cstdint>

#include "plv/health/registry.hpp"

namespace plv::health {

struct CoverageConfig {
  /// A frame up to this far outside the IMU span is covered (the filter interpolates between samples and
  /// extrapolates one step): one nominal IMU period, here 200 Hz.
  double tolerance_s = 0.005;
  /// Live: a frame this far from the newest IMU sample is on another clock (or the IMU stalled). Sensor
  /// latencies are milliseconds; a second is beyond any buffering the pipeline does.
  double max_offset_s = 1.0;
  /// Uncovered frames above this fraction of all frames: refusal instead of warning.
  double refuse_fraction = 0.5;
};

class CoverageMonitor {
 public:
  enum class Mode { kFile, kLive };

  /// The source strings must outlive the monitor.
  CoverageMonitor(Mode mode, const CoverageConfig& cfg, Registry* reg, const char* imu_source, const char* cam_source);

  void on_imu(TimeNs t_ns);
  void on_frame(TimeNs t_ns);
  void finish();

  long frames() const { return frames_; }
  long frames_before_imu() const { return before_; }
  long frames_after_imu() const { return after_; }

 private:
  static constexpr int kPending = 256;

  Mode mode_;
  CoverageConfig cfg_;
  Registry* reg_;
  const char* imu_source_;
  const char* cam_source_;
  bool have_imu_ = false;
  TimeNs imu_first_ = 0, imu_last_ = 0;
  long frames_ = 0;
  TimeNs cam_first_ = 0, cam_last_ = 0;
  long before_ = 0, after_ = 0, inside_ = 0;
  TimeNs before_first_t_ = 0, before_last_t_ = 0, after_first_t_ = 0;
  std::array<TimeNs, kPending> pending_{};  ///< live: newest frame stamps, ring
  int pending_n_ = 0;
  int pending_head_ = 0;
};

}  // namespace plv::health
