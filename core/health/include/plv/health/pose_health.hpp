#pragma once
// The health state of one output pose: what the engine records per pose and the pose streams' health.csv
// carries (docs/health.md "Health", docs/replay.md "Outputs").
#include <cstdint>

#include "plv/health/health_monitor.hpp"

namespace plv::health {

struct PoseHealth {
  std::int64_t t_ns = 0;
  HealthState state = HealthState::kOk;
  HealthReason reason = HealthReason::kCount;  ///< first reason of the state (kCount: ok)
  std::uint32_t reasons = 0;                   ///< all reasons of the pose (bit())
};

}  // namespace plv::health
