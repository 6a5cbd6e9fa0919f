#pragma once
// summary.json's "init" block (docs/replay.md): which initializer started the filter and when, the
// attempts and the refusals by reason, and for a dynamic start on a dataset with ground truth the errors at
// the initialization instant. Plain data, so the replay and the threaded programs write the same block.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "plv/app/json_output.hpp"

namespace plv::app {

struct InitSummary {
  std::string requested;  ///< --init: static | gt | dynamic | auto
  std::string mode;       ///< the initializer that started the filter: static | gt | dynamic; "" if none did
  double t_s = -1.0;      ///< filter start, seconds after the first frame the engine received (-1: never)
  std::uint64_t attempts = 0;
  std::vector<std::pair<std::string, std::uint64_t>> refusals;
  std::uint64_t resets = 0;  ///< filter resets on a lost verdict (recovery)
  double reinit_s = 0;       ///< seconds spent re-initializing after resets (sensor time)
  bool recovered = false;    ///< resets > 0 and the last one was followed by a re-initialization
  /// Dynamic start against the ground truth at the initialization instant (have_errors: computed).
  bool have_errors = false;
  double gravity_error_deg = 0;  ///< angle between estimated and true gravity direction in the IMU frame
  double speed_error_m_s = 0;    ///< |R^T v - R_gt^T v_gt|: the velocity error in the IMU frame (yaw free)
  double scale_error_pct = 0;    ///< window displacement |p_newest - p_first|, estimated / true - 1, in %
};

/// {"requested", "mode", "t_s", "attempts", "refusals": {reason: count}[, "at_init_vs_ground_truth": {...}]}.
Json init_summary_json(const InitSummary& s);

}  // namespace plv::app
