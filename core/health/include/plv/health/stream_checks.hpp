#pragma once
// Load-time checks of a recorded IMU stream and camera stamps (docs/health.md "Stream checks"). They feed
// the same monitors the live sources use (ImuMonitor, StampMonitor, CoverageMonitor), so a file and a live
// source are judged by the same rules. May be called from any thread at load time.
#include <cstddef>
#include <cstdint>

#include "plv/estimator/imu.hpp"
#include "plv/health/coverage.hpp"
#include "plv/health/imu_monitor.hpp"
#include "plv/health/stamp_monitor.hpp"

namespace plv::health {

struct StreamInput {
  const ImuSample* imu = nullptr;
  std::size_t imu_count = 0;
  const TimeNs* frames = nullptr;  ///< camera stamps
  std::size_t frame_count = 0;
  const char* imu_source = "imu";  ///< names in messages, e.g. the files' paths
  const char* cam_source = "camera";
};

struct StreamCheckConfig {
  ImuCheckConfig imu;
  StampCheckConfig camera = camera_stamp_config(0.0);
  CoverageConfig coverage;
};

/// Every stream rule over the whole recording; findings go to reg. Returns true if no refusal was added.
bool check_streams(const StreamInput& in, const StreamCheckConfig& cfg, Registry& reg);

}  // namespace plv::health
