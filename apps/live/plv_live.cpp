// plv_live: the whole system on the live sensors -- a V4L2 camera and an IMU over CAN or SPI (ADIS16448)
// -- configured by a YAML file with Kalibr/EuRoC calibration files (docs/drivers.md, "plv_live").
//
//   plv_live CONFIG.yaml [--record DIR] [--record-only] [--duration S] [--out DIR] [--variant V]
//            [--init auto|static|dynamic] [--rate-hz R] [--rt] [--pin] [--no-jitter]
//
// Default: platform::Pipeline with the VIO engine (core/vio, wired in live_vio.hpp), --init auto (static
// at rest, dynamic while moving), pose stream and per-frame trajectory (TUM) and plv_latency's latency report in
// --out; --record DIR also writes an ASL folder of what the estimator processed, which plv_replay
// replays to the same trajectory. --record-only: the sensors to the ASL folder without the estimator
// (record_only.hpp; the only mode of the record-only QEMU guest build and of builds without the VIO engine).
// Ctrl-C / SIGTERM stop cleanly with the summary (frames, drops, overflows per source).
#include <CLI/CLI.hpp>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include "live_config.hpp"
#include "live_sources.hpp"
#include "plv/cli/cli.hpp"
#include "record_only.hpp"
#ifdef PLV_LIVE_HAVE_ESTIMATOR
#include "live_vio.hpp"
#include "plv/app/rt_policy.hpp"
#include "plv/vio/variant.hpp"
#endif

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int /*sig*/) { g_stop.store(true); }

#ifdef PLV_LIVE_HAVE_ESTIMATOR
int run_estimator(const plv::live::LiveConfig& cfg, const plv::vio::Calibration& calib, plv::live::LiveSources& src,
                  bool rt, bool pin, bool jitter, plv::vio::InitMethod init) {
  std::string err;
  if (!plv::live::check_image_size(calib.cam, src.camera->width(), src.camera->height(), &err)) {
    std::fprintf(stderr, "error: %s\n", err.c_str());
    return 1;
  }
  plv::live::LiveOptions opt;
  opt.variant = cfg.variant;
  opt.init = init;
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
  if (rt) plv::app::apply_process_rt_setup(stdout);  // process-wide first, so everything touched later is locked
  auto sys = plv::live::LiveSystem::create(calib, *src.imu, *src.camera, opt, &err);
  if (!sys) {
    std::fprintf(stderr, "error: %s\n", err.c_str());
    return 1;
  }
  std::printf("plv_live: %s, variant %s, %s initialization%s\n", opt.label.c_str(), opt.variant.c_str(),
              plv::vio::to_string(init),
              init == plv::vio::InitMethod::kStatic    ? ": keep the robot at rest until the estimate starts"
              : init == plv::vio::InitMethod::kDynamic ? ": move the robot (translation and acceleration) to start"
                                                       : ": at rest or moving (docs/init.md)");
  std::fflush(stdout);
  sys->run(g_stop);
  if (!sys->finish(stdout, &err)) {
    std::fprintf(stderr, "error: %s\n", err.c_str());
    return 1;
  }
  if (!sys->run_ok()) {
    std::fprintf(stderr, "plv_live: run not ok (summary.json \"ok\": false; see the health findings above)\n");
    return 1;
  }
  return 0;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  std::string config_path, record, out, variant, init = "auto";
  double duration_s = 0, rate_hz = 0;
  bool record_only = false, rt = false, pin = false, no_jitter = false;
  CLI::App app{
      "plv_live: the whole system on the live sensors, a V4L2 camera and an IMU over CAN or SPI (ADIS16448), "
      "configured by a YAML file (docs/drivers.md, \"plv_live\"). The options override the YAML's values.",
      "plv_live"};
  plv::cli::setup(app);
  app.add_option("config", config_path, "the YAML configuration (apps/live/config/live_example.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--record", record,
                 "also write an ASL folder of what the estimator processed to DIR (DIR/mav0 must not exist; "
                 "default: the YAML's record.path, none if empty)");
  app.add_flag("--record-only", record_only, "record the sensors to the ASL folder without the estimator");
  app.add_option("--duration", duration_s, "run for S seconds, then stop (default: the YAML's run.duration_s)")
      ->transform(plv::cli::positive())
      ->default_str("");
  app.add_option("--out", out, "output folder (default: the YAML's run.out)");
  CLI::Option* variant_opt = app.add_option("--variant", variant, "filter variant (default: the YAML's run.variant)");
#ifdef PLV_LIVE_HAVE_ESTIMATOR
  variant_opt->check(CLI::IsMember(plv::vio::variant_names()));
#else
  (void)variant_opt;
#endif
  app.add_option("--init", init,
                 "initialization (docs/init.md): auto = static when at rest, dynamic while moving; static; dynamic")
      ->check(CLI::IsMember({"auto", "static", "dynamic"}))
      ->capture_default_str();
  app.add_option("--rate-hz", rate_hz, "estimator loop rate [Hz] (>= 1; default: the YAML's run.rate_hz)")
      ->transform(plv::cli::real(1.0, std::numeric_limits<double>::infinity()))
      ->default_str("");
  app.add_flag("--rt", rt, "SCHED_FIFO priorities, mlockall and a heap prefault as plv_latency --rt");
  app.add_flag("--pin", pin, "CPU pinning as plv_latency --pin");
  app.add_flag("--no-jitter", no_jitter, "no concurrent timer-jitter measurement (default: measured, 1 ms)");
  if (const auto rc = plv::cli::parse(app, argc, argv)) return *rc;
  const bool jitter = !no_jitter;

  std::string err;
  plv::live::LiveConfig cfg;
  if (!plv::live::load_live_config(config_path, &cfg, &err)) {
    std::fprintf(stderr, "error: %s\n", err.c_str());
    return 1;
  }
  if (app.count("--record") > 0) cfg.record_path = record;
  if (app.count("--duration") > 0) cfg.duration_s = duration_s;
  if (app.count("--out") > 0) cfg.out_dir = out;
  if (app.count("--variant") > 0) cfg.variant = variant;
  if (app.count("--rate-hz") > 0) cfg.rate_hz = rate_hz;
  if (!(cfg.duration_s > 0) || !(cfg.rate_hz >= 1)) {
    std::fprintf(stderr, "error: the duration must be > 0 s and the rate >= 1 Hz (%s)\n", config_path.c_str());
    return 2;
  }
#ifndef PLV_LIVE_HAVE_ESTIMATOR
  if (!record_only) {
    std::fprintf(stderr,
                 "error: this plv_live is built without the estimator (no VIO engine in this build); "
                 "use --record-only\n");
    return 2;
  }
#endif

#ifdef PLV_LIVE_HAVE_ESTIMATOR
  // The estimator's calibration before any device is opened.
  plv::vio::Calibration calib;
  if (!record_only && !plv::vio::known_variant(cfg.variant)) {
    std::fprintf(stderr, "error: unknown variant '%s' (known: %s)\n", cfg.variant.c_str(),
                 plv::vio::known_variant_names());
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
  if (!src.camera->controls_applied().empty()) {
    std::printf("plv_live: camera controls set: %s\n", src.camera->controls_applied().c_str());
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
#ifdef PLV_LIVE_HAVE_ESTIMATOR
  if (!record_only) {
    const plv::vio::InitMethod im = init == "static"    ? plv::vio::InitMethod::kStatic
                                    : init == "dynamic" ? plv::vio::InitMethod::kDynamic
                                                        : plv::vio::InitMethod::kAuto;
    return run_estimator(cfg, calib, src, rt, pin, jitter, im);
  }
#else
  (void)rt;
  (void)pin;
  (void)init;
  (void)jitter;
#endif
  return plv::live::run_record_only(cfg, *src.imu, *src.camera, g_stop);
}
