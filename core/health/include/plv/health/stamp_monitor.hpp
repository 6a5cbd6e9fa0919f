#pragma once
// Timestamp checks of one sensor stream, fed stamp by stamp (docs/health.md "Stream checks"): order,
// plausible period (units), measured rate against the declared rate, gaps. The period is the median of
// blocks of kBlock consecutive steps (robust to gaps and jitter); gaps are steps over gap_periods times
// that median. Allocation-free; the IMU and the camera use it with their own codes and bounds.
#include <array>
#include <cstdint>

#include "plv/health/registry.hpp"

namespace plv::health {

struct StampCheckConfig {
  double rate_hz = 0.0;          ///< declared rate (sensor.yaml rate_hz); <= 0: not declared, not compared
  double gap_periods = 2.5;      ///< a step over this many median periods is a gap
  double rate_tolerance = 0.05;  ///< |measured / declared - 1| above this is a rate mismatch
  double min_period_s = 5e-5;    ///< plausible period range for this kind of sensor; outside: units wrong
  double max_period_s = 0.1;
};

/// Camera stamp bounds: frame rates 0.5 .. 1000 Hz; a step over 1.5 median periods is a missing frame
/// (the EuRoC reader's rule: one missing frame doubles the step, jitter of good cameras is far below 0.5).
inline StampCheckConfig camera_stamp_config(double rate_hz) { return StampCheckConfig{rate_hz, 1.5, 0.05, 1e-3, 2.0}; }

/// The codes one stream reports with.
struct StampCodes {
  Code not_increasing;
  Code gap;
  Code rate_mismatch;
  Code units;
};

/// The codes of the IMU's and of the camera's stamps (a live camera loop builds its StampMonitor with
/// camera_stamp_config(rate_hz) and camera_stamp_codes()).
inline StampCodes imu_stamp_codes() {
  return StampCodes{Code::kImuTimeNotIncreasing, Code::kImuGap, Code::kImuRateMismatch, Code::kImuTimestampUnits};
}
inline StampCodes camera_stamp_codes() {
  return StampCodes{Code::kCameraTimeNotIncreasing, Code::kCameraGap, Code::kCameraRateMismatch,
                    Code::kCameraTimestampUnits};
}

class StampMonitor {
 public:
  static constexpr int kBlock = 64;

  /// reg may be null (nothing recorded); source is kept as a pointer and must outlive the monitor. Live
  /// use: rate, units and gap findings come per block, up to kBlock steps after the stamp (0.32 s at
  /// 200 Hz); the engine's own gap handling (FrameHealthInput::gap_bridged) is immediate.
  StampMonitor(const StampCheckConfig& cfg, const StampCodes& codes, Registry* reg, const char* source);

  /// One stamp; index is its position in the stream (for messages). Returns false if the stamp does not
  /// increase (it is then ignored).
  bool feed(TimeNs t_ns, long index);
  /// End of stream: evaluate the last, partial block (at least kMinBlock steps).
  void finish();

  long stamps() const { return stamps_; }
  TimeNs first_t_ns() const { return first_t_; }
  TimeNs last_t_ns() const { return last_t_; }
  /// Median period of the last evaluated block [ns]; 0 before the first.
  double period_ns() const { return period_ns_; }
  bool units_wrong() const { return units_wrong_; }
  std::uint64_t gaps() const { return gaps_; }

 private:
  static constexpr int kMinBlock = 8;
  void evaluate_block();

  StampCheckConfig cfg_;
  StampCodes codes_;
  Registry* reg_;
  const char* source_;
  long stamps_ = 0;
  TimeNs first_t_ = 0;
  TimeNs last_t_ = 0;
  std::array<TimeNs, kBlock> step_{};      ///< steps of the current block
  std::array<TimeNs, kBlock> step_end_{};  ///< stamp ending each step
  std::array<long, kBlock> step_index_{};
  std::array<TimeNs, kBlock> scratch_{};
  int fill_ = 0;
  double period_ns_ = 0.0;
  bool units_wrong_ = false;
  std::uint64_t gaps_ = 0;
};

}  // namespace plv::health
