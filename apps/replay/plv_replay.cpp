// plv_replay: replay an ASL / EuRoC sequence through the drivers -> front end -> filter path and score it
// against the ground truth.
//
//   plv_replay --dataset DIR [--variant plv-iekf|pl-iekf|iekf|plv-msckf|msckf] [--init auto|static|dynamic|gt]
//              [--start S] [--realtime] [--out DIR] [--max-frames N]
//
// Writes to --out (default plv_replay_out): trajectory.tum, timing.csv, summary.json, trajectory.png, and
// prints the summary table. Progress (frames, rate, running drift) goes to stderr on a terminal only.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "plv/app/health_output.hpp"
#include "plv/app/load_sequence.hpp"
#include "plv/app/replay_report.hpp"
#include "plv/app/replay_runner.hpp"
#include "plv/app/trajectory_metrics.hpp"
#include "plv/cli/cli.hpp"
#include "plv/eval/tum_io.hpp"
#include "plv/vio/variant.hpp"

int main(int argc, char** argv) {
  plv::replay::ReplayOptions opt;
  std::string dataset, out = "plv_replay_out", init = "auto";
  double start_s = 0.0;
  CLI::App app{
      "plv_replay: replay an ASL / EuRoC sequence through the drivers -> front end -> filter path and score it "
      "against the ground truth. Writes trajectory.tum, timing.csv, summary.json and trajectory.png to --out and "
      "prints the summary table (docs/replay.md).",
      "plv_replay"};
  plv::cli::setup(app);
  app.add_option("--dataset", dataset, "ASL sequence folder (holding mav0/, or mav0 itself)")
      ->required()
      ->check(CLI::ExistingDirectory);
  app.add_option("--variant", opt.variant,
                 "filter variant: error form (msckf / iekf) and measurements (pl-: lines, plv-: lines and VPs)")
      ->check(CLI::IsMember(plv::vio::variant_names()))
      ->capture_default_str();
  CLI::Option* init_opt =
      app.add_option("--init", init,
                     "initialization (docs/init.md): auto = static when the standstill test passes, dynamic while it "
                     "fails, whichever succeeds first; static = standstill detection; dynamic = from a window of "
                     "motion; gt = ground-truth state at the first frame inside the ground truth")
          ->check(CLI::IsMember(plv::replay::init_names()))
          ->capture_default_str();
  app.add_option("--start", start_s,
                 "skip the frames of the first S seconds and the IMU before the first frame kept (start anywhere)")
      ->transform(plv::cli::real(0.0, std::numeric_limits<double>::infinity()))
      ->capture_default_str();
  app.add_flag("--realtime", opt.realtime,
               "pace the replay at the sensors' stamps in real time (default: as fast as possible)");
  app.add_option("--out", out, "output folder, created if missing")->capture_default_str();
  app.add_option("--max-frames", opt.max_frames, "process only the first N frames (0: all)")
      ->transform(plv::cli::integer(0, std::numeric_limits<int>::max()))
      ->capture_default_str();
  if (const auto rc = plv::cli::parse(app, argc, argv)) return *rc;
  const bool init_given = init_opt->count() > 0;

  plv::drivers::euroc::EurocSequence seq;
  // The load-time checks' findings (docs/replay.md "Refusals at load"): kept for the summary writer.
  auto load_findings = std::make_unique<plv::health::Registry>();
  if (!plv::replay::load_sequence("plv_replay", dataset, init_given, &init, &seq, load_findings.get())) return 1;
  if (!plv::replay::apply_start("plv_replay", start_s, &seq)) return 1;
  opt.init = plv::replay::init_method(init);

  const bool tty = isatty(STDERR_FILENO) != 0;
  const auto t_start = std::chrono::steady_clock::now();
  auto progress = [&](std::size_t k, std::size_t n, const plv::eval::Trajectory& est) {
    if (!tty || est.empty()) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    plv::eval::StampedPose g;
    std::string e = "-";
    plv::eval::StampedPose g0;
    if (plv::eval::interpolate(seq.gt_poses, est.back().t_ns, 100'000'000, g) &&
        plv::eval::interpolate(seq.gt_poses, est.front().t_ns, 100'000'000, g0)) {
      const plv::Mat3 R0 = est.front().R_W_I * g0.R_W_I.transpose();
      const double d = ((est.back().p_I_in_W - est.front().p_I_in_W) - R0 * (g.p_I_in_W - g0.p_I_in_W)).norm();
      char b[32];
      std::snprintf(b, sizeof b, "%.3f m", d);
      e = b;
    }
    std::fprintf(stderr, "\r  frame %zu/%zu  %.1f frames/s  drift %s   ", k, n, static_cast<double>(k) / s, e.c_str());
    std::fflush(stderr);
  };
  plv::replay::ReplayResult r = plv::replay::run_replay(seq, opt, progress);
  r.findings.merge(*load_findings);  // the load-time checks' warnings reach summary.json and the verdict
  if (tty) std::fprintf(stderr, "\n");

  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) {
    std::fprintf(stderr, "plv_replay: cannot create %s: %s\n", out.c_str(), ec.message().c_str());
    return 1;
  }
  plv::replay::RunInfo info{seq.mav0_dir, opt.variant, init, opt.realtime};
  plv::replay::TrajectoryMetrics m;
  const bool have_gt = !seq.gt.empty();
  if (have_gt && !r.est.empty()) m = plv::replay::evaluate_trajectory(r.est, seq.gt_poses);
  std::string err;
  bool io_ok = plv::eval::write_tum(out + "/trajectory.tum", r.est, &err) &&
               plv::app::write_health_csv(out + "/health.csv", r.pose_health, &err) &&
               plv::replay::write_timing_csv(out + "/timing.csv", r.timing, &err) &&
               plv::replay::write_summary_json(out + "/summary.json", info, r, have_gt ? &m : nullptr, &err);
  if (!io_ok) std::fprintf(stderr, "plv_replay: %s\n", err.c_str());
  if (have_gt && m.ok &&
      !plv::replay::write_trajectory_png(out + "/trajectory.png", r.est, seq.gt_poses, m,
                                         opt.variant + ": X-Y, estimate against ground truth", &err)) {
    std::fprintf(stderr, "plv_replay: trajectory.png: %s\n", err.c_str());
  }
  plv::replay::print_summary(info, r, have_gt ? &m : nullptr);
  std::printf("  outputs in %s/ (trajectory.tum, health.csv, timing.csv, summary.json%s)\n", out.c_str(),
              have_gt && m.ok ? ", trajectory.png" : "");
  if (!r.ok) {
    std::fprintf(stderr, "plv_replay: %s\n", r.message.c_str());
    return 1;
  }
  if (!plv::replay::run_ok(r)) {
    std::fprintf(
        stderr, "plv_replay: run not ok: %s\n",
        r.health.final_state == plv::health::HealthState::kLost ? "the estimate ended lost" : "a refusal was recorded");
    return 1;
  }
  return io_ok ? 0 : 1;
}
