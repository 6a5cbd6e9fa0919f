// Issue 14, recovery: when the health state of an output pose is lost, the engine resets the filter and
// re-initializes it (--init auto) while the run goes on; position and yaw carry over from the last ok
// pose, so the output stays one trajectory. In auto / dynamic runs the verdict is the engine's own health
// monitor (docs/health.md "Health"); a caller's EngineOptions::pose_verdict replaces it. On the MH_05 clip:
//  - a caller's forced trigger: lost at the first frame 8 s into the clip;
//  - corrupted IMU segments fed through the normal replay path, no caller's verdict, 1 s from 8 s:
//    the accelerometer +20 m/s^2 on x (the filter's speed passes the platform's 20 m/s: speed_implausible),
//    and an accelerometer bias jump of +5 m/s^2 on every axis (the speed stays under 10 m/s, but the
//    tracks contradict the filter's poses for longer than the no-update lost time: vision_contradicts).
// Each must go lost, reset (resets >= 1), re-initialize, be reported as recovered (not ok throughout),
// with the SE3 ATE of the poses after the re-initialization within twice the clean run's over the same
// time span (issue 14's bound).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "common/slow_build.hpp"
#include "common/temp_dir.hpp"
#include "plv/app/replay_report.hpp"
#include "plv/app/replay_runner.hpp"
#include "plv/app/trajectory_metrics.hpp"

namespace {

using plv::health::HealthReason;
using plv::health::HealthState;
using plv::vio::PoseVerdict;

std::string euroc_dir() {
  const char* env = std::getenv("PLV_EUROC_DIR");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string(PLV_EUROC_DIR);
}

plv::eval::Trajectory after(const plv::eval::Trajectory& t, std::int64_t t0) {
  plv::eval::Trajectory o;
  for (const auto& p : t) {
    if (p.t_ns > t0) o.push_back(p);
  }
  return o;
}

class Recovery : public ::testing::Test {
 protected:
  static constexpr std::int64_t kEventNs = 8'000'000'000LL, kCorruptNs = 1'000'000'000LL;

  void SetUp() override {
    // Four full-clip replays with the dynamic initializer: 200+ s each under ASan; the host build runs them.
    if (plv::test::kSlowBuild)
      GTEST_SKIP() << "full-clip recovery replays skipped in unoptimised / sanitizer / emulator builds";
    const std::string dir = euroc_dir() + "/MH_05_difficult_clip";
    if (!std::ifstream(dir + "/mav0/cam0/data.csv")) GTEST_SKIP() << "EuRoC clips not found at " << euroc_dir();
    if (!seq_) {
      seq_ = std::make_unique<plv::drivers::euroc::EurocSequence>();
      std::string err;
      ASSERT_TRUE(seq_->load(dir, &err)) << err;
      plv::replay::ReplayOptions opt;
      opt.init = plv::vio::InitMethod::kAuto;
      clean_ = std::make_unique<plv::replay::ReplayResult>(plv::replay::run_replay(*seq_, opt));
    }
    ASSERT_TRUE(clean_->ok) << clean_->message;
    EXPECT_EQ(clean_->init.resets, 0U);
    EXPECT_FALSE(clean_->health.ever_lost);
    opt_.init = plv::vio::InitMethod::kAuto;
    t_first_ = seq_->images.front().t_ns;
    t_event_ = t_first_ + kEventNs;
  }

  /// The clip with `spoil` applied to every IMU sample of [t_event, t_event + 1 s).
  template <class F>
  plv::drivers::euroc::EurocSequence corrupted(F spoil) const {
    plv::drivers::euroc::EurocSequence s = *seq_;
    for (auto& x : s.imu) {
      if (x.t_ns >= t_event_ && x.t_ns < t_event_ + kCorruptNs) spoil(x);
    }
    return s;
  }

  /// The recovered run against the clean one over the poses after the re-initialization.
  void expect_recovered(const plv::replay::ReplayResult& r) {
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
    const plv::eval::Trajectory a = after(r.est, t_restart), b = after(clean_->est, t_restart);
    ASSERT_GT(a.size(), 40U);
    const plv::replay::TrajectoryMetrics ma = plv::replay::evaluate_trajectory(a, seq_->gt_poses);
    const plv::replay::TrajectoryMetrics mb = plv::replay::evaluate_trajectory(b, seq_->gt_poses);
    ASSERT_TRUE(ma.ok && mb.ok);
    std::printf("re-initialized %.2f s after the reset, restart at %.2f s; ATE after it %.4f m (clean run %.4f m)\n",
                r.init.reinit_s, static_cast<double>(t_restart - t_first_) * 1e-9, ma.ate_se3.position_rmse_m,
                mb.ate_se3.position_rmse_m);
    EXPECT_LE(ma.ate_se3.position_rmse_m, 2.0 * mb.ate_se3.position_rmse_m);
  }

  /// Lost by the engine's own health monitor for `why`, after the corruption began.
  void expect_lost_by_health(const plv::replay::ReplayResult& r, HealthReason why) {
    EXPECT_TRUE(r.health.ever_lost);
    EXPECT_GE(r.health.first_lost_t_ns, t_event_);
    EXPECT_GE(r.findings.count(plv::health::Code::kHealthLost), 1U);
    int lost = 0;
    for (const auto& p : r.pose_health) {
      if (p.state != HealthState::kLost) continue;
      ++lost;
      EXPECT_EQ(p.reason, why) << plv::health::to_string(p.reason);
    }
    EXPECT_GE(lost, 1);
    std::printf("lost at %.2f s (%s)\n", static_cast<double>(r.health.first_lost_t_ns - t_first_) * 1e-9,
                plv::health::to_string(why));
    // The health after the restart: ok again (the monitor's lost latch is reset with the filter).
    EXPECT_EQ(r.health.final_state, HealthState::kOk);
  }

  static std::unique_ptr<plv::drivers::euroc::EurocSequence> seq_;
  static std::unique_ptr<plv::replay::ReplayResult> clean_;
  plv::replay::ReplayOptions opt_;
  std::int64_t t_first_ = 0, t_event_ = 0;
};

std::unique_ptr<plv::drivers::euroc::EurocSequence> Recovery::seq_;
std::unique_ptr<plv::replay::ReplayResult> Recovery::clean_;

TEST_F(Recovery, ForcedLostResetsAndReinitializes) {
  bool fired = false;
  opt_.pose_verdict = [&](std::int64_t t, const plv::ImuState&) {
    if (!fired && t >= t_event_) {
      fired = true;
      return PoseVerdict::kLost;
    }
    return PoseVerdict::kOk;
  };
  const plv::replay::ReplayResult r = plv::replay::run_replay(*seq_, opt_);
  EXPECT_TRUE(fired);
  EXPECT_EQ(r.init.resets, 1U);
  expect_recovered(r);
}

TEST_F(Recovery, CorruptedAccelerometerIsLostByTheSpeedBoundAndRecovers) {
  const auto seq = corrupted([](plv::platform::ImuSample& s) { s.accel_m_s2[0] += 20.0; });
  const plv::replay::ReplayResult r = plv::replay::run_replay(seq, opt_);  // no caller's verdict
  expect_lost_by_health(r, HealthReason::kSpeedImplausible);
  expect_recovered(r);
}

TEST_F(Recovery, AccelerometerBiasJumpIsLostByContradictingTracksAndRecovers) {
  const auto seq = corrupted([](plv::platform::ImuSample& s) {
    for (double& a : s.accel_m_s2) a += 5.0;
  });
  const plv::replay::ReplayResult r = plv::replay::run_replay(seq, opt_);  // no caller's verdict
  expect_lost_by_health(r, HealthReason::kVisionContradicts);
  expect_recovered(r);
  // Reported as recovered, not as ok throughout: summary.json's init and health blocks and warnings.
  plv::test::TempDir tmp;
  const std::string path = tmp.file("summary.json");
  plv::replay::RunInfo info;
  info.dataset = "MH_05_difficult_clip (accelerometer bias jump)";
  info.variant = "plv-iekf";
  info.init = "auto";
  std::string err;
  ASSERT_TRUE(plv::replay::write_summary_json(path, info, r, nullptr, &err)) << err;
  std::ifstream js(path);
  const nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_EQ(j.at("init").at("resets"), r.init.resets);
  EXPECT_EQ(j.at("init").at("recovered"), true);
  EXPECT_EQ(j.at("ok"), false);  // lost for a while: not ok throughout (exit status 1)
  EXPECT_GT(j.at("init").at("reinit_s").get<double>(), 0.0);
  EXPECT_TRUE(j.at("health").at("first_lost_t_s").is_number());
  EXPECT_GT(j.at("health").at("degraded_s").get<double>(), 0.0);
  bool warned = false;
  for (const auto& w : j.at("warnings")) {
    warned = warned || (w.at("code") == "health_lost" && w.at("source") == "vision_contradicts");
  }
  EXPECT_TRUE(warned) << j.at("warnings").dump(2);
}

}  // namespace
