// plv_latency: worst-case latency of the whole threaded system on a dataset (docs/platform.md).
//
//   plv_latency --dataset DIR [--variant V] [--init gt|static] [--max-frames N] [--fast] [--stress N]
//               [--rt] [--pin] [--rate-hz R] [--jitter-interval-us U] [--decode-at-release] [--out DIR]
//
// Replays the sequence paced in real time (or --fast: as fast as possible with backpressure) through
// platform::Pipeline (IMU, camera, front-end and estimator threads over rings, fixed-rate estimator loop)
// with the VIO engine (apps/replay/vio_engine.hpp), optionally next to N busy-looping stress threads.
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
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "alloc_counting_engine.hpp"
#include "latency_report.hpp"
#include "load_sequence.hpp"
#include "plv/drivers/euroc/replay_source.hpp"
#include "plv/platform/alloc_counter.hpp"
#include "plv/platform/jitter.hpp"
#include "plv/platform/pipeline.hpp"
#include "plv/platform/rt_setup.hpp"
#include "replay_metrics.hpp"
#include "replay_pipeline.hpp"
#include "replay_sources.hpp"

namespace {

int usage(const char* argv0) {
  std::fprintf(stderr,
               "usage: %s --dataset DIR [--variant plv-iekf|pl-iekf|iekf|plv-msckf|pl-msckf|msckf] "
               "[--init static|gt] [--max-frames N] [--fast] [--stress N] [--rt] [--pin] [--rate-hz R] "
               "[--jitter-interval-us U] [--decode-at-release] [--out DIR]\n",
               argv0);
  return 2;
}

void print_thread_report(const char* name, const plv::platform::ThreadReport& r) {
  std::printf("  thread %-10s", name);
  std::printf(" priority %s: %s; affinity %s\n", plv::platform::to_string(r.priority.status), r.priority.detail,
              plv::platform::to_string(r.affinity.status));
}

}  // namespace

int main(int argc, char** argv) {
  std::string dataset, variant = "plv-iekf", init = "gt", out = "plv_latency_out";
  bool init_given = false, fast = false, rt = false, pin = false, decode_at_release = false;
  int max_frames = 0, stress = 0;
  double rate_hz = 200.0, jitter_interval_us = 1000.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* v = nullptr;
    if (a == "--dataset" && (v = value())) {
      dataset = v;
    } else if (a == "--variant" && (v = value())) {
      variant = v;
    } else if (a == "--init" && (v = value())) {
      init = v;
      init_given = true;
    } else if (a == "--max-frames" && (v = value())) {
      max_frames = std::atoi(v);
    } else if (a == "--stress" && (v = value())) {
      stress = std::max(0, std::atoi(v));
    } else if (a == "--rate-hz" && (v = value())) {
      rate_hz = std::atof(v);
    } else if (a == "--jitter-interval-us" && (v = value())) {
      jitter_interval_us = std::atof(v);
    } else if (a == "--out" && (v = value())) {
      out = v;
    } else if (a == "--fast") {
      fast = true;
    } else if (a == "--rt") {
      rt = true;
    } else if (a == "--pin") {
      pin = true;
    } else if (a == "--decode-at-release") {
      decode_at_release = true;
    } else if (a == "--predecode") {
      std::fprintf(stderr,
                   "--predecode was removed: the paced replay camera now decodes ahead of the release time by "
                   "default (--decode-at-release gives the old in-path decode)\n");
      return usage(argv[0]);
    } else if (a == "-h" || a == "--help") {
      usage(argv[0]);
      return 0;
    } else {
      std::fprintf(stderr, "unknown or incomplete argument '%s'\n", a.c_str());
      return usage(argv[0]);
    }
  }
  if (dataset.empty()) return usage(argv[0]);
  if (!plv::replay::check_run_options("plv_latency", variant, init)) return usage(argv[0]);
  if (!(rate_hz > 0.0) || !(jitter_interval_us >= 1.0)) {
    std::fprintf(stderr, "plv_latency: --rate-hz must be > 0 and --jitter-interval-us >= 1\n");
    return usage(argv[0]);
  }
  plv::drivers::euroc::EurocSequence seq;
  if (!plv::replay::load_sequence("plv_latency", dataset, init_given, &init, &seq)) return 1;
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
  if (rt) {
    plv::platform::RtConfig pc;
    pc.lock_memory = true;
    pc.prefault_heap_bytes = 64u << 20;
    std::printf("real-time setup (process):\n");
    plv::platform::apply_rt_setup(pc).print(stdout);
  }

  const std::size_t total = plv::replay::replay_frames(seq, max_frames);
  plv::drivers::euroc::ReplayPacer pacer(!fast);
  plv::drivers::euroc::EurocImuSource imu_src(seq, &pacer, 0);
  plv::drivers::euroc::EurocCameraSource cam_src(seq, &pacer, 0);
  cam_src.set_decode_ahead(!decode_at_release);
  plv::replay::LimitedCamera camera(cam_src, total, 0);
  plv::replay::ReplayImu imu(imu_src, 0, plv::replay::last_frame_stamp(seq, total));
  const std::unique_ptr<plv::replay::VioEngine> engine =
      plv::replay::make_vio_engine(seq, variant, plv::replay::init_mode(init), total);
  plv::replay::AllocCountingEngine counting(*engine);

  plv::platform::PipelineConfig cfg;
  cfg.backpressure = fast;
  cfg.fixed_rate = true;
  cfg.rate_hz = rate_hz;
  cfg.max_frames = total + 16;
  plv::platform::JitterConfig jc;
  plv::latency::apply_thread_policy(rt, pin, &cfg, &jc.rt);
  // Anchor the pacer now (before any thread reads), so sensor stamps map to CLOCK_MONOTONIC exactly:
  // a sample stamped t is released at t + stamp_to_mono.
  const plv::TimeNs t_first = std::min(seq.imu.front().t_ns, seq.images.front().t_ns);
  const plv::TimeNs before = plv::platform::now_ns();
  pacer.wait_until_due(t_first, 0);
  const plv::TimeNs after = plv::platform::now_ns();
  cfg.stamp_to_mono_ns = fast ? 0 : before + (after - before) / 2 - t_first;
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
  const plv::replay::ReplayResult res = plv::replay::collect_result(seq, *engine, camera, imu);
  if (!seq.gt.empty() && res.est.size() > 2) {
    const plv::replay::TrajectoryMetrics m = plv::replay::evaluate_trajectory(res.est, seq.gt_poses);
    if (m.ok) run.ate_se3_m = m.ate_se3.position_rmse_m;
  }

  plv::latency::print_table(stdout, run);
  std::string err;
  bool ok = plv::latency::write_latency_csv(out + "/latency.csv", run, &err) &&
            plv::latency::write_summary_json(out + "/summary.json", run, &err);
  if (!ok) std::fprintf(stderr, "plv_latency: %s\n", err.c_str());
  if (!plv::latency::write_latency_png(out + "/latency.png", run, &err)) {
    std::fprintf(stderr, "plv_latency: latency.png: %s\n", err.c_str());
  }
  std::printf("  outputs in %s/ (latency.csv, summary.json, latency.png)\n", out.c_str());
  if (!res.ok) {
    std::fprintf(stderr, "plv_latency: %s\n", res.message.c_str());
    return 1;
  }
  if (pipeline->stats().camera_end == plv::platform::SourceStatus::kError) {
    std::fprintf(stderr, "plv_latency: camera: %s\n", camera.last_error());
    return 1;
  }
  return ok ? 0 : 1;
}
