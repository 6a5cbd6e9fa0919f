// plv_eval: score any TUM trajectory (timestamp tx ty tz qx qy qz qw, IMU frame) against an ASL ground
// truth with the same metrics as plv_replay (plv::eval: ATE after SE3 and 4-DoF alignment, rotation
// RMSE, RPE over fixed distances, drift from the start).
//
//   plv_eval --est trajectory.tum --gt DIR|state_groundtruth_estimate0/data.csv     (--help: every option)
#include <cstdio>
#include <filesystem>
#include <string>

#include "plv/app/trajectory_metrics.hpp"
#include "plv/cli/cli.hpp"
#include "plv/drivers/euroc/dataset.hpp"
#include "plv/eval/tum_io.hpp"

int main(int argc, char** argv) {
  std::string est_path, gt_path;
  CLI::App app{
      "Scores a TUM trajectory (timestamp tx ty tz qx qy qz qw, IMU frame) against an ASL ground truth with "
      "plv_replay's metrics: ATE after SE3 and 4-DoF alignment, rotation RMSE, RPE over fixed distances, drift "
      "from the start (docs/replay.md). Exit status 1: a file could not be read or the trajectories could not be "
      "compared.",
      "plv_eval"};
  plv::cli::setup(app);
  app.add_option("--est", est_path, "estimated trajectory, TUM format")
      ->required()
      ->check(CLI::ExistingFile)
      ->type_name("TRAJECTORY");
  app.add_option("--gt", gt_path,
                 "ground truth: an ASL folder (DIR/mav0/state_groundtruth_estimate0/data.csv or "
                 "DIR/state_groundtruth_estimate0/data.csv) or the CSV itself")
      ->required()
      ->check(CLI::ExistingPath)
      ->type_name("GT");
  if (const auto rc = plv::cli::parse(app, argc, argv)) return *rc;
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
  if (log.left_out > 0) {
    std::fprintf(stderr, "plv_eval: warning: ... and %llu more dropped rows (%llu in all)\n",
                 static_cast<unsigned long long>(log.left_out), static_cast<unsigned long long>(log.dropped_rows));
  }
  const plv::replay::TrajectoryMetrics m =
      plv::replay::evaluate_trajectory(est, plv::drivers::euroc::to_trajectory(gt));
  std::printf("plv_eval: %s against %s\n", est_path.c_str(), gt_path.c_str());
  plv::replay::print_metrics(m);
  return m.ok ? 0 : 1;
}
