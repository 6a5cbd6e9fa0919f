// The engine's health wiring (core/vio engine_health, apps/common health_output) on the real clips:
//   the clean clips (MH_05 ground-truth start, V1_01 static start) end ok, with no finding;
//   a frozen camera (30 consecutive rows of cam0 pointing at one image, in memory) gives camera_frozen
//     warnings and degraded poses for the frozen frames, the same through the threaded pipeline;
//   a forced divergence (accel + 30 m/s^2 for 3 s, in memory) reaches lost: summary "ok" false, and
//     plv_replay on such a folder (a temp ASL folder: cam0 and the ground truth linked, imu0 rewritten)
//     exits non-zero with summary.json "ok": false, "health": {"final": "lost"};
//   a 16x16 image is refused before the front end (no cv::Exception), with a refusal finding.
// Skips when ../shared/data/euroc is absent.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/slow_build.hpp"
#include "common/temp_dir.hpp"
#include "plv/app/alloc_counting_engine.hpp"
#include "plv/app/euroc_replay.hpp"
#include "plv/app/euroc_vio.hpp"
#include "plv/app/health_output.hpp"
#include "plv/app/replay_runner.hpp"
#include "plv/health/report.hpp"
#include "plv/platform/pipeline.hpp"

namespace {

using plv::health::Code;
using plv::health::HealthReason;
using plv::health::HealthState;
using plv::health::Severity;

using plv::test::kSlowBuild;

std::string clip_dir(const char* clip) { return std::string(PLV_EUROC_DIR) + "/" + clip; }

bool load(const char* clip, plv::drivers::euroc::EurocSequence* seq) {
  if (!std::ifstream(clip_dir(clip) + "/mav0/cam0/data.csv")) return false;
  std::string err;
  EXPECT_TRUE(seq->load(clip_dir(clip), &err)) << err;
  return true;
}

int count_reason(const std::vector<plv::health::PoseHealth>& p, HealthReason r) {
  int n = 0;
  for (const auto& h : p) n += (h.reasons & plv::health::bit(r)) != 0 ? 1 : 0;
  return n;
}

/// Rows [first, first + n) of cam0 show the image of row first (a frozen camera).
void freeze(plv::drivers::euroc::EurocSequence* seq, std::size_t first, std::size_t n) {
  for (std::size_t k = first + 1; k < first + n; ++k) seq->images[k].path = seq->images[first].path;
}

/// Accelerometer + dv on every axis over [t0, t0 + dur).
void corrupt_accel(plv::drivers::euroc::EurocSequence* seq, std::int64_t t0, std::int64_t dur, double dv) {
  for (auto& r : seq->imu) {
    if (r.t_ns < t0 || r.t_ns >= t0 + dur) continue;
    for (double& a : r.accel_m_s2) a += dv;
  }
}

TEST(ReplayHealth, CleanClipsEndOkWithoutFindings) {
  if (kSlowBuild) GTEST_SKIP() << "full-clip replays skipped in unoptimised / sanitizer / emulator builds";
  struct Case {
    const char* clip;
    plv::vio::InitMethod init;
  };
  for (const Case& c : {Case{"MH_05_difficult_clip", plv::vio::InitMethod::kGroundTruth},
                        Case{"V1_01_easy_clip", plv::vio::InitMethod::kStatic}}) {
    plv::drivers::euroc::EurocSequence seq;
    if (!load(c.clip, &seq)) GTEST_SKIP() << "EuRoC clips not found at " << PLV_EUROC_DIR;
    plv::replay::ReplayOptions opt;
    opt.init = c.init;
    const plv::replay::ReplayResult r = plv::replay::run_replay(seq, opt);
    ASSERT_TRUE(r.ok) << c.clip << ": " << r.message;
    EXPECT_EQ(r.findings.size(), 0) << c.clip << "\n" << plv::health::format_console(r.findings);
    EXPECT_EQ(r.health.final_state, HealthState::kOk) << c.clip;
    EXPECT_EQ(r.health.degraded_s, 0.0) << c.clip;
    EXPECT_FALSE(r.health.ever_lost) << c.clip;
    EXPECT_TRUE(plv::replay::run_ok(r)) << c.clip;
    ASSERT_EQ(r.pose_health.size(), r.est.size()) << c.clip;
    for (std::size_t i = 0; i < r.est.size(); ++i) {
      ASSERT_EQ(r.pose_health[i].t_ns, r.est[i].t_ns) << c.clip << " pose " << i;
      ASSERT_EQ(r.pose_health[i].state, HealthState::kOk) << c.clip << " pose " << i;
    }
    EXPECT_EQ(r.counters.frames_frozen, 0u);
    EXPECT_EQ(r.counters.frames_unusable, 0u);
  }
}

constexpr std::size_t kFrozenFirst = 40, kFrozenRows = 30, kFrozenFrames = 120;

void expect_frozen_result(const plv::replay::ReplayResult& r, const char* what) {
  ASSERT_TRUE(r.ok) << what << ": " << r.message;
  // 30 identical frames: the first is a real exposure, the next one a tolerated repeat, 28 frozen.
  EXPECT_EQ(r.findings.count(Code::kCameraFrozen, Severity::kWarning), kFrozenRows - 2)
      << what << "\n"
      << plv::health::format_console(r.findings);
  EXPECT_EQ(r.counters.frames_frozen, kFrozenRows - 2) << what;
  EXPECT_EQ(count_reason(r.pose_health, HealthReason::kCameraFrozen), static_cast<int>(kFrozenRows - 2)) << what;
  for (const auto& p : r.pose_health) {
    if ((p.reasons & plv::health::bit(HealthReason::kCameraFrozen)) != 0) {
      EXPECT_NE(p.state, HealthState::kOk) << what << " t " << p.t_ns;
    }
  }
  EXPECT_GT(r.health.degraded_s, 28 * 0.04) << what;  // 28 frames at 20 Hz, at least
  EXPECT_GE(r.findings.count(Code::kHealthDegraded), 1u) << what;
  EXPECT_FALSE(r.findings.has_refusal()) << what;
}

TEST(ReplayHealth, FrozenCameraIsWarnedAndDegradesThoseFrames) {
  plv::drivers::euroc::EurocSequence seq;
  if (!load("MH_05_difficult_clip", &seq)) GTEST_SKIP() << "EuRoC clips not found at " << PLV_EUROC_DIR;
  freeze(&seq, kFrozenFirst, kFrozenRows);
  plv::replay::ReplayOptions opt;
  opt.init = plv::vio::InitMethod::kGroundTruth;
  opt.max_frames = static_cast<int>(kFrozenFrames);
  const plv::replay::ReplayResult r = plv::replay::run_replay(seq, opt);
  expect_frozen_result(r, "sequential");

  // The threaded pipeline (what plv_latency / plv_live run) gives the same health, pose by pose.
  const std::size_t total = plv::replay::replay_frames(seq, static_cast<int>(kFrozenFrames));
  auto src = std::make_unique<plv::replay::EurocReplay>(seq, total, false, 0);
  auto engine = plv::vio::make_vio_engine(plv::replay::calibration_of(seq),
                                          plv::replay::engine_options(seq, "plv-iekf", opt.init, total));
  ASSERT_NE(engine, nullptr);
  plv::replay::AllocCountingEngine counting(*engine);
  plv::platform::PipelineConfig cfg;
  cfg.backpressure = true;
  cfg.fixed_rate = false;
  auto pipeline =
      std::make_unique<plv::platform::Pipeline<plv::frontend::FramePacket>>(cfg, src->imu, src->camera, counting);
  pipeline->run();
  const plv::replay::ReplayResult t = plv::replay::collect_result(seq, *engine, src->camera, src->imu);
  expect_frozen_result(t, "threaded");
  ASSERT_EQ(t.pose_health.size(), r.pose_health.size());
  for (std::size_t i = 0; i < r.pose_health.size(); ++i) {
    EXPECT_EQ(t.pose_health[i].t_ns, r.pose_health[i].t_ns) << i;
    EXPECT_EQ(t.pose_health[i].state, r.pose_health[i].state) << i;
    EXPECT_EQ(t.pose_health[i].reasons, r.pose_health[i].reasons) << i;
  }
  EXPECT_EQ(counting.allocations(), 0) << "the estimator thread allocated after start-up";
}

TEST(ReplayHealth, ForcedDivergenceIsLost) {
  plv::drivers::euroc::EurocSequence seq;
  if (!load("MH_05_difficult_clip", &seq)) GTEST_SKIP() << "EuRoC clips not found at " << PLV_EUROC_DIR;
  const std::int64_t t0 = seq.images[20].t_ns;
  corrupt_accel(&seq, t0, 3'000'000'000, 30.0);
  plv::replay::ReplayOptions opt;
  opt.init = plv::vio::InitMethod::kGroundTruth;
  opt.max_frames = 120;
  const plv::replay::ReplayResult r = plv::replay::run_replay(seq, opt);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.health.final_state, HealthState::kLost) << plv::health::format_console(r.findings);
  EXPECT_TRUE(r.health.ever_lost);
  EXPECT_GE(r.health.first_lost_t_ns, t0);
  EXPECT_LT(r.health.first_lost_t_ns, t0 + 3'000'000'000);
  EXPECT_GE(r.findings.count(Code::kHealthLost), 1u);
  EXPECT_FALSE(plv::replay::run_ok(r));
  ASSERT_FALSE(r.pose_health.empty());
  EXPECT_EQ(r.pose_health.back().state, HealthState::kLost);
  EXPECT_EQ(r.pose_health.front().state, HealthState::kOk);
}

/// The folder dir/mav0: cam0, body.yaml and the ground truth linked to the clip's, imu0/data.csv written
/// with the accelerometer + dv over [t0, t0 + dur).
void write_corrupted_folder(const std::string& clip, const std::string& dir, std::int64_t t0, std::int64_t dur,
                            double dv) {
  namespace fs = std::filesystem;
  const fs::path src = fs::path(clip) / "mav0", dst = fs::path(dir) / "mav0";
  fs::create_directories(dst / "imu0");
  for (const char* e : {"cam0", "state_groundtruth_estimate0", "body.yaml"}) {
    if (fs::exists(src / e)) fs::create_symlink(src / e, dst / e);
  }
  fs::create_symlink(src / "imu0" / "sensor.yaml", dst / "imu0" / "sensor.yaml");
  std::ifstream in(src / "imu0" / "data.csv");
  std::ofstream out(dst / "imu0" / "data.csv");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') {
      out << line << "\n";
      continue;
    }
    long long t = 0;
    double w[3], a[3];
    ASSERT_EQ(std::sscanf(line.c_str(), "%lld,%lf,%lf,%lf,%lf,%lf,%lf", &t, &w[0], &w[1], &w[2], &a[0], &a[1], &a[2]),
              7)
        << line;
    if (t >= t0 && t < t0 + dur) {
      char b[256];
      std::snprintf(b, sizeof b, "%lld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", t, w[0], w[1], w[2], a[0] + dv, a[1] + dv,
                    a[2] + dv);
      out << b << "\n";
    } else {
      out << line << "\n";
    }
  }
}

int run_program(const std::string& cmd) {
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

TEST(ReplayHealth, PlvReplayExitsNonZeroWhenLostAndWritesHealth) {
  plv::drivers::euroc::EurocSequence seq;
  if (!load("MH_05_difficult_clip", &seq)) GTEST_SKIP() << "EuRoC clips not found at " << PLV_EUROC_DIR;
  plv::test::TempDir tmp;
  // +5 m/s^2 on each axis for 3 s: the mean |a| stays under the load check's 3 g refusal (a warning
  // there), so the run starts, and the filter diverges at run time.
  write_corrupted_folder(clip_dir("MH_05_difficult_clip"), tmp.file("seq"), seq.images[20].t_ns, 3'000'000'000, 5.0);
  const std::string out = tmp.file("out");
  const int rc = run_program(std::string(PLV_REPLAY_EXE) + " --dataset " + tmp.file("seq") +
                             " --init gt --max-frames 100 --out " + out + " > " + tmp.file("log.txt") + " 2>&1");
  EXPECT_NE(rc, 0);
  std::ifstream js(out + "/summary.json");
  ASSERT_TRUE(js) << "no summary.json";
  const nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_EQ(j.at("ok"), false);
  EXPECT_EQ(j.at("health").at("final"), "lost");
  EXPECT_TRUE(j.at("health").at("first_lost_t_s").is_number());
  bool have_lost = false;
  for (const auto& w : j.at("warnings")) have_lost = have_lost || w.at("code") == "health_lost";
  EXPECT_TRUE(have_lost) << j.at("warnings").dump(2);
  // health.csv: a header and one row per trajectory.tum pose, the last one lost.
  std::ifstream hc(out + "/health.csv"), tum(out + "/trajectory.tum");
  ASSERT_TRUE(hc && tum);
  std::string line, last;
  std::getline(hc, line);
  EXPECT_EQ(line, "t_ns,state,reason");
  int rows = 0, poses = 0;
  while (std::getline(hc, line)) {
    ++rows;
    last = line;
  }
  while (std::getline(tum, line)) poses += !line.empty() && line[0] != '#' ? 1 : 0;
  EXPECT_EQ(rows, poses);
  EXPECT_NE(last.find(",lost,"), std::string::npos) << last;
}

// The same corruption at +30 m/s^2 (a mean |a| over 3 g for 2 s: physically impossible for the platforms
// PLV targets) is refused by the load-time IMU check: non-zero exit before any run, no summary.
TEST(ReplayHealth, PlvReplayRefusesAnImpossibleImuSegmentAtLoad) {
  plv::drivers::euroc::EurocSequence seq;
  if (!load("MH_05_difficult_clip", &seq)) GTEST_SKIP() << "EuRoC clips not found at " << PLV_EUROC_DIR;
  plv::test::TempDir tmp;
  write_corrupted_folder(clip_dir("MH_05_difficult_clip"), tmp.file("seq"), seq.images[20].t_ns, 3'000'000'000, 30.0);
  const std::string out = tmp.file("out");
  const int rc = run_program(std::string(PLV_REPLAY_EXE) + " --dataset " + tmp.file("seq") +
                             " --init gt --max-frames 100 --out " + out + " > " + tmp.file("log.txt") + " 2>&1");
  EXPECT_NE(rc, 0);
  std::ifstream log(tmp.file("log.txt"));
  std::string text, line;
  while (std::getline(log, line)) text += line + "\n";
  EXPECT_NE(text.find("refusal"), std::string::npos) << text;
  EXPECT_NE(text.find("imu0"), std::string::npos) << text;
  EXPECT_FALSE(std::ifstream(out + "/summary.json")) << "a refused run must not write a summary";
}

TEST(ReplayHealth, TinyImageIsRefusedBeforeTheFrontEnd) {
  plv::drivers::euroc::EurocSequence seq;
  if (!load("MH_05_difficult_clip", &seq)) GTEST_SKIP() << "EuRoC clips not found at " << PLV_EUROC_DIR;
  auto engine =
      plv::vio::make_vio_engine(plv::replay::calibration_of(seq),
                                plv::replay::engine_options(seq, "plv-iekf", plv::vio::InitMethod::kGroundTruth, 8));
  ASSERT_NE(engine, nullptr);
  std::vector<std::uint8_t> px(16 * 16, 128);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = static_cast<std::uint8_t>(i * 37);
  auto pkt = std::make_unique<plv::frontend::FramePacket>();
  plv::platform::ImageMeta meta;
  meta.width = meta.height = meta.stride = 16;
  for (int k = 0; k < 3; ++k) {
    meta.t_ns = seq.images[static_cast<std::size_t>(k)].t_ns;
    EXPECT_NO_THROW(engine->frontend_frame(meta, px.data(), pkt.get()));
    EXPECT_FALSE(pkt->image.usable);
    EXPECT_EQ(pkt->num_points, 0);
    EXPECT_NO_THROW(engine->estimator_frame(*pkt));
  }
  // A null buffer too.
  meta.t_ns = seq.images[3].t_ns;
  EXPECT_NO_THROW(engine->frontend_frame(meta, nullptr, pkt.get()));
  EXPECT_FALSE(pkt->image.usable);
  EXPECT_NO_THROW(engine->estimator_frame(*pkt));
  plv::health::Registry reg;
  engine->merge_findings(&reg);
  EXPECT_TRUE(reg.has_refusal());
  EXPECT_EQ(reg.count(Code::kImageTooSmall, Severity::kRefusal), 3u) << plv::health::format_console(reg);
  EXPECT_GE(reg.count(Code::kImageSizeMismatch, Severity::kRefusal), 3u);
  EXPECT_EQ(reg.count(Code::kImageBuffer, Severity::kRefusal), 1u);
  EXPECT_EQ(engine->counters().frames_unusable, 4u);
  EXPECT_FALSE(plv::app::run_verdict(reg, engine->health_summary(), true));
}

}  // namespace
