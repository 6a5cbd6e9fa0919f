// plv_sim's summary.json (apps/sim/sim_summary.cpp): valid JSON with every documented key, in order;
// non-finite figures are null; seeds beyond 2^63 and counts are exact.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "plv/sim/filter_study.hpp"
#include "sim_summary.hpp"

namespace plv::sim {
namespace {

StudyResult two_variants() {
  StudyResult r;
  r.landmarks.resize(3);
  r.line_landmarks.resize(2);
  VariantResult a;
  a.variant.name = "msckf";
  a.variant.form = ErrorForm::kStandard;
  a.runs = 4;
  a.anees_pose = 1.25;
  a.rmse_position_m = std::numeric_limits<double>::quiet_NaN();  // e.g. no successful run
  a.tracks_used = 12345678901234ULL;
  VariantResult b;
  b.variant.name = "plv-iekf";
  b.variant.use_lines = b.variant.use_vps = true;
  b.failed_runs = 1;
  b.vp_rows = 7;
  b.anees_pose_max = std::numeric_limits<double>::infinity();
  r.variants = {a, b};
  return r;
}

TEST(SimSummary, KeysValuesAndNulls) {
  MonteCarloConfig cfg;
  cfg.runs = 4;
  cfg.seed = 18446744073709551615ULL;
  SummaryScenario s;
  s.mean_observations_per_frame = 46.5;
  s.wall_time_s = 0.125;
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(summary_json(cfg, two_variants(), s));
  std::vector<std::string> top;
  for (const auto& kv : j.items()) top.push_back(kv.key());
  EXPECT_EQ(top, (std::vector<std::string>{"scenario", "runs", "seed", "init_mode", "wall_time_s", "variants"}));
  EXPECT_EQ(j["seed"].get<std::uint64_t>(), 18446744073709551615ULL);
  EXPECT_EQ(j["runs"], 4);
  EXPECT_EQ(j["init_mode"], "per-filter-form");
  EXPECT_EQ(j["wall_time_s"], 0.125);
  const auto& sc = j["scenario"];
  for (const char* k :
       {"loops", "radius_m", "duration_s", "speed_m_s", "imu_rate_hz", "camera_rate_hz", "landmarks",
        "mean_observations_per_frame", "line_landmarks", "mean_line_observations_per_frame", "vp_sigma_rad", "window"})
    EXPECT_TRUE(sc.contains(k)) << k;
  EXPECT_EQ(sc.size(), 12U);
  EXPECT_EQ(sc["landmarks"], 3);
  EXPECT_EQ(sc["line_landmarks"], 2);
  EXPECT_EQ(sc["window"], kSimWindow);
  EXPECT_EQ(sc["mean_observations_per_frame"], 46.5);
  ASSERT_EQ(j["variants"].size(), 2U);
  const auto& a = j["variants"]["msckf"];
  EXPECT_EQ(a["error_form"], "standard");
  EXPECT_EQ(a["anees_pose"], 1.25);
  EXPECT_TRUE(a["rmse_position_m"].is_null());
  EXPECT_EQ(a["tracks_used"].get<std::uint64_t>(), 12345678901234ULL);
  EXPECT_EQ(a["uses_lines"], false);
  EXPECT_EQ(a.size(), 24U);
  const auto& b = j["variants"]["plv-iekf"];
  EXPECT_TRUE(b["anees_pose_max"].is_null());
  EXPECT_EQ(b["uses_vps"], true);
  EXPECT_EQ(b["failed_runs"], 1);
  EXPECT_EQ(b["vp_rows"], 7);
}

TEST(SimSummary, WritesTheFileAndNamesItOnFailure) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (std::string("plv_") + info->name() + "_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  MonteCarloConfig cfg;
  std::string err;
  const std::string path = (dir / "summary.json").string();
  ASSERT_TRUE(write_summary_json(path, cfg, two_variants(), {}, &err)) << err;
  std::ifstream f(path);
  std::stringstream text;
  text << f.rdbuf();
  EXPECT_EQ(text.str(), summary_json(cfg, two_variants(), {}));
  EXPECT_EQ(text.str().back(), '\n');
  EXPECT_FALSE(write_summary_json((dir / "missing" / "summary.json").string(), cfg, two_variants(), {}, &err));
  EXPECT_NE(err.find("missing/summary.json"), std::string::npos) << err;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace plv::sim
