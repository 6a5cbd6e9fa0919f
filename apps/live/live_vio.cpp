#include "live_vio.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <thread>

#include "asl_recorder.hpp"
#include "plv/app/calibration_loader.hpp"
#include "plv/app/euroc_vio.hpp"
#include "plv/app/health_output.hpp"
#include "plv/app/init_report.hpp"
#include "plv/app/latency_report.hpp"
#include "plv/app/rt_policy.hpp"
#include "plv/eval/tum_io.hpp"
#include "plv/frontend/camera_yaml.hpp"
#include "plv/frontend/estimator_adapter.hpp"
#include "plv/health/coverage.hpp"
#include "plv/health/imu_monitor.hpp"
#include "plv/health/report.hpp"
#include "plv/health/stamp_monitor.hpp"
#include "plv/platform/buffer_pool.hpp"
#include "plv/platform/jitter.hpp"
#include "plv/platform/spsc_ring.hpp"
#include "plv/vio/variant.hpp"
#include "png_writer.hpp"

namespace plv::live {

namespace {

using plv::frontend::FramePacket;
using plv::platform::Clock;
using plv::platform::SourceStatus;

constexpr std::size_t kRecordFrames = 32;  // 1.6 s of 20 Hz frames the recorder may lag behind (11.6 MB at 752x480)
constexpr std::size_t kRecordImu = 8192;   // ~40 s of 200 Hz IMU
constexpr TimeNs kMonitorPeriodNs = 5 * plv::kNsPerMs;

void sleep_ns(TimeNs ns) {
  const timespec ts{static_cast<time_t>(ns / plv::kNsPerS), static_cast<long>(ns % plv::kNsPerS)};
  nanosleep(&ts, nullptr);
}

/// The engine as the pipeline sees it: the VIO engine, with a copy of what it processes for the recorder.
/// Front-end thread: frontend_frame (the frame copy, producer of pool_); estimator thread: estimator_imu
/// (producer of imu_). Neither waits: a full pool or ring is a counted recording drop.
class RecordingTee final : public plv::platform::Engine<FramePacket> {
 public:
  RecordingTee(vio::VioEngine& inner, std::size_t image_bytes, bool enabled)
      : inner_(inner),
        enabled_(enabled),
        pool_(std::make_unique<plv::platform::ImagePool<kRecordFrames>>(enabled ? image_bytes : 1)),
        imu_(std::make_unique<plv::platform::SpscRing<plv::platform::ImuSample, kRecordImu>>()) {}

  void frontend_imu(const plv::platform::ImuSample& s) override { inner_.frontend_imu(s); }
  void frontend_frame(const plv::platform::ImageMeta& meta, const std::uint8_t* pixels, FramePacket* out) override {
    if (enabled_) capture(meta, pixels);
    inner_.frontend_frame(meta, pixels, out);
  }
  void estimator_imu(const plv::platform::ImuSample& s) override {
    if (enabled_ && !imu_->try_push(s)) imu_drops_.fetch_add(1, std::memory_order_relaxed);
    inner_.estimator_imu(s);
  }
  void estimator_frame(const FramePacket& p) override { inner_.estimator_frame(p); }
  bool predict(const plv::platform::ImuSample* newer, std::size_t n, plv::platform::PoseStamped* out) override {
    return inner_.predict(newer, n, out);
  }

  plv::platform::ImagePool<kRecordFrames>& pool() { return *pool_; }
  plv::platform::SpscRing<plv::platform::ImuSample, kRecordImu>& imu() { return *imu_; }
  std::uint64_t frame_drops() const { return frame_drops_.load(std::memory_order_relaxed); }
  std::uint64_t imu_drops() const { return imu_drops_.load(std::memory_order_relaxed); }

 private:
  void capture(const plv::platform::ImageMeta& meta, const std::uint8_t* pixels) {
    const std::size_t bytes = static_cast<std::size_t>(meta.width) * meta.height;
    const std::int32_t idx = pool_->acquire();
    if (idx < 0 || bytes > pool_->buffer_bytes()) {
      if (idx >= 0) pool_->release(idx);
      frame_drops_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    std::uint8_t* dst = pool_->data(idx);
    for (std::uint32_t r = 0; r < meta.height; ++r) {
      std::memcpy(dst + static_cast<std::size_t>(r) * meta.width, pixels + static_cast<std::size_t>(r) * meta.stride,
                  meta.width);
    }
    plv::platform::FrameInfo info;
    info.index = idx;
    info.width = meta.width;
    info.height = meta.height;
    info.stride = meta.width;
    info.bytes = static_cast<std::uint32_t>(bytes);
    info.sequence = meta.sequence;
    info.t_ns = meta.t_ns;
    pool_->publish(info);
  }

  vio::VioEngine& inner_;
  bool enabled_;
  std::unique_ptr<plv::platform::ImagePool<kRecordFrames>> pool_;
  std::unique_ptr<plv::platform::SpscRing<plv::platform::ImuSample, kRecordImu>> imu_;
  std::atomic<std::uint64_t> frame_drops_{0}, imu_drops_{0};
};

/// How a source's stream ended, visible to the monitoring thread: 0 running, 1 kEnd, 2 kError.
class EndWatch {
 public:
  void note(SourceStatus st) {
    if (st == SourceStatus::kEnd || st == SourceStatus::kError) {
      int expected = 0;
      state_.compare_exchange_strong(expected, st == SourceStatus::kEnd ? 1 : 2);
    }
  }
  int state() const { return state_.load(); }

 private:
  std::atomic<int> state_{0};
};

/// The sources as the pipeline reads them, with their end noted for the monitor (a failed sensor stops
/// the run; a sensor that ended lets the other drain for a moment, then stops it).
class WatchedImu final : public plv::platform::ImuSource {
 public:
  /// rate_hz: the IMU calibration's declared rate (the live rate check compares the stamps with it).
  WatchedImu(plv::platform::ImuSource& inner, double rate_hz)
      : monitor(imu_check_config(rate_hz), reg.get(), "live imu"), inner_(inner) {}
  SourceStatus read(plv::platform::ImuSample* out, TimeNs timeout_ns) override {
    const SourceStatus st = inner_.read(out, timeout_ns);
    watch.note(st);
    if (st == SourceStatus::kOk) {
      // The live stream checks (docs/health.md), on the IMU thread: fixed-size, allocation-free.
      monitor.feed(plv::frontend::to_estimator(*out), samples_++);
      if (samples_ == 1) first.store(out->t_ns, std::memory_order_release);
      newest.store(out->t_ns, std::memory_order_release);
    }
    return st;
  }
  plv::platform::SourceStats stats() const override { return inner_.stats(); }
  const char* last_error() const override { return inner_.last_error(); }
  EndWatch watch;
  std::unique_ptr<health::Registry> reg = std::make_unique<health::Registry>();  ///< the IMU thread's
  health::ImuMonitor monitor;
  std::atomic<TimeNs> first{INT64_MIN};   ///< the first sample's stamp, for the camera thread's coverage
  std::atomic<TimeNs> newest{INT64_MIN};  ///< the newest sample's stamp, for the camera thread's coverage

 private:
  static health::ImuCheckConfig imu_check_config(double rate_hz) {
    health::ImuCheckConfig c;
    c.stamps.rate_hz = rate_hz;
    return c;
  }
  plv::platform::ImuSource& inner_;
  long samples_ = 0;
};

class WatchedCamera final : public plv::platform::CameraSource {
 public:
  WatchedCamera(plv::platform::CameraSource& inner, const WatchedImu& imu) : inner_(inner), imu_(imu) {}
  std::size_t max_image_bytes() const override { return inner_.max_image_bytes(); }
  SourceStatus read(plv::platform::ImageBuffer dst, plv::platform::ImageMeta* meta, TimeNs timeout_ns) override {
    const SourceStatus st = inner_.read(dst, meta, timeout_ns);
    watch.note(st);
    if (st == SourceStatus::kOk) {
      // Live stamp and coverage checks on the camera thread. A frame is judged for coverage when the
      // next one arrives (one frame period later, far more than the threads' delivery skew), so a frame
      // released together with its IMU samples is not taken for one the IMU never reached.
      stamps.feed(meta->t_ns, frames_++);
      if (pending_) judge(pending_t_);
      pending_t_ = meta->t_ns;
      pending_ = true;
    }
    return st;
  }
  /// After the pipeline stopped: the last frame, then the monitors' end-of-stream rules.
  void finish() {
    if (pending_) judge(pending_t_);
    pending_ = false;
    stamps.finish();
    coverage.finish();
  }
  plv::platform::SourceStats stats() const override { return inner_.stats(); }
  const char* last_error() const override { return inner_.last_error(); }
  EndWatch watch;
  std::unique_ptr<health::Registry> reg = std::make_unique<health::Registry>();  ///< the camera thread's
  health::StampMonitor stamps{health::camera_stamp_config(0.0), health::camera_stamp_codes(), reg.get(), "live camera"};
  health::CoverageMonitor coverage{health::CoverageMonitor::Mode::kLive, health::CoverageConfig{}, reg.get(),
                                   "live imu", "live camera"};

 private:
  plv::platform::CameraSource& inner_;
  /// Coverage of frame t against the IMU thread's first and newest stamps. An IMU that ended (kEnd,
  /// which the run reports and stops on) is not another clock: frames after its last sample are left out.
  void judge(TimeNs t) {
    const TimeNs first = imu_.first.load(std::memory_order_acquire);
    const TimeNs newest = imu_.newest.load(std::memory_order_acquire);
    if (first != INT64_MIN) {
      coverage.on_imu(first);
      coverage.on_imu(newest);
    }
    if (imu_.watch.state() != 0 && first != INT64_MIN && t > newest) return;
    coverage.on_frame(t);
  }

  const WatchedImu& imu_;
  long frames_ = 0;
  bool pending_ = false;  ///< a frame read but not yet judged for coverage
  TimeNs pending_t_ = 0;
};

void print_source(std::FILE* out, const char* name, const plv::platform::SourceStats& s, const char* last) {
  std::fprintf(out, "  %-7s %llu delivered, %llu dropped, %llu errors; last message: %s\n", name,
               static_cast<unsigned long long>(s.delivered), static_cast<unsigned long long>(s.dropped),
               static_cast<unsigned long long>(s.errors), last[0] != '\0' ? last : "-");
}

}  // namespace

bool load_live_calibration(const std::string& cam_yaml, const std::string& imu_yaml, vio::Calibration* calib,
                           std::string* error) {
  if (cam_yaml.empty() || imu_yaml.empty()) {
    *error =
        "the estimator needs camera.calibration and imu.calibration (Kalibr/EuRoC sensor.yaml files) in the "
        "configuration; --record-only records without them";
    return false;
  }
  // The one loader and checks of every program (plv/app/calibration_loader.hpp): the same refusals, the
  // IMU's T_BS included, as plv_replay and plv_latency.
  auto reg = std::make_unique<health::Registry>();
  vio::Calibration c;
  if (!replay::load_calibration(cam_yaml, imu_yaml, &c, *reg, error)) {
    if (reg->size() > 0) *error = health::format_console(*reg) + *error;
    return false;
  }
  const std::string warnings = health::format_console(*reg);
  if (!warnings.empty()) std::fprintf(stderr, "plv_live: calibration checks:\n%s", warnings.c_str());
  *calib = c;
  return true;
}

bool check_image_size(const plv::CameraModel& cam, std::uint32_t width, std::uint32_t height, std::string* error) {
  if (static_cast<std::uint32_t>(cam.width) == width && static_cast<std::uint32_t>(cam.height) == height) return true;
  *error = "the camera calibration is for " + std::to_string(cam.width) + "x" + std::to_string(cam.height) +
           " but the camera delivers " + std::to_string(width) + "x" + std::to_string(height);
  return false;
}

struct LiveSystem::Impl {
  LiveOptions opt;
  const vio::Calibration calib;
  plv::platform::ImuSource& imu;
  plv::platform::CameraSource& camera;
  std::unique_ptr<vio::VioEngine> engine;
  std::unique_ptr<RecordingTee> tee;
  WatchedImu watched_imu;
  WatchedCamera watched_camera;
  /// The live stream checks' findings (IMU and camera threads merged after the run).
  std::unique_ptr<health::Registry> findings = std::make_unique<health::Registry>();
  std::unique_ptr<plv::platform::Pipeline<FramePacket>> pipeline;
  std::unique_ptr<AslRecorder> recorder;
  RecordCounters rec;
  std::FILE* poses = nullptr;
  std::FILE* poses_health = nullptr;  ///< poses_health.csv: the health of every poses.tum line
  std::uint64_t poses_streamed = 0;
  std::uint64_t poses_by_state[3] = {0, 0, 0};  ///< streamed poses by HealthState (ok, degraded, lost)
  std::unique_ptr<plv::platform::JitterResult> jitter = std::make_unique<plv::platform::JitterResult>();
  std::int64_t jitter_interval_ns = plv::kNsPerMs;
  plv::platform::RtConfig jitter_rt;  ///< the jitter thread's priority and CPU
  std::uint64_t jitter_overruns = 0;
  double load_before[3] = {-1, -1, -1}, load_after[3] = {-1, -1, -1};
  double run_s = 0;
  bool ran = false;
  bool run_ok = false;

  Impl(const LiveOptions& o, const vio::Calibration& c, plv::platform::ImuSource& i, plv::platform::CameraSource& cam)
      : opt(o), calib(c), imu(i), camera(cam), watched_imu(i, c.imu_rate_hz), watched_camera(cam, watched_imu) {}
  ~Impl() {
    if (poses != nullptr) std::fclose(poses);
    if (poses_health != nullptr) std::fclose(poses_health);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  /// The recorder thread: drains the tee until `done` and nothing is left.
  void record_loop(const std::atomic<bool>& done) {
    std::string err;
    for (;;) {
      const bool last_pass = done.load(std::memory_order_acquire);
      plv::platform::ImuSample s;
      while (tee->imu().try_pop(s)) {
        if (!rec.error.empty()) {
          ++rec.imu_dropped;
        } else if (recorder->add_imu(s, &err)) {
          ++rec.imu_rows;
        } else {
          rec.error = err;
          ++rec.imu_dropped;
        }
      }
      plv::platform::FrameInfo f;
      // A few frames per pass while running (the IMU ring is drained between them); all on the last.
      for (int k = 0; (last_pass || k < 4) && tee->pool().try_take(f); ++k) {
        const plv::platform::ImageMeta m{f.t_ns, f.width, f.height, f.stride, f.sequence};
        if (!rec.error.empty()) {
          ++rec.frames_dropped;
        } else if (recorder->add_image(m, tee->pool().data(f.index), &err)) {
          ++rec.images;
        } else {
          rec.error = err;
          ++rec.frames_dropped;
        }
        tee->pool().release(f.index);
      }
      if (last_pass) break;  // the pipeline has joined: nothing more is produced
      sleep_ns(2 * plv::kNsPerMs);
    }
  }

  void stream_pose() {
    plv::platform::PoseStamped p;
    if (!pipeline->latest_pose(&p) || p.t_ns <= last_pose_t_) return;
    last_pose_t_ = p.t_ns;
    plv::eval::StampedPose sp;
    sp.t_ns = p.t_ns;
    sp.p_I_in_W = Vec3(p.p_I_in_G[0], p.p_I_in_G[1], p.p_I_in_G[2]);
    sp.R_W_I = Eigen::Quaterniond(p.q_G_I_xyzw[3], p.q_G_I_xyzw[0], p.q_G_I_xyzw[1], p.q_G_I_xyzw[2])
                   .normalized()
                   .toRotationMatrix();
    std::fprintf(poses, "%s\n", plv::eval::format_tum_line(sp).c_str());
    // The pose's health, one row per poses.tum line (health.csv's columns).
    const health::PoseHealth h = pose_health(p);
    std::fprintf(poses_health, "%lld,%s,%s\n", static_cast<long long>(p.t_ns), health::to_string(h.state),
                 plv::app::reasons_text(h).c_str());
    ++poses_streamed;
    ++poses_by_state[static_cast<int>(h.state)];
    last_pose_ = p;
  }

  /// PoseStamped's health codes (plv::vio's engine writes a HealthState and HealthReasons) as a PoseHealth;
  /// a code out of range is shown as lost (never as ok).
  static health::PoseHealth pose_health(const plv::platform::PoseStamped& p) {
    health::PoseHealth h;
    h.t_ns = p.t_ns;
    h.state = p.health <= static_cast<std::uint8_t>(health::HealthState::kLost)
                  ? static_cast<health::HealthState>(p.health)
                  : health::HealthState::kLost;
    h.reason = p.health_reason < static_cast<std::uint8_t>(health::HealthReason::kCount)
                   ? static_cast<health::HealthReason>(p.health_reason)
                   : health::HealthReason::kCount;
    h.reasons = p.health_reasons;
    return h;
  }

  void print_status(double t_s) const {
    if (opt.status == nullptr) return;
    if (last_pose_t_ == 0) {
      std::fprintf(opt.status, "t=%6.1f s  no estimate yet (static initialization: keep the robot at rest)\n", t_s);
    } else {
      const health::PoseHealth h = pose_health(last_pose_);
      const std::string why = plv::app::reasons_text(h);
      std::fprintf(opt.status, "t=%6.1f s  %llu frames updated  p_I_in_G = (%.3f, %.3f, %.3f) m  health %s%s%s%s", t_s,
                   static_cast<unsigned long long>(last_pose_.frames), last_pose_.p_I_in_G[0], last_pose_.p_I_in_G[1],
                   last_pose_.p_I_in_G[2], health::to_string(h.state), why.empty() ? "" : " (", why.c_str(),
                   why.empty() ? "" : ")");
      if (recorder) {
        std::fprintf(opt.status, "  record drops %llu frames %llu IMU",
                     static_cast<unsigned long long>(tee->frame_drops()),
                     static_cast<unsigned long long>(tee->imu_drops()));
      }
      std::fprintf(opt.status, "\n");
    }
    std::fflush(opt.status);
  }

  TimeNs last_pose_t_ = 0;
  plv::platform::PoseStamped last_pose_;
};

LiveSystem::LiveSystem(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

LiveSystem::~LiveSystem() = default;

std::unique_ptr<LiveSystem> LiveSystem::create(const vio::Calibration& calib, platform::ImuSource& imu,
                                               platform::CameraSource& camera, const LiveOptions& opt,
                                               std::string* error) {
  if (!vio::known_variant(opt.variant)) {
    *error = "unknown variant '" + opt.variant + "' (known: " + vio::known_variant_names() + ")";
    return nullptr;
  }
  if (opt.out_dir.empty()) {
    *error = "no output folder (run.out / --out)";
    return nullptr;
  }
  std::error_code ec;
  std::filesystem::create_directories(opt.out_dir, ec);
  if (ec) {
    *error = "cannot create " + opt.out_dir + ": " + ec.message();
    return nullptr;
  }
  auto impl = std::make_unique<Impl>(opt, calib, imu, camera);
  const std::string poses_path = opt.out_dir + "/poses.tum";
  impl->poses = std::fopen(poses_path.c_str(), "w");
  if (impl->poses == nullptr) {
    *error = "cannot write " + poses_path + ": " + std::strerror(errno);
    return nullptr;
  }
  std::fprintf(impl->poses, "# timestamp tx ty tz qx qy qz qw (published pose stream, sampled every 5 ms)\n");
  const std::string poses_health_path = opt.out_dir + "/poses_health.csv";
  impl->poses_health = std::fopen(poses_health_path.c_str(), "w");
  if (impl->poses_health == nullptr) {
    *error = "cannot write " + poses_health_path + ": " + std::strerror(errno);
    return nullptr;
  }
  std::fprintf(impl->poses_health, "t_ns,state,reason\n");
  if (!opt.record_path.empty()) {
    impl->recorder = AslRecorder::create(opt.record_path, write_grey_png, opt.cam_yaml, opt.imu_yaml, error);
    if (!impl->recorder) return nullptr;
  }
  vio::EngineOptions eo;
  eo.variant = opt.variant;
  eo.init = opt.init;
  eo.max_frames = opt.max_frames;
  eo.ground_truth = opt.ground_truth;
  impl->engine = vio::make_vio_engine(calib, eo);
  if (!impl->engine) {
    *error = "a ground-truth start (init gt) needs LiveOptions::ground_truth";
    return nullptr;
  }
  impl->tee = std::make_unique<RecordingTee>(*impl->engine, camera.max_image_bytes(), impl->recorder != nullptr);
  plv::platform::PipelineConfig cfg;
  cfg.backpressure = false;  // live: a full ring or pool drops the newest data, counted
  cfg.fixed_rate = true;
  cfg.rate_hz = opt.rate_hz;
  cfg.stamp_to_mono_ns = opt.stamp_to_mono_ns;
  cfg.max_frames = opt.max_frames;
  plv::app::apply_thread_policy(opt.rt, opt.pin, &cfg, &impl->jitter_rt);
  impl->pipeline =
      std::make_unique<plv::platform::Pipeline<FramePacket>>(cfg, impl->watched_imu, impl->watched_camera, *impl->tee);
  return std::unique_ptr<LiveSystem>(new LiveSystem(std::move(impl)));
}

void LiveSystem::run(const std::atomic<bool>& stop) {
  Impl& m = *impl_;
  if (m.ran) return;
  m.ran = true;
  plv::latency::load_average(m.load_before);
  std::atomic<bool> pipeline_done{false}, record_done{false}, jitter_stop{false};
  std::thread recorder;
  if (m.recorder) recorder = std::thread([&] { m.record_loop(record_done); });
  // Timer jitter in chunks of 0.5 s, so it ends with the run.
  std::thread jitter;
  if (m.opt.measure_jitter) {
    jitter = std::thread([&] {
      auto part = std::make_unique<plv::platform::JitterResult>();
      plv::platform::JitterConfig jc;
      jc.interval_ns = m.jitter_interval_ns;
      jc.loops = 500;
      jc.rt = m.jitter_rt;
      while (!jitter_stop.load()) {
        plv::platform::measure_jitter(jc, *part);
        m.jitter->wake_latency.merge(part->wake_latency);
        m.jitter_overruns += part->loop.overruns;
      }
    });
  }
  const TimeNs start = Clock::now();
  const TimeNs end = m.opt.duration_s > 0 ? start + static_cast<TimeNs>(m.opt.duration_s * 1e9) : 0;
  std::thread runner([&] {
    m.pipeline->run();
    pipeline_done.store(true, std::memory_order_release);
  });
  TimeNs next_status = start + plv::kNsPerS;
  TimeNs first_end = 0;  // when one source ended while the other runs
  const double grace_ns = m.opt.end_grace_s * 1e9;
  bool stop_sent = false;
  while (!pipeline_done.load(std::memory_order_acquire)) {
    const TimeNs now = Clock::now();
    const int imu_end = m.watched_imu.watch.state(), cam_end = m.watched_camera.watch.state();
    // Both ended: the pipeline drains and returns by itself. One ended: the other gets kEndGraceNs.
    const bool only_one = (imu_end != 0) != (cam_end != 0);
    if (only_one && first_end == 0) first_end = now;
    const bool failed = imu_end == 2 || cam_end == 2;
    const bool one_ended = only_one && m.opt.end_grace_s > 0 && static_cast<double>(now - first_end) >= grace_ns;
    if (!stop_sent && (stop.load() || (end != 0 && now >= end) || failed || one_ended)) {
      if ((failed || one_ended) && m.opt.status != nullptr) {
        const char* why = imu_end == 2   ? "the IMU failed"
                          : cam_end == 2 ? "the camera failed"
                          : imu_end != 0 ? "the IMU ended"
                                         : "the camera ended";
        std::fprintf(m.opt.status, "plv_live: stopping: %s\n", why);
      }
      m.pipeline->request_stop();
      stop_sent = true;
    }
    m.stream_pose();
    if (now >= next_status) {
      next_status += plv::kNsPerS;
      m.print_status(static_cast<double>(now - start) / 1e9);
    }
    sleep_ns(kMonitorPeriodNs);
  }
  runner.join();
  m.stream_pose();
  m.run_s = static_cast<double>(Clock::now() - start) / 1e9;
  record_done.store(true, std::memory_order_release);
  if (recorder.joinable()) recorder.join();
  jitter_stop.store(true);
  if (jitter.joinable()) jitter.join();
  plv::latency::load_average(m.load_after);
  m.rec.imu_dropped += m.tee->imu_drops();
  m.rec.frames_dropped += m.tee->frame_drops();
  // The threads are joined: finish the live monitors and merge their registries into the run's.
  m.watched_imu.monitor.finish();
  m.watched_camera.finish();
  m.findings->merge(*m.watched_imu.reg);
  m.findings->merge(*m.watched_camera.reg);
}

const health::Registry& LiveSystem::findings() const { return *impl_->findings; }

bool LiveSystem::finish(std::FILE* out, std::string* error) {
  Impl& m = *impl_;
  bool ok = true;
  auto fail = [&](const std::string& e) {
    if (ok && error != nullptr) *error = e;
    ok = false;
  };
  if (m.poses != nullptr) {
    if (std::fclose(m.poses) != 0) fail("cannot write " + m.opt.out_dir + "/poses.tum");
    m.poses = nullptr;
  }
  if (m.poses_health != nullptr) {
    if (std::fclose(m.poses_health) != 0) fail("cannot write " + m.opt.out_dir + "/poses_health.csv");
    m.poses_health = nullptr;
  }
  std::string err;
  if (m.recorder && !m.recorder->finish(&err)) fail(err);
  if (!m.rec.error.empty()) fail("recording: " + m.rec.error);
  const std::string findings = health::format_console(*m.findings);
  if (!findings.empty()) std::fprintf(stderr, "plv_live: live stream checks:\n%s", findings.c_str());
  if (m.findings->has_refusal()) fail("the live stream checks refused the run (refusals above)");

  plv::latency::LatencyRun run;
  run.program = "plv_live";
  run.dataset = m.opt.label;
  run.variant = m.opt.variant;
  run.init = vio::to_string(m.opt.init);
  run.init_summary = plv::replay::summarize_init(m.engine->counters());
  run.paced = true;
  run.rt = m.opt.rt;
  run.rate_hz = m.opt.rate_hz;
  run.live_camera = !m.opt.camera_decodes_png;  // live: the camera stage is the driver's conversion
  std::copy(m.load_before, m.load_before + 3, run.load_before);
  std::copy(m.load_after, m.load_after + 3, run.load_after);
  run.stats = &m.pipeline->stats();
  run.hist = &m.pipeline->histograms();
  run.frames.assign(m.pipeline->timings(), m.pipeline->timings() + m.pipeline->num_timings());
  run.jitter = &m.jitter->wake_latency;
  run.jitter_overruns = m.jitter_overruns;
  run.jitter_interval_ns = m.jitter_interval_ns;
  run.allocations_note = "not counted in plv_live (plv_latency counts them)";
  run.frames_total = m.pipeline->stats().frames_read;
  const vio::EngineCounters ec = m.engine->counters();
  m.engine->merge_findings(m.findings.get());
  const plv::health::HealthSummary health = m.engine->health_summary();
  const bool sources_ok =
      m.pipeline->stats().imu_end != SourceStatus::kError && m.pipeline->stats().camera_end != SourceStatus::kError;
  run.findings = m.findings.get();
  run.health = &health;
  run.other_ok = sources_ok && (ec.filter_started || ec.frames_static_hold > 0);
  m.run_ok = plv::app::run_verdict(*m.findings, health, run.other_ok);
  plv::latency::print_table(out, run);
  plv::app::print_health(out, *m.findings, health);

  const std::string& dir = m.opt.out_dir;
  if (!plv::eval::write_tum(dir + "/trajectory.tum", m.engine->trajectory(), &err)) fail(err);
  if (!plv::app::write_health_csv(dir + "/health.csv", m.engine->pose_health(), &err)) fail(err);
  if (!plv::latency::write_latency_csv(dir + "/latency.csv", run, &err)) fail(err);
  if (!plv::latency::write_summary_json(dir + "/summary.json", run, &err)) fail(err);
  if (!plv::latency::write_latency_png(dir + "/latency.png", run, &err)) {
    std::fprintf(out, "  latency.png not written: %s\n", err.c_str());
  }

  const plv::platform::PipelineStats& st = m.pipeline->stats();
  const vio::EngineCounters c = m.engine->counters();
  std::fprintf(out, "plv_live summary (%.1f s):\n", m.run_s);
  print_source(out, "imu", m.imu.stats(), m.imu.last_error());
  print_source(out, "camera", m.camera.stats(), m.camera.last_error());
  std::fprintf(
      out,
      "  pipeline: %llu IMU samples, %llu frames read, %llu updated; drops: %llu frames (no pool buffer), "
      "%llu packets (estimator behind); overflows: %llu IMU rings, %llu IMU queues; loop overruns %llu\n",
      static_cast<unsigned long long>(st.imu_samples), static_cast<unsigned long long>(st.frames_read),
      static_cast<unsigned long long>(st.frames_updated), static_cast<unsigned long long>(st.frames_dropped_pool),
      static_cast<unsigned long long>(st.packets_dropped), static_cast<unsigned long long>(st.imu_ring_overflows),
      static_cast<unsigned long long>(st.imu_queue_overflows), static_cast<unsigned long long>(st.loop.overruns));
  if (c.filter_started) {
    std::fprintf(out,
                 "  estimator: filter started at t=%lld ns; %zu frame estimates, %llu held at standstill, %llu "
                 "updates\n",
                 static_cast<long long>(c.t_init_ns), m.engine->trajectory().size(),
                 static_cast<unsigned long long>(c.frames_static_hold),
                 static_cast<unsigned long long>(c.filter.updates));
  } else if (c.frames_static_hold > 0) {
    std::fprintf(out,
                 "  estimator: at rest, %llu frames held at the standstill estimate; the filter starts when the "
                 "robot moves\n",
                 static_cast<unsigned long long>(c.frames_static_hold));
  } else {
    std::fprintf(out, "  estimator: no estimate: static initialization did not succeed (%s)\n",
                 c.init_reason.empty() ? "no frame processed" : c.init_reason.c_str());
  }
  if (c.poses_not_recorded > 0) {
    std::fprintf(out, "  %llu frame estimates beyond the %zu preallocated records are only in poses.tum\n",
                 static_cast<unsigned long long>(c.poses_not_recorded), m.opt.max_frames);
  }
  std::fprintf(
      out, "  pose stream: %llu poses in %s/poses.tum, health in poses_health.csv: %llu ok, %llu degraded, %llu lost\n",
      static_cast<unsigned long long>(m.poses_streamed), dir.c_str(),
      static_cast<unsigned long long>(m.poses_by_state[0]), static_cast<unsigned long long>(m.poses_by_state[1]),
      static_cast<unsigned long long>(m.poses_by_state[2]));
  if (m.recorder) {
    std::fprintf(out, "  recorded %s: %llu IMU rows, %llu images; not recorded %llu IMU samples, %llu frames%s\n",
                 m.opt.record_path.c_str(), static_cast<unsigned long long>(m.rec.imu_rows),
                 static_cast<unsigned long long>(m.rec.images), static_cast<unsigned long long>(m.rec.imu_dropped),
                 static_cast<unsigned long long>(m.rec.frames_dropped),
                 m.rec.imu_dropped + m.rec.frames_dropped == 0 ? " (replays this run exactly)"
                                                               : " (the replay will differ from this run)");
  }
  std::fprintf(
      out, "  outputs in %s/ (poses.tum, poses_health.csv, trajectory.tum, health.csv, latency.csv, summary.json)\n",
      dir.c_str());
  if (st.imu_end == SourceStatus::kError) fail(std::string("IMU: ") + m.imu.last_error());
  if (st.camera_end == SourceStatus::kError) fail(std::string("camera: ") + m.camera.last_error());
  return ok;
}

const platform::PipelineStats& LiveSystem::stats() const { return impl_->pipeline->stats(); }
const vio::VioEngine& LiveSystem::engine() const { return *impl_->engine; }
const RecordCounters& LiveSystem::record() const { return impl_->rec; }
plv::health::Registry& LiveSystem::findings() { return *impl_->findings; }
bool LiveSystem::run_ok() const { return impl_->run_ok; }
std::uint64_t LiveSystem::poses_streamed() const { return impl_->poses_streamed; }

}  // namespace plv::live
