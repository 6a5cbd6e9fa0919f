#pragma once
// Gyro against vision (docs/health.md "What the IMU alone cannot tell"): the gyro's rotation angle over a
// frame interval against the rotation the caller estimated from the images over the same interval (e.g.
// the essential matrix or homography of the tracked points). Angles are frame-invariant, so no extrinsics
// are needed. The ratio sum(gyro angles) / sum(visual angles) over intervals with a clear visual rotation
// is 1 for a correct gyro; 57.3 is deg/s read as rad/s (refusal); otherwise outside the tolerance a scale
// or time-offset error (warning). Allocation-free; needs a caller that has a visual rotation estimate.
#include "plv/health/registry.hpp"

namespace plv::health {

struct GyroVisionConfig {
  /// Intervals whose visual rotation is below this are skipped: two-view rotation from a few hundred
  /// points is good to ~0.05 deg, so 0.5 deg keeps its relative error ~10 %.
  double min_visual_angle_rad = 0.5 / 57.29577951308232;
  /// Intervals needed before judging (the ratio's relative error falls as 1/sqrt(n)).
  int min_intervals = 20;
  /// |ratio - 1| within this is consistent (bias and the visual estimate's error are a few percent).
  double tolerance = 0.25;
};

class GyroVisionMonitor {
 public:
  /// reg may be null; source must outlive the monitor.
  GyroVisionMonitor(const GyroVisionConfig& cfg, Registry* reg, const char* source);

  /// One frame interval ending at t_ns: |rotation| integrated from the (bias-corrected) gyro and from
  /// vision, both in radians. Non-finite or negative values are ignored.
  void feed(TimeNs t_ns, double gyro_angle_rad, double visual_angle_rad);
  /// Judge now (also done automatically every min_intervals intervals). Returns the ratio, 0 if too few.
  double evaluate();

  /// The ratio of the last judged batch of intervals (0 before the first).
  double ratio() const { return last_ratio_; }
  int intervals() const { return n_; }

 private:
  GyroVisionConfig cfg_;
  Registry* reg_;
  const char* source_;
  double gyro_ = 0.0;
  double visual_ = 0.0;
  int n_ = 0;
  double last_ratio_ = 0.0;
  TimeNs t_first_ = 0, t_last_ = 0;
};

}  // namespace plv::health
