#include "plv/app/replay_runner.hpp"

#include <memory>

#include "plv/app/euroc_replay.hpp"
#include "plv/app/euroc_vio.hpp"
#include "plv/app/init_report.hpp"
#include "plv/platform/sequential.hpp"
#include "plv/vio/variant.hpp"

namespace plv::replay {
namespace {

using plv::drivers::euroc::EurocSequence;
using plv::platform::SourceStatus;

/// A paced replay's reads sleep in the pacer for up to this long instead of polling.
constexpr plv::TimeNs kMinReadTimeoutNs = 100'000'000;

}  // namespace

ReplayResult collect_result(const EurocSequence& seq, const plv::vio::VioEngine& engine, const LimitedCamera& camera,
                            const plv::platform::ImuSource& imu) {
  ReplayResult r;
  const plv::vio::EngineCounters c = engine.counters();
  r.est = engine.trajectory();
  r.frames_read = camera.delivered();
  r.frames_dropped = camera.stats().dropped + seq.log.missing_frames;
  r.imu_dropped = imu.stats().dropped + c.filter.imu_rejected_total();
  r.init = summarize_init(c, seq);
  r.counters = c;
  engine.merge_findings(&r.findings);
  r.health = engine.health_summary();
  r.pose_health = engine.pose_health();
  r.warnings = seq.log.messages;
  r.warnings_left_out = seq.log.left_out;
  if (camera.stats().dropped > 0) r.warnings.emplace_back(camera.last_error());
  if (c.poses_not_recorded > 0) {
    r.warnings.emplace_back(std::to_string(c.poses_not_recorded) + " poses beyond the preallocated records");
  }
  // Per-frame cost of every output pose, joined by stamp (all three records are in stamp order).
  const auto& dec = camera.times();
  const auto& fe = engine.frontend_times();
  const auto& be = engine.backend_times();
  std::size_t i = 0, j = 0, k = 0;
  r.timing.reserve(r.est.size());
  for (const plv::eval::StampedPose& p : r.est) {
    FrameTiming t;
    t.t_ns = p.t_ns;
    while (i < dec.size() && dec[i].t_ns < p.t_ns) ++i;
    while (j < fe.size() && fe[j].t_ns < p.t_ns) ++j;
    while (k < be.size() && be[k].t_ns < p.t_ns) ++k;
    if (i < dec.size() && dec[i].t_ns == p.t_ns) {
      t.decode_ms = dec[i].decode_ms;
      t.wait_ms = dec[i].wait_ms;
    }
    if (j < fe.size() && fe[j].t_ns == p.t_ns) {
      t.points_ms = fe[j].points_ms;
      t.lines_ms = fe[j].lines_ms;
      t.vps_ms = fe[j].vps_ms;
      t.frontend_ms = fe[j].total_ms;
    }
    if (k < be.size() && be[k].t_ns == p.t_ns) t.backend_ms = be[k].backend_ms;
    t.total_ms = t.decode_ms + t.frontend_ms + t.backend_ms;
    r.timing.push_back(t);
  }
  r.ok = true;
  if (!c.filter_started && c.frames_static_hold == 0) {
    r.ok = false;
    r.message = c.init == plv::vio::InitMethod::kGroundTruth
                    ? "no frame inside the ground truth to initialize from"
                    : std::string(plv::vio::to_string(c.init)) + " initialization never succeeded: " + c.init_reason;
  }
  return r;
}

bool run_ok(const ReplayResult& r) { return r.ok && plv::health::run_ok(r.findings, r.health); }

ReplayResult run_replay(const EurocSequence& seq, const ReplayOptions& opt,
                        const std::function<void(std::size_t, std::size_t, const plv::eval::Trajectory&)>& progress) {
  if (!plv::vio::known_variant(opt.variant)) {
    ReplayResult r;
    r.message = "unknown variant '" + opt.variant + "' (known: " + plv::vio::known_variant_names() + ")";
    return r;
  }
  const std::size_t total = replay_frames(seq, opt.max_frames);
  auto src = std::make_unique<EurocReplay>(seq, total, opt.realtime, kMinReadTimeoutNs);
  LimitedCamera& camera = src->camera;
  ReplayImu& imu = src->imu;
  plv::vio::EngineOptions eo = engine_options(seq, opt.variant, opt.init, total);
  eo.pose_verdict = opt.pose_verdict;
  const std::unique_ptr<plv::vio::VioEngine> engine = plv::vio::make_vio_engine(calibration_of(seq), eo);
  if (!engine) {
    ReplayResult r;
    r.message = "no VIO engine (a ground-truth start without a ground truth)";
    return r;
  }
  std::vector<std::uint8_t> image(camera.max_image_bytes());
  auto packet = std::make_unique<plv::frontend::FramePacket>();
  const plv::platform::SequentialStats st = plv::platform::run_sequential(
      imu, camera, *engine, plv::platform::ImageBuffer{image.data(), image.size()}, packet.get(),
      [&](const plv::frontend::FramePacket&, const plv::platform::PoseStamped*) {
        if (progress) progress(camera.delivered(), total, engine->trajectory());
      });
  ReplayResult r = collect_result(seq, *engine, camera, imu);
  if (st.camera_end == SourceStatus::kError) {
    r.ok = false;
    r.message = src->cam_src.last_error();
  }
  if (st.imu_queue_drops > 0) {
    r.warnings.emplace_back(std::to_string(st.imu_queue_drops) + " IMU samples lost in the replay's IMU queue");
  }
  return r;
}

}  // namespace plv::replay
