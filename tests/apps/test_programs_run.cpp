// The programs with good command lines, end to end and small: plv_render writes a sequence that
// plv_frontend_bench runs on and plv_eval scores (its own ground truth as the estimate: zero error);
// plv_sim writes a summary.json with the documented keys; platform_check runs. Each test works in its
// own temporary folder. A program not built in this configuration is skipped.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "program_paths.hpp"
#include "run_program.hpp"

namespace {

namespace fs = std::filesystem;
using plv::test::ProgramResult;
using plv::test::run_program;

class ProgramsRun : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / (std::string("plv_apps_") + info->name() + "_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir_;
};

// The ground truth of an ASL folder as a TUM trajectory (every 10th row), so plv_eval must find zero error.
bool groundtruth_as_tum(const fs::path& csv, const fs::path& tum) {
  std::ifstream in(csv);
  std::ofstream out(tum);
  std::string line;
  int row = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || row++ % 10 != 0) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (f.size() < 8) return false;
    const long long t = std::stoll(f[0]);
    char stamp[40];
    std::snprintf(stamp, sizeof stamp, "%lld.%09lld", t / 1000000000, t % 1000000000);
    // ASL: p x y z, q w x y z; TUM: p x y z, q x y z w.
    out << stamp << ' ' << f[1] << ' ' << f[2] << ' ' << f[3] << ' ' << f[5] << ' ' << f[6] << ' ' << f[7] << ' '
        << f[4] << '\n';
  }
  return row > 0 && static_cast<bool>(out);
}

TEST_F(ProgramsRun, RenderThenFrontendBenchThenEval) {
  if (PLV_APP_PLV_RENDER == nullptr) GTEST_SKIP() << "plv_render is not built in this configuration";
  const std::string seq = (dir_ / "seq").string();
  // 3 s: the first second is at rest, then 2 s of motion for plv_eval's RPE.
  ProgramResult r = run_program(PLV_APP_PLV_RENDER, {"--out", seq, "--seconds", "3", "--threads", "2"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("60 frames"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(seq + "/mav0/cam0/data.csv"));
  // Without --force an existing sequence is refused (exit 1, not a usage error).
  r = run_program(PLV_APP_PLV_RENDER, {"--out", seq, "--seconds", "1"});
  EXPECT_EQ(r.status, 1) << r.err;

  if (PLV_APP_PLV_FRONTEND_BENCH != nullptr) {
    const std::string png = (dir_ / "png" / "deeper").string();  // created by the bench
    r = run_program(PLV_APP_PLV_FRONTEND_BENCH,
                    {"--seq", seq + "/mav0", "--frames", "6", "--png", png, "--png-from", "2", "--png-to", "3"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("6 frames, 752x480"), std::string::npos) << r.out;
    EXPECT_TRUE(fs::exists(png + "/frame_0002.png") && fs::exists(png + "/frame_0003.png"));
    EXPECT_FALSE(fs::exists(png + "/frame_0001.png") || fs::exists(png + "/frame_0004.png"));
  }
  if (PLV_APP_PLV_EVAL != nullptr) {
    const fs::path tum = dir_ / "gt.tum";
    ASSERT_TRUE(groundtruth_as_tum(seq + "/mav0/state_groundtruth_estimate0/data.csv", tum));
    r = run_program(PLV_APP_PLV_EVAL, {"--est", tum.string(), "--gt", seq});
    ASSERT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("ATE RMSE, SE3 aligned    0.0000 m"), std::string::npos) << r.out;
  }
}

TEST_F(ProgramsRun, SimWritesTheDocumentedSummary) {
  if (PLV_APP_PLV_SIM == nullptr) GTEST_SKIP() << "plv_sim is not built in this configuration";
  const std::string out = (dir_ / "sim").string();
  const ProgramResult r = run_program(
      PLV_APP_PLV_SIM, {"--runs", "1", "--loops", "1", "--variants", "msckf,plv-iekf", "--seed", "7", "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream f(out + "/summary.json");
  ASSERT_TRUE(f) << out;
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(f);
  EXPECT_EQ(j["runs"], 1);
  EXPECT_EQ(j["seed"], 7);
  EXPECT_EQ(j["init_mode"], "per-filter-form");
  EXPECT_EQ(j["scenario"]["loops"], 1);
  ASSERT_EQ(j["variants"].size(), 2U);
  EXPECT_EQ(j["variants"].begin().key(), "msckf");  // in the order given
  EXPECT_EQ(j["variants"]["plv-iekf"]["uses_vps"], true);
  EXPECT_EQ(j["variants"]["msckf"]["runs"], 1);
  EXPECT_TRUE(j["variants"]["msckf"]["anees_pose"].is_number());
  EXPECT_TRUE(fs::exists(out + "/nees_msckf.csv") && fs::exists(out + "/rmse_plv-iekf.csv"));
}

TEST_F(ProgramsRun, PlatformCheckRuns) {
  if (PLV_APP_PLATFORM_CHECK == nullptr) GTEST_SKIP() << "platform_check is not built in this configuration";
  const ProgramResult r =
      run_program(PLV_APP_PLATFORM_CHECK, {"--loops", "5", "--interval-us", "100", "--prio", "0", "--skip-normal"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("5 timer wake-ups every 100 us"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("SPSC ring one-way hand-over"), std::string::npos) << r.out;
}

}  // namespace
