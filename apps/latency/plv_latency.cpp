// plv_latency: worst-case latency of the whole threaded system on a dataset (docs/platform.md).
//
//   plv_latency --dataset DIR [--variant V] [--init auto|static|dynamic|gt] [--start S] [--max-frames N]
//               [--fast] [--stress N] [--rt] [--pin] [--rate-hz R] [--jitter-interval-us U] [--decode-at-release]
//               [--out DIR]
//
// Replays the sequence paced in real time (or --fast: as fast as possible with backpressure) through
// platform::Pipeline (IMU, camera, front-end and estimator threads over rings, fixed-rate estimator loop)
// with the VIO engine (core/vio, plv/vio/engine.hpp), optionally next to N busy-looping stress threads.
// In the same run a cyclictest-style thread measures the machine's own timer wake-up jitter, so VM
// jitter can be told from the system's own cost. Heap allocations of the estimator thread after start-up
// are counted (plv::alloc_counter, per thread). --rt asks for SCHED_FIFO priorities (IMU 80, estimator
// 75, camera 70, front end 60, jitter thread 75), mlockall and a heap prefault; --pin additionally pins
// IMU + estimator + jitter to CPU 1 and camera + front end to CPU 0. Refusals are printed; the run goes on.
// Paced, the replay camera decodes each PNG ahead of the frame's release time into its pool buffer
// (replay_source.hpp), so the camera stage is release + hand-over, as with a live camera's raw pixels;
// --decode-at-release decodes after the release instead (the PNG decode is then in the camera stage).
// (--predecode, which decoded every frame up front and copied it at release, was removed: decoding
// ahead does the same without the copy and the start-up cost.)
//
// Writes latency.csv (per frame), summary.json, latency.png to --out (default plv_latency_out) and
// prints the latency table.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "plv/app/alloc_counting_engine.hpp"
#include "plv/app/euroc_replay.hpp"
#include "plv/app/euroc_vio.hpp"
#include "plv/app/health_output.hpp"
#include "plv/app/latency_report.hpp"
#include "plv/app/load_sequence.hpp"
#include "plv/app/replay_runner.hpp"
#include "plv/app/rt_policy.hpp"
#include "plv/app/trajectory_metrics.hpp"
#include "plv/cli/cli.hpp"
#include "plv/platform/alloc_counter.hpp"
#include "plv/platform/jitter.hpp"
#include "plv/platform/pipeline.hpp"
#include "plv/vio/variant.hpp"

namespace {

void print_thread_report(const char* name, const plv::platform::ThreadReport& r) {
  std::printf("  thread %-10s", name);
  std::printf(" priority %s: %s; affinity %s\n", plv::platform::to_string(r.priority.status), r.priority.detail,
              plv::platform::to_string(r.affinity.status));
}

}  // namespace

int main(int argc, char** argv) {
  std::string dataset, variant = "plv-iekf", init = "auto", out = "plv_latency_out";
  bool fast = false, rt = false, pin = false, decode_at_release = false, predecode = false;
  int max_frames = 0, stress = 0;
  double rate_hz = 200.0, jitter_interval_us = 1000.0, start_s = 0.0;
  CLI::App app{
      "plv_latency: worst-case latency of the whole threaded system (platform::Pipeline with the VIO engine) on "
      "an ASL / EuRoC sequence, paced in real time; writes latency.csv, summary.json, latency.png to --out and "
      "prints the latency table (docs/platform.md).",
      "plv_latency"};
  plv::cli::setup(app);
  app.add_option("--dataset", dataset, "ASL sequence folder (holding mav0/, or mav0 itself)")
      ->required()
      ->check(CLI::ExistingDirectory);
  app.add_option("--variant", variant, "filter variant (as plv_replay)")
      ->check(CLI::IsMember(plv::vio::variant_names()))
      ->capture_default_str();
  CLI::Option* init_opt = app.add_option("--init", init, "initialization: auto, static, dynamic or gt (as plv_replay)")
                              ->check(CLI::IsMember(plv::replay::init_names()))
                              ->capture_default_str();
  app.add_option("--start", start_s, "skip the frames of the first S seconds and the IMU before them (as plv_replay)")
      ->transform(plv::cli::real(0.0, std::numeric_limits<double>::infinity()))
      ->capture_default_str();
  app.add_option("--max-frames", max_frames, "process only the first N frames (0: all)")
      ->transform(plv::cli::integer(0, std::numeric_limits<int>::max()))
      ->capture_default_str();
  app.add_flag("--fast", fast, "as fast as possible with backpressure instead of paced in real time");
  app.add_option("--stress", stress, "busy-looping stress threads next to the system")
      ->transform(plv::cli::integer(0, std::numeric_limits<int>::max()))
      ->capture_default_str();
  app.add_flag("--rt", rt,
               "SCHED_FIFO priorities (IMU 80, estimator 75, camera 70, front end 60, jitter thread 75), mlockall "
               "and a heap prefault; refusals are printed and the run goes on");
  app.add_flag("--pin", pin, "pin IMU + estimator + jitter thread to CPU 1, camera + front end to CPU 0");
  app.add_option("--rate-hz", rate_hz, "estimator loop rate [Hz]")
      ->transform(plv::cli::positive())
      ->capture_default_str();
  app.add_option("--jitter-interval-us", jitter_interval_us, "period of the concurrent timer-jitter thread [us] (>= 1)")
      ->transform(plv::cli::real(1.0, std::numeric_limits<double>::infinity()))
      ->capture_default_str();
  app.add_flag("--decode-at-release", decode_at_release,
               "paced: decode each PNG after its release time (in the camera stage) instead of ahead of it");
  app.add_flag("--predecode", predecode, "removed (refused): the paced camera now decodes ahead by default");
  app.add_option("--out", out, "output folder, created if missing")->capture_default_str();
  if (const auto rc = plv::cli::parse(app, argc, argv)) return *rc;
  if (predecode) {
    std::fprintf(stderr,
                 "--predecode was removed: the paced replay camera now decodes ahead of the release time by "
                 "default (--decode-at-release gives the old in-path decode)\n");
    return 2;
  }
  const bool init_given = init_opt->count() > 0;
  plv::drivers::euroc::EurocSequence seq;
  // The load-time checks' findings (docs/replay.md "Refusals at load"): kept for the summary writer.
  auto load_findings = std::make_unique<plv::health::Registry>();
  if (!plv::replay::load_sequence("plv_latency", dataset, init_given, &init, &seq, load_findings.get())) return 1;
  if (!plv::replay::apply_start("plv_latency", start_s, &seq)) return 1;
  if (seq.images.empty() || seq.imu.empty()) {
    std::fprintf(stderr, "plv_latency: %s has no images or no IMU\n", dataset.c_str());
    return 1;
  }
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) {
    std::fprintf(stderr, "plv_latency: cannot create %s: %s\n", out.c_str(), ec.message().c_str());
    return 1;
  }

  plv::latency::LatencyRun run;
  run.dataset = seq.mav0_dir;
  run.variant = variant;
  run.init = init;
  run.paced = !fast;
  run.stress_threads = stress;
  run.rt = rt;
  run.rate_hz = rate_hz;
  run.decode_ahead = !decode_at_release;
  plv::latency::load_average(run.load_before);

  // Process-wide real-time setup (memory) first, so everything touched later is locked.
  if (rt) plv::app::apply_process_rt_setup(stdout);

  const std::size_t total = plv::replay::replay_frames(seq, max_frames);
  auto src = std::make_unique<plv::replay::EurocReplay>(seq, total, !fast, 0);
  src->cam_src.set_decode_ahead(!decode_at_release);
  plv::replay::LimitedCamera& camera = src->camera;
  plv::replay::ReplayImu& imu = src->imu;
  const std::unique_ptr<plv::vio::VioEngine> engine =
      plv::vio::make_vio_engine(plv::replay::calibration_of(seq),
                                plv::replay::engine_options(seq, variant, plv::replay::init_method(init), total));
  if (!engine) {
    std::fprintf(stderr, "plv_latency: no VIO engine for variant %s, init %s\n", variant.c_str(), init.c_str());
    return 1;
  }
  plv::replay::AllocCountingEngine counting(*engine);

  plv::platform::PipelineConfig cfg;
  cfg.backpressure = fast;
  cfg.fixed_rate = true;
  cfg.rate_hz = rate_hz;
  cfg.max_frames = total + 16;
  plv::platform::JitterConfig jc;
  plv::app::apply_thread_policy(rt, pin, &cfg, &jc.rt);
  // Anchor the pacer now (before any thread reads), so sensor stamps map to CLOCK_MONOTONIC exactly:
  // a sample stamped t is released at t + stamp_to_mono.
  cfg.stamp_to_mono_ns = src->anchor_pacer();
  auto pipeline = std::make_unique<plv::platform::Pipeline<plv::frontend::FramePacket>>(cfg, imu, camera, counting);

  // Stress load and the concurrent timer-jitter measurement.
  std::atomic<bool> stop_stress{false};
  std::vector<std::thread> stressors;
  stressors.reserve(static_cast<std::size_t>(stress));
  for (int i = 0; i < stress; ++i) {
    stressors.emplace_back([&stop_stress] {
      volatile std::uint64_t x = 0;
      while (!stop_stress.load(std::memory_order_relaxed)) x = x + 1;
    });
  }
  auto jitter = std::make_unique<plv::platform::JitterResult>();
  jc.interval_ns = static_cast<plv::TimeNs>(jitter_interval_us * 1e3);
  const plv::TimeNs span = seq.images[total - 1].t_ns - seq.images.front().t_ns;
  jc.loops = fast ? 2000 : static_cast<std::uint64_t>(std::max<plv::TimeNs>(span / jc.interval_ns, 100));
  std::thread jitter_thread([&] { plv::platform::measure_jitter(jc, *jitter); });

  std::printf("plv_latency: %zu frames of %s, %s\n", total, seq.mav0_dir.c_str(),
              fast ? "fast (backpressure)" : "paced in real time");
  std::fflush(stdout);
  pipeline->run();
  jitter_thread.join();
  stop_stress = true;
  for (auto& t : stressors) t.join();
  plv::latency::load_average(run.load_after);

  if (rt || pin) {
    const char* names[4] = {"estimator", "frontend", "camera", "imu"};
    for (int i = 0; i < 4; ++i) print_thread_report(names[i], pipeline->reports()[i]);
    std::printf("  jitter thread:\n");
    jitter->rt.print(stdout);
  }

  run.stats = &pipeline->stats();
  run.hist = &pipeline->histograms();
  run.frames.assign(pipeline->timings(), pipeline->timings() + pipeline->num_timings());
  run.jitter = &jitter->wake_latency;
  run.jitter_overruns = jitter->loop.overruns;
  run.jitter_interval_ns = jc.interval_ns;
  run.estimator_allocations = counting.allocations();
  run.allocations_hook_malloc = plv::platform::alloc_counter::hooks_malloc();
  run.frames_total = total;
  plv::replay::ReplayResult res = plv::replay::collect_result(seq, *engine, camera, imu);
  res.findings.merge(*load_findings);  // the load-time checks' warnings reach summary.json and the verdict
  const bool camera_failed = pipeline->stats().camera_end == plv::platform::SourceStatus::kError;
  run.findings = &res.findings;
  run.health = &res.health;
  run.other_ok = res.ok && !camera_failed;
  run.init_summary = res.init;
  if (!seq.gt.empty() && res.est.size() > 2) {
    const plv::replay::TrajectoryMetrics m = plv::replay::evaluate_trajectory(res.est, seq.gt_poses);
    if (m.ok) {
      run.ate_se3_m = m.ate_se3.position_rmse_m;
      run.ate_poses = static_cast<std::uint64_t>(std::max(m.pairs, 0));
    }
  }

  plv::latency::print_table(stdout, run);
  plv::app::print_health(stdout, res.findings, res.health);
  std::string err;
  bool ok = plv::latency::write_latency_csv(out + "/latency.csv", run, &err) &&
            plv::app::write_health_csv(out + "/health.csv", res.pose_health, &err) &&
            plv::latency::write_summary_json(out + "/summary.json", run, &err);
  if (!ok) std::fprintf(stderr, "plv_latency: %s\n", err.c_str());
  if (!plv::latency::write_latency_png(out + "/latency.png", run, &err)) {
    std::fprintf(stderr, "plv_latency: latency.png: %s\n", err.c_str());
  }
  std::printf("  outputs in %s/ (latency.csv, health.csv, summary.json, latency.png)\n", out.c_str());
  if (!res.ok) {
    std::fprintf(stderr, "plv_latency: %s\n", res.message.c_str());
    return 1;
  }
  if (camera_failed) {
    std::fprintf(stderr, "plv_latency: camera: %s\n", camera.last_error());
    return 1;
  }
  if (!plv::app::run_verdict(res.findings, res.health, true)) {
    std::fprintf(stderr, "plv_latency: run not ok: %s\n",
                 res.health.final_state == plv::health::HealthState::kLost ? "the estimate ended lost"
                                                                           : "a refusal was recorded");
    return 1;
  }
  return ok ? 0 : 1;
}
