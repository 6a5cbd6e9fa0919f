// plv_replay's summary.json (apps/common, nlohmann-json): the file parses back, with the documented keys
// in order, strings escaped (quotes, backslashes, control characters, invalid UTF-8 replaced), numbers at
// 6 significant digits and null for what is not finite or not evaluated. json_number on its own edges.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "plv/app/health_output.hpp"
#include "plv/app/init_summary.hpp"
#include "plv/app/json_output.hpp"
#include "plv/app/replay_report.hpp"

namespace {

namespace fs = std::filesystem;

/// A folder of this test's own (name + pid), removed at the end.
struct Scratch {
  Scratch() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir =
        fs::temp_directory_path() / ("plv_summary_json_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  fs::path dir;
};

nlohmann::ordered_json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::ordered_json::parse(in);  // throws (test fails) on invalid JSON
}

TEST(JsonNumber, SixSignificantDigitsAndNullWhenNotFinite) {
  EXPECT_EQ(plv::app::json_number(0.123456789).get<double>(), 0.123457);
  EXPECT_EQ(plv::app::json_number(1234567.0).get<double>(), 1.23457e6);
  EXPECT_EQ(plv::app::json_number(-2.5e-9).get<double>(), -2.5e-9);
  EXPECT_EQ(plv::app::json_number(0.0).get<double>(), 0.0);
  EXPECT_TRUE(plv::app::json_number(std::numeric_limits<double>::quiet_NaN()).is_null());
  EXPECT_TRUE(plv::app::json_number(std::numeric_limits<double>::infinity()).is_null());
  EXPECT_TRUE(plv::app::json_number(-std::numeric_limits<double>::infinity()).is_null());
}

TEST(ReplaySummaryJson, KeysInOrderStringsEscapedNullsWithoutGroundTruth) {
  const Scratch s;
  plv::replay::RunInfo info;
  info.dataset = std::string("a \"quoted\" \\ path\twith\ncontrol \x01 chars and bad utf-8 \xff");
  info.variant = "plv-iekf";
  info.init = "static";
  plv::replay::ReplayResult r;
  r.ok = false;
  r.message = "static initialization never succeeded: \"moving\"";
  r.frames_dropped = 3;
  r.imu_dropped = 7;
  r.counters.t_init_ns = 1403638538577829376;  // beyond double precision: must stay an exact integer
  r.counters.zupt.failures = 2;                // summary.json "zupt_failures": failures + bad input
  plv::replay::FrameTiming t;
  t.total_ms = 1.0;
  r.timing = {t};
  std::string err;
  const fs::path path = s.dir / "summary.json";
  ASSERT_TRUE(plv::replay::write_summary_json(path.string(), info, r, nullptr, &err)) << err;
  const nlohmann::ordered_json j = read_json(path);

  const std::vector<std::string> keys = {"dataset",
                                         "variant",
                                         "init",
                                         "realtime",
                                         "ok",
                                         "message",
                                         "frames",
                                         "frames_dropped",
                                         "frames_before_init",
                                         "frames_static_hold",
                                         "imu_dropped",
                                         "t_init_ns",
                                         "ate_se3_m",
                                         "ate_posyaw_m",
                                         "rotation_rmse_deg",
                                         "drift_max_m",
                                         "path_length_m",
                                         "rpe",
                                         "frame_ms",
                                         "frontend_ms",
                                         "backend_ms",
                                         "tracks_used",
                                         "lines_used",
                                         "lines_vp_dropped",
                                         "vp_rows",
                                         "updates",
                                         "zupt_still_frames",
                                         "zupt_applied",
                                         "zupt_chi2",
                                         "zupt_failures",
                                         "frames_unusable",
                                         "frames_frozen",
                                         "warnings",
                                         "health"};
  std::vector<std::string> got;
  for (const auto& [k, v] : j.items()) got.push_back(k);
  EXPECT_EQ(got, keys);

  // Quotes, backslashes and control characters survive the round trip; the invalid byte is replaced.
  const std::string ds = j["dataset"].get<std::string>();
  EXPECT_EQ(ds.rfind("a \"quoted\" \\ path\twith\ncontrol \x01 chars and bad utf-8 ", 0), 0u) << ds;
  EXPECT_EQ(ds.find('\xff'), std::string::npos);
  EXPECT_EQ(j["message"], r.message);
  EXPECT_EQ(j["ok"], false);
  EXPECT_EQ(j["frames_dropped"], 3);
  EXPECT_EQ(j["imu_dropped"], 7);
  EXPECT_EQ(j["t_init_ns"].get<std::int64_t>(), 1403638538577829376);
  EXPECT_EQ(j["zupt_failures"], 2);
  // No ground truth: every accuracy figure is null, RPE empty.
  for (const char* k : {"ate_se3_m", "ate_posyaw_m", "rotation_rmse_deg", "drift_max_m", "path_length_m"}) {
    EXPECT_TRUE(j[k].is_null()) << k;
  }
  EXPECT_TRUE(j["rpe"].is_array() && j["rpe"].empty());
  EXPECT_EQ(j["frame_ms"]["max"], 1.0);
  EXPECT_EQ(j["frontend_ms"]["mean"], 0.0);
}

TEST(ReplaySummaryJson, WarningsHealthAndOkFromTheFindings) {
  const Scratch s;
  plv::replay::RunInfo info;
  plv::replay::ReplayResult r;
  r.ok = true;
  std::string err;
  const fs::path path = s.dir / "summary.json";
  // A clean run: ok, no warning, health ok.
  ASSERT_TRUE(plv::replay::write_summary_json(path.string(), info, r, nullptr, &err)) << err;
  nlohmann::ordered_json j = read_json(path);
  EXPECT_EQ(j["ok"], true);
  EXPECT_TRUE(j["warnings"].is_array() && j["warnings"].empty());
  EXPECT_EQ(j["health"]["final"], "ok");
  EXPECT_TRUE(j["health"]["first_lost_t_s"].is_null());

  // A warning three times: ok stays true, one entry with its count and time range.
  for (int i = 0; i < 3; ++i) {
    r.findings.record(plv::health::Code::kCameraFrozen, plv::health::Severity::kWarning, "camera",
                      1'000'000'000 + i * 50'000'000, "frame %d frozen", i);
  }
  r.health.final_state = plv::health::HealthState::kDegraded;
  r.health.degraded_s = 0.15;
  ASSERT_TRUE(plv::replay::write_summary_json(path.string(), info, r, nullptr, &err)) << err;
  j = read_json(path);
  EXPECT_EQ(j["ok"], true);
  ASSERT_EQ(j["warnings"].size(), 1u);
  EXPECT_EQ(j["warnings"][0]["code"], "camera_frozen");
  EXPECT_EQ(j["warnings"][0]["severity"], "warning");
  EXPECT_EQ(j["warnings"][0]["source"], "camera");
  EXPECT_EQ(j["warnings"][0]["message"], "frame 0 frozen");
  EXPECT_EQ(j["warnings"][0]["count"], 3);
  EXPECT_EQ(j["warnings"][0]["first_t_s"], 1.0);
  EXPECT_EQ(j["warnings"][0]["last_t_s"], 1.1);
  EXPECT_EQ(j["health"]["final"], "degraded");
  EXPECT_EQ(j["health"]["degraded_s"], 0.15);

  // A refusal (without a time): ok false, listed first, null times.
  r.findings.record(plv::health::Code::kCalibFocal, plv::health::Severity::kRefusal, "cam0/sensor.yaml",
                    plv::health::kNoTime, "fx %g", 1e-300);
  ASSERT_TRUE(plv::replay::write_summary_json(path.string(), info, r, nullptr, &err)) << err;
  j = read_json(path);
  EXPECT_EQ(j["ok"], false);
  ASSERT_EQ(j["warnings"].size(), 2u);
  EXPECT_EQ(j["warnings"][0]["severity"], "refusal");
  EXPECT_TRUE(j["warnings"][0]["first_t_s"].is_null());

  // Lost without a refusal: ok false, the first lost time.
  r.findings.clear();
  r.health.final_state = plv::health::HealthState::kLost;
  r.health.ever_lost = true;
  r.health.first_lost_t_ns = 2'500'000'000;
  r.health.lost_s = 1.5;
  ASSERT_TRUE(plv::replay::write_summary_json(path.string(), info, r, nullptr, &err)) << err;
  j = read_json(path);
  EXPECT_EQ(j["ok"], false);
  EXPECT_EQ(j["health"]["final"], "lost");
  EXPECT_EQ(j["health"]["first_lost_t_s"], 2.5);
  EXPECT_EQ(j["health"]["lost_s"], 1.5);
  EXPECT_FALSE(plv::replay::run_ok(r));
}

TEST(HealthCsv, OneRowPerPoseWithStateAndReasons) {
  const Scratch s;
  std::vector<plv::health::PoseHealth> p(3);
  p[0].t_ns = 1;
  p[1].t_ns = 2;
  p[1].state = plv::health::HealthState::kDegraded;
  p[1].reason = plv::health::HealthReason::kCameraFrozen;
  p[1].reasons = plv::health::bit(plv::health::HealthReason::kCameraFrozen) |
                 plv::health::bit(plv::health::HealthReason::kImuOnly);
  p[2].t_ns = 3;
  p[2].state = plv::health::HealthState::kLost;
  p[2].reason = plv::health::HealthReason::kSpeedImplausible;
  p[2].reasons = plv::health::bit(plv::health::HealthReason::kSpeedImplausible);
  const fs::path path = s.dir / "health.csv";
  std::string err;
  ASSERT_TRUE(plv::app::write_health_csv(path.string(), p, &err)) << err;
  std::ifstream in(path);
  std::string text, line;
  while (std::getline(in, line)) text += line + "\n";
  EXPECT_EQ(text, std::string("t_ns,state,reason\n1,ok,\n2,degraded,camera_frozen|imu_only\n3,lost,") +
                      plv::health::to_string(plv::health::HealthReason::kSpeedImplausible) + "\n");
  EXPECT_FALSE(plv::app::write_health_csv((s.dir / "no" / "such" / "health.csv").string(), p, &err));
  EXPECT_NE(err.find("health.csv"), std::string::npos) << err;
}

// Issue 14: the "init" block: requested mode, who started the filter (null if none), when, attempts,
// refusals by reason, recovery counters, and the errors at the instant only when computed.
TEST(ReplaySummaryJson, InitBlock) {
  plv::app::InitSummary never;
  never.requested = "dynamic";
  never.attempts = 4;
  never.refusals = {{"pure rotation (no translational parallax)", 3}, {"too little parallax", 1}};
  const auto a = plv::app::init_summary_json(never);
  EXPECT_EQ(a["requested"], "dynamic");
  EXPECT_TRUE(a["mode"].is_null());
  EXPECT_TRUE(a["t_s"].is_null());
  EXPECT_EQ(a["attempts"], 4);
  EXPECT_EQ(a["refusals"]["pure rotation (no translational parallax)"], 3);
  EXPECT_EQ(a["refusals"]["too little parallax"], 1);
  EXPECT_EQ(a["resets"], 0);
  EXPECT_EQ(a["recovered"], false);
  EXPECT_FALSE(a.contains("at_init_vs_ground_truth"));

  plv::app::InitSummary ok;
  ok.requested = "auto";
  ok.mode = "dynamic";
  ok.t_s = 1.5;
  ok.attempts = 1;
  ok.resets = 1;
  ok.reinit_s = 1.55;
  ok.recovered = true;
  ok.have_errors = true;
  ok.gravity_error_deg = 1.25;
  ok.speed_error_m_s = 0.03;
  ok.scale_error_pct = -2.5;
  const auto b = plv::app::init_summary_json(ok);
  EXPECT_EQ(b["mode"], "dynamic");
  EXPECT_EQ(b["t_s"], 1.5);
  EXPECT_TRUE(b["refusals"].is_object() && b["refusals"].empty());
  EXPECT_EQ(b["resets"], 1);
  EXPECT_EQ(b["reinit_s"], 1.55);
  EXPECT_EQ(b["recovered"], true);
  EXPECT_EQ(b["at_init_vs_ground_truth"]["gravity_error_deg"], 1.25);
  EXPECT_EQ(b["at_init_vs_ground_truth"]["speed_error_m_s"], 0.03);
  EXPECT_EQ(b["at_init_vs_ground_truth"]["scale_error_pct"], -2.5);
}

TEST(ReplaySummaryJson, UnwritablePathIsANamedError) {
  const Scratch s;
  plv::replay::RunInfo info;
  plv::replay::ReplayResult r;
  std::string err;
  const std::string path = (s.dir / "missing_folder" / "summary.json").string();
  EXPECT_FALSE(plv::replay::write_summary_json(path, info, r, nullptr, &err));
  EXPECT_NE(err.find(path), std::string::npos) << err;
}

}  // namespace
