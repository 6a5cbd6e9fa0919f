// plv_live: the whole system on the live sensors -- a V4L2 camera and an IMU over CAN or SPI (ADIS16448)
// -- configured by a YAML file with Kalibr/EuRoC calibration files (docs/drivers.md, "plv_live").
//
//   plv_live CONFIG.yaml [--record DIR] [--record-only] [--duration S] [--out DIR] [--variant V]
//            [--rate-hz R] [--rt] [--pin] [--no-jitter]
//
// Default: platform::Pipeline with the VIO engine (live_vio.hpp), static initialization (keep the robot
// at rest at start), pose stream and per-frame trajectory (TUM) and plv_latency's latency report in
// --out; --record DIR also writes an ASL folder of what the estimator processed, which plv_replay
// replays to the same trajectory. --record-only: the sensors to the ASL folder without the estimator
// (record_only.hpp; the only mode of the static QEMU guest build and of builds without apps/replay).
// Ctrl-C / SIGTERM stop cleanly with the summary (frames, drops, overflows per source).
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "live_config.hpp"
#include "live_sources.hpp"
#include "record_only.hpp"
#ifdef PLV_LIVE_HAVE_ESTIMATOR
#include "live_vio.hpp"
#include "plv/platform/rt_setup.hpp"
#include "plv/sim/monte_carlo.hpp"
#include "replay_pipeline.hpp"
#endif

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int /*sig*/) { g_stop.store(true); }

int usage() {
  std::fprintf(stderr,
               "usage: plv_live CONFIG.yaml [--record DIR] [--record-only] [--duration S] [--out DIR] "
               "[--variant V] [--rate-hz R] [--rt] [--pin] [--no-jitter]\n");
  return 2;
}

#ifdef PLV_LIVE_HAVE_ESTIMATOR
int run_estimator(const plv::live::LiveConfig& cfg, const plv::drivers::euroc::EurocSequence& calib,
                  plv::live::LiveSources& src, bool rt, bool pin, bool jitter) {
  std::string err;
  if (!plv::live::check_image_size(calib.cam, src.camera->width(), src.camera->height(), &err)) {
    std::fprintf(stderr, "error: %s\n", err.c_str());
    return 1;
  }
  plv::live::LiveOptions opt;
  opt.variant = cfg.variant;
  opt.init = plv::replay::InitMode::kStatic;
  opt.rate_hz = cfg.rate_hz;
  opt.duration_s = cfg.duration_s;
  // Per-frame records for the whole run (at the granted frame rate, 25 % margin), at most 200 000 frames
  // (~3 h at 20 Hz); later frames are counted and only in the pose stream.
  const double fps = src.camera->frame_interval_s() > 0 ? 1.0 / src.camera->frame_interval_s() : 100.0;
  opt.max_frames = static_cast<std::size_t>(std::min(200'000.0, std::ceil(1.25 * cfg.duration_s * fps) + 64));
  opt.out_dir = cfg.out_dir;
  opt.record_path = cfg.record_path;
  opt.cam_yaml = cfg.camera_calibration;
  opt.imu_yaml = cfg.imu_calibration;
  opt.rt = rt;
  opt.pin = pin;
  opt.measure_jitter = jitter;
  opt.status = stdout;
  opt.label = "live " + cfg.camera.device +
              (cfg.imu == plv::live::ImuKind::kCan ? " + CAN " + cfg.can.interface : " + ADIS16448 " + cfg.spi.path);
  if (rt) {  // process-wide first, so everything touched later is locked
    plv::platform::RtConfig pc;
    pc.lock_memory = true;
    pc.prefault_heap_bytes = 64u << 20;
    std::printf("real-time setup (process):\n");
    plv::platform::apply_rt_setup(pc).print(stdout);
  }
  auto sys = plv::live::LiveSystem::create(calib, *src.imu, *src.camera, opt, &err);
  if (!sys) {
    std::fprintf(stderr, "error: %s\n", err.c_str());
    return 1;
  }
  std::printf("plv_live: %s, variant %s, static initialization: keep the robot at rest until the estimate starts\n",
              opt.label.c_str(), opt.variant.c_str());
  std::fflush(stdout);
  sys->run(g_stop);
  if (!sys->finish(stdout, &err)) {
    std::fprintf(stderr, "error: %s\n", err.c_str());
    return 1;
  }
  return 0;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  std::string err;
  plv::live::LiveConfig cfg;
  if (!plv::live::load_live_config(argv[1], &cfg, &err)) {
    std::fprintf(stderr, "error: %s\n", err.c_str());
    return 1;
  }
  bool record_only = false, rt = false, pin = false, jitter = true;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--record" && has_value) {
      cfg.record_path = argv[++i];
    } else if (a == "--duration" && has_value) {
      cfg.duration_s = std::atof(argv[++i]);
    } else if (a == "--out" && has_value) {
      cfg.out_dir = argv[++i];
    } else if (a == "--variant" && has_value) {
      cfg.variant = argv[++i];
    } else if (a == "--rate-hz" && has_value) {
      cfg.rate_hz = std::atof(argv[++i]);
    } else if (a == "--record-only") {
      record_only = true;
    } else if (a == "--rt") {
      rt = true;
    } else if (a == "--pin") {
      pin = true;
    } else if (a == "--no-jitter") {
      jitter = false;
    } else {
      std::fprintf(stderr, "error: unknown or incomplete option %s\n", a.c_str());
      return usage();
    }
  }
  if (!(cfg.duration_s > 0) || !(cfg.rate_hz >= 1)) {
    std::fprintf(stderr, "error: --duration must be > 0 s and --rate-hz >= 1\n");
    return usage();
  }
#ifndef PLV_LIVE_HAVE_ESTIMATOR
  if (!record_only) {
    std::fprintf(stderr,
                 "error: this plv_live is built without the estimator (no apps/replay in this build); "
                 "use --record-only\n");
    return 2;
  }
#endif

#ifdef PLV_LIVE_HAVE_ESTIMATOR
  // The estimator's calibration before any device is opened.
  plv::drivers::euroc::EurocSequence calib;
  if (!record_only && !plv::replay::known_variant(cfg.variant)) {
    std::fprintf(stderr, "error: unknown variant '%s' (known: %s)\n", cfg.variant.c_str(),
                 plv::sim::known_variant_names());
    return 2;
  }
  if (!record_only && !plv::live::load_live_calibration(cfg.camera_calibration, cfg.imu_calibration, &calib, &err)) {
    std::fprintf(stderr, "error: %s\n", err.c_str());
    return 1;
  }
#endif
  // Sources. Any failure names the device and the step.
  plv::live::LiveSources src;
  if (!plv::live::open_live_sources(cfg, &src, &err)) {
    std::fprintf(stderr, "error: %s\n", err.c_str());
    return 1;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
#ifdef PLV_LIVE_HAVE_ESTIMATOR
  if (!record_only) return run_estimator(cfg, calib, src, rt, pin, jitter);
#else
  (void)rt;
  (void)pin;
  (void)jitter;
#endif
  return plv::live::run_record_only(cfg, *src.imu, *src.camera, g_stop);
}
