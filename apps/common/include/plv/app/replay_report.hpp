#pragma once
// plv_replay's outputs: trajectory.tum, timing.csv, summary.json, trajectory.png and the summary table.
#include <string>
#include <vector>

#include "plv/app/replay_runner.hpp"
#include "plv/app/trajectory_metrics.hpp"

namespace plv::replay {

struct Stat {
  double mean = 0, p50 = 0, p99 = 0, max = 0;
};
Stat stat_of(std::vector<double> v);

struct RunInfo {
  std::string dataset, variant, init;
  bool realtime = false;
};

bool write_timing_csv(const std::string& path, const std::vector<FrameTiming>& t, std::string* error);
bool write_summary_json(const std::string& path, const RunInfo& info, const ReplayResult& r, const TrajectoryMetrics* m,
                        std::string* error);
/// X-Y of the SE3-aligned estimate against the ground truth (paper Fig. 3 style). False without the
/// plot library (message in *error).
bool write_trajectory_png(const std::string& path, const plv::eval::Trajectory& est, const plv::eval::Trajectory& gt,
                          const TrajectoryMetrics& m, const std::string& title, std::string* error);
void print_summary(const RunInfo& info, const ReplayResult& r, const TrajectoryMetrics* m);

}  // namespace plv::replay
