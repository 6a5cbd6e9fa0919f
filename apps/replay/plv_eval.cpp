// plv_eval: score any TUM trajectory (timestamp tx ty tz qx qy qz qw, IMU frame) against an ASL ground
// truth with the same metrics as plv_replay (plv::eval: ATE after SE3 and 4-DoF alignment, rotation
// RMSE, RPE over fixed distances, drift from the start).
//
//   plv_eval --est trajectory.tum --gt DIR|state_groundtruth_estimate0/data.csv
#include <cstdio>
#include <filesystem>
#include <string>

#include "plv/app/trajectory_metrics.hpp"
#include "plv/drivers/euroc/dataset.hpp"
#include "plv/eval/tum_io.hpp"

int main(int argc, char** argv) {
  std::string est_path, gt_path;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--est") {
      est_path = argv[i + 1];
    } else if (a == "--gt") {
      gt_path = argv[i + 1];
    } else {
      est_path.clear();
      break;
    }
  }
  if (est_path.empty() || gt_path.empty()) {
    std::fprintf(stderr, "usage: %s --est TRAJECTORY.tum --gt ASL_DIR|GROUNDTRUTH.csv\n", argv[0]);
    return 2;
  }
  if (std::filesystem::is_directory(gt_path)) {
    for (const char* sub : {"/mav0/state_groundtruth_estimate0/data.csv", "/state_groundtruth_estimate0/data.csv"}) {
      if (std::filesystem::exists(gt_path + sub)) {
        gt_path += sub;
        break;
      }
    }
  }
  std::string err;
  plv::eval::Trajectory est;
  if (!plv::eval::read_tum(est_path, est, &err)) {
    std::fprintf(stderr, "plv_eval: %s\n", err.c_str());
    return 1;
  }
  std::vector<plv::drivers::euroc::GroundTruthState> gt;
  plv::drivers::euroc::ReadLog log;
  if (!plv::drivers::euroc::read_groundtruth(gt_path, &gt, &log, &err)) {
    std::fprintf(stderr, "plv_eval: %s\n", err.c_str());
    return 1;
  }
  for (const std::string& m : log.messages) std::fprintf(stderr, "plv_eval: warning: %s\n", m.c_str());
  const plv::replay::TrajectoryMetrics m =
      plv::replay::evaluate_trajectory(est, plv::drivers::euroc::to_trajectory(gt));
  std::printf("plv_eval: %s against %s\n", est_path.c_str(), gt_path.c_str());
  plv::replay::print_metrics(m);
  return m.ok ? 0 : 1;
}
