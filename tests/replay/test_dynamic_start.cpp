// Issue 14 in the running system: --init dynamic from a start in motion on the MH_05 clip (--start S),
// and --init auto on V1_01 (starts at rest) giving exactly the static start's trajectory.
// Bounds are issue 14's acceptance: initialized within 2.0 s of data from S, SE3 ATE <= 0.15 m over the
// initialized part; gravity direction within 3 deg at the instant (3 x the initializer's tilt sigma from
// its accelerometer-bias prior, docs/init.md).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "plv/app/load_sequence.hpp"
#include "plv/app/replay_runner.hpp"
#include "plv/app/trajectory_metrics.hpp"

namespace {

std::string euroc_dir() {
  const char* env = std::getenv("PLV_EUROC_DIR");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string(PLV_EUROC_DIR);
}

bool load(const std::string& name, plv::drivers::euroc::EurocSequence* seq) {
  const std::string dir = euroc_dir() + "/" + name;
  if (!std::ifstream(dir + "/mav0/cam0/data.csv")) return false;
  std::string err;
  EXPECT_TRUE(seq->load(dir, &err)) << err;
  return true;
}

class DynamicStart : public ::testing::TestWithParam<double> {};

TEST_P(DynamicStart, Mh05StartInMotionInitializesWithinTwoSeconds) {
  plv::drivers::euroc::EurocSequence seq;
  if (!load("MH_05_difficult_clip", &seq)) GTEST_SKIP() << "EuRoC clips not found at " << euroc_dir();
  const double s = GetParam();
  ASSERT_TRUE(plv::replay::apply_start("test", s, &seq));
  plv::replay::ReplayOptions opt;
  opt.init = plv::vio::InitMethod::kDynamic;
  const plv::replay::ReplayResult r = plv::replay::run_replay(seq, opt);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.init.mode, "dynamic");
  EXPECT_EQ(r.init.requested, "dynamic");
  EXPECT_GE(r.init.attempts, 1U);
  EXPECT_LE(r.init.t_s, 2.0);
  ASSERT_TRUE(r.init.have_errors);
  EXPECT_LT(r.init.gravity_error_deg, 3.0);
  // The output starts at the initialization frame.
  EXPECT_EQ(r.est.front().t_ns, r.counters.t_init_ns);
  const plv::replay::TrajectoryMetrics m = plv::replay::evaluate_trajectory(r.est, seq.gt_poses);
  ASSERT_TRUE(m.ok) << m.message;
  EXPECT_LE(m.ate_se3.position_rmse_m, 0.15);
}

INSTANTIATE_TEST_SUITE_P(Starts, DynamicStart, ::testing::Values(4.0, 10.0));

TEST(AutoStart, V101AtRestIsTheStaticStart) {
  plv::drivers::euroc::EurocSequence seq;
  if (!load("V1_01_easy_clip", &seq)) GTEST_SKIP() << "EuRoC clips not found at " << euroc_dir();
  plv::replay::ReplayOptions opt;
  opt.init = plv::vio::InitMethod::kStatic;
  const plv::replay::ReplayResult st = plv::replay::run_replay(seq, opt);
  opt.init = plv::vio::InitMethod::kAuto;
  const plv::replay::ReplayResult au = plv::replay::run_replay(seq, opt);
  ASSERT_TRUE(st.ok && au.ok);
  EXPECT_EQ(au.init.mode, "static");
  ASSERT_EQ(st.est.size(), au.est.size());
  for (std::size_t i = 0; i < st.est.size(); ++i) {
    EXPECT_EQ(st.est[i].t_ns, au.est[i].t_ns);
    EXPECT_EQ(st.est[i].p_I_in_W, au.est[i].p_I_in_W) << i;
  }
}

}  // namespace
