// Issue 14, recovery: when the health verdict on an output pose is lost, the engine resets the filter and
// re-initializes it (--init auto) while the run goes on; position and yaw carry over from the last ok
// pose, so the output stays one trajectory. Until the health monitor (core/health) is wired into the
// engine the verdict is the caller's (EngineOptions::pose_verdict); here:
//  - a forced trigger: lost at the first frame 8 s into the MH_05 clip;
//  - a forced divergence: the accelerometer corrupted by +20 m/s^2 on x for 1 s from 8 s, detected by the
//    speed bound of the platform (5 m/s, DynamicInitConfig::max_speed_m_s: EuRoC's MAV stays below 2.5).
// Both must recover (resets >= 1, re-initialized) with the SE3 ATE of the poses after the re-initialization
// within twice the clean run's over the same time span (issue 14's bound).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "common/slow_build.hpp"
#include "plv/app/replay_runner.hpp"
#include "plv/app/trajectory_metrics.hpp"

namespace {

using plv::vio::PoseVerdict;

std::string euroc_dir() {
  const char* env = std::getenv("PLV_EUROC_DIR");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string(PLV_EUROC_DIR);
}

constexpr double kMaxSpeed = 5.0;  // m/s, the platform bound (see the file comment)

plv::eval::Trajectory after(const plv::eval::Trajectory& t, std::int64_t t0) {
  plv::eval::Trajectory o;
  for (const auto& p : t) {
    if (p.t_ns > t0) o.push_back(p);
  }
  return o;
}

class Recovery : public ::testing::Test {
 protected:
  void SetUp() override {
    // Three full-clip replays with the dynamic initializer: 200+ s each under ASan; the host build runs them.
    if (plv::test::kSlowBuild)
      GTEST_SKIP() << "full-clip recovery replays skipped in unoptimised / sanitizer / emulator builds";
    const std::string dir = euroc_dir() + "/MH_05_difficult_clip";
    if (!std::ifstream(dir + "/mav0/cam0/data.csv")) GTEST_SKIP() << "EuRoC clips not found at " << euroc_dir();
    std::string err;
    ASSERT_TRUE(seq_.load(dir, &err)) << err;
    opt_.init = plv::vio::InitMethod::kAuto;
    t_first_ = seq_.images.front().t_ns;
    t_event_ = t_first_ + 8'000'000'000LL;
  }

  /// The recovered run against the clean one over the poses after the re-initialization.
  void expect_recovered(const plv::replay::ReplayResult& r, const plv::replay::ReplayResult& clean) {
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_GE(r.init.resets, 1U);
    EXPECT_TRUE(r.init.recovered);
    EXPECT_GT(r.init.reinit_s, 0.0);
    EXPECT_LT(r.init.reinit_s, 5.0);
    // The first pose after the gap: the re-initialization frame, at the last ok position.
    std::size_t k = 0;
    while (k + 1 < r.est.size() && r.est[k + 1].t_ns - r.est[k].t_ns < 100'000'000) ++k;
    ASSERT_LT(k + 1, r.est.size()) << "no gap in the output after the reset";
    const std::int64_t t_restart = r.est[k + 1].t_ns;
    const plv::eval::Trajectory a = after(r.est, t_restart), b = after(clean.est, t_restart);
    ASSERT_GT(a.size(), 40U);
    const plv::replay::TrajectoryMetrics ma = plv::replay::evaluate_trajectory(a, seq_.gt_poses);
    const plv::replay::TrajectoryMetrics mb = plv::replay::evaluate_trajectory(b, seq_.gt_poses);
    ASSERT_TRUE(ma.ok && mb.ok);
    std::printf("re-initialized %.2f s after the reset at %.2f s; ATE after it %.4f m (clean run %.4f m)\n",
                r.init.reinit_s, static_cast<double>(t_restart - t_first_) * 1e-9, ma.ate_se3.position_rmse_m,
                mb.ate_se3.position_rmse_m);
    EXPECT_LE(ma.ate_se3.position_rmse_m, 2.0 * mb.ate_se3.position_rmse_m);
  }

  plv::drivers::euroc::EurocSequence seq_;
  plv::replay::ReplayOptions opt_;
  std::int64_t t_first_ = 0, t_event_ = 0;
};

TEST_F(Recovery, ForcedLostResetsAndReinitializes) {
  const plv::replay::ReplayResult clean = plv::replay::run_replay(seq_, opt_);
  ASSERT_TRUE(clean.ok) << clean.message;
  EXPECT_EQ(clean.init.resets, 0U);
  bool fired = false;
  opt_.pose_verdict = [&](std::int64_t t, const plv::ImuState&) {
    if (!fired && t >= t_event_) {
      fired = true;
      return PoseVerdict::kLost;
    }
    return PoseVerdict::kOk;
  };
  const plv::replay::ReplayResult r = plv::replay::run_replay(seq_, opt_);
  EXPECT_TRUE(fired);
  EXPECT_EQ(r.init.resets, 1U);
  expect_recovered(r, clean);
}

TEST_F(Recovery, CorruptedImuDivergesIsDetectedAndRecovers) {
  const plv::replay::ReplayResult clean = plv::replay::run_replay(seq_, opt_);
  ASSERT_TRUE(clean.ok) << clean.message;
  for (auto& s : seq_.imu) {
    if (s.t_ns >= t_event_ && s.t_ns < t_event_ + 1'000'000'000LL) s.accel_m_s2.x() += 20.0;
  }
  opt_.pose_verdict = [](std::int64_t, const plv::ImuState& x) {
    return x.v_I_in_G.norm() > kMaxSpeed ? PoseVerdict::kLost : PoseVerdict::kOk;
  };
  const plv::replay::ReplayResult r = plv::replay::run_replay(seq_, opt_);
  expect_recovered(r, clean);
}

}  // namespace
