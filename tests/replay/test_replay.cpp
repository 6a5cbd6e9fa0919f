// The whole replay path (EuRoC sources -> front end -> Filter<20>) on the real clips:
//   MH_05 (in flight, ground-truth start, PLV-IEKF): SE3-aligned ATE RMSE under 0.13 m over the 20 s
//     clip (measured 0.07-0.09 m over the sensitivity neighbourhood of docs/replay.md, 0.18 m with the
//     datasheet bias walks; dead reckoning or a broken update drifts by metres);
//   V1_01 (standstill, static initialization): initialization succeeds, the filter runs with zero-velocity
//     updates and the estimate drifts at most 2 cm from its start against the ground truth; started from
//     the ground truth instead it stays within 5 cm (0.56 m without zero-velocity updates);
//   MH_05 starts in flight: no zero-velocity update;
//   two fast replays give bit-identical trajectories.
// Skips when ../shared/data/euroc is absent, and the long runs skip in unoptimised, sanitizer and
// emulator builds (they are accuracy checks of the algorithm, not of the platform).
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "common/slow_build.hpp"
#include "plv/app/replay_runner.hpp"
#include "plv/app/trajectory_metrics.hpp"

namespace {

using plv::test::kSlowBuild;

bool load(const char* clip, plv::drivers::euroc::EurocSequence* seq) {
  const std::string dir = std::string(PLV_EUROC_DIR) + "/" + clip;
  if (!std::ifstream(dir + "/mav0/cam0/data.csv")) return false;
  std::string err;
  EXPECT_TRUE(seq->load(dir, &err)) << err;
  return true;
}

TEST(Replay, Mh05PlvIekfAccuracy) {
  if (kSlowBuild) GTEST_SKIP() << "400-frame replay skipped in unoptimised / sanitizer / emulator builds";
  plv::drivers::euroc::EurocSequence seq;
  if (!load("MH_05_difficult_clip", &seq)) GTEST_SKIP() << "EuRoC clips not found at " << PLV_EUROC_DIR;
  plv::replay::ReplayOptions opt;
  opt.variant = "plv-iekf";
  opt.init = plv::vio::InitMethod::kGroundTruth;
  const plv::replay::ReplayResult r = plv::replay::run_replay(seq, opt);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.est.size(), seq.images.size());
  EXPECT_EQ(r.frames_dropped, 0u);
  EXPECT_GT(r.counters.filter.tracks_used, 1000u);
  const plv::replay::TrajectoryMetrics m = plv::replay::evaluate_trajectory(r.est, seq.gt_poses);
  ASSERT_TRUE(m.ok) << m.message;
  EXPECT_GT(m.path_length_m, 15.0);
  EXPECT_LT(m.ate_se3.position_rmse_m, 0.13);
  EXPECT_LT(m.ate_se3.rotation_rmse_deg, 1.5);
  EXPECT_EQ(r.counters.zupt_still_frames, 0u);
  EXPECT_EQ(r.counters.zupt.applied, 0u);
}

TEST(Replay, V101StaticInitDrift) {
  if (kSlowBuild) GTEST_SKIP() << "95-frame replay skipped in unoptimised / sanitizer / emulator builds";
  plv::drivers::euroc::EurocSequence seq;
  if (!load("V1_01_easy_clip", &seq)) GTEST_SKIP() << "EuRoC clips not found at " << PLV_EUROC_DIR;
  plv::replay::ReplayOptions opt;
  opt.variant = "plv-iekf";
  opt.init = plv::vio::InitMethod::kStatic;
  const plv::replay::ReplayResult r = plv::replay::run_replay(seq, opt);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_GT(r.est.size(), 70u);  // the 1 s window is found in the first second
  const plv::replay::TrajectoryMetrics m = plv::replay::evaluate_trajectory(r.est, seq.gt_poses);
  ASSERT_GT(m.pairs, 70);
  EXPECT_LE(m.drift_max_m, 0.02);
  EXPECT_GT(r.counters.zupt.applied, 50u);  // the filter runs through the standstill
  EXPECT_LT(r.counters.frames_static_hold, 30u);
}

TEST(Replay, V101ZeroVelocityUpdatesFromGroundTruthStart) {
  if (kSlowBuild) GTEST_SKIP() << "95-frame replay skipped in unoptimised / sanitizer / emulator builds";
  plv::drivers::euroc::EurocSequence seq;
  if (!load("V1_01_easy_clip", &seq)) GTEST_SKIP() << "EuRoC clips not found at " << PLV_EUROC_DIR;
  plv::replay::ReplayOptions opt;
  opt.variant = "plv-iekf";
  opt.init = plv::vio::InitMethod::kGroundTruth;  // the filter from the first frame, at rest throughout
  const plv::replay::ReplayResult r = plv::replay::run_replay(seq, opt);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.est.size(), seq.images.size());
  EXPECT_GT(r.counters.zupt.applied, 50u);
  const plv::replay::TrajectoryMetrics m = plv::replay::evaluate_trajectory(r.est, seq.gt_poses);
  ASSERT_GT(m.pairs, 70);
  EXPECT_LE(m.drift_max_m, 0.05);
}

TEST(Replay, FastReplayIsBitIdentical) {
  plv::drivers::euroc::EurocSequence seq;
  if (!load("MH_05_difficult_clip", &seq)) GTEST_SKIP() << "EuRoC clips not found at " << PLV_EUROC_DIR;
  plv::replay::ReplayOptions opt;
  opt.variant = "plv-iekf";
  opt.max_frames = kSlowBuild ? 15 : 60;
  const plv::replay::ReplayResult a = plv::replay::run_replay(seq, opt);
  const plv::replay::ReplayResult b = plv::replay::run_replay(seq, opt);
  ASSERT_TRUE(a.ok && b.ok) << a.message << b.message;
  ASSERT_EQ(a.est.size(), b.est.size());
  ASSERT_EQ(a.est.size(), static_cast<std::size_t>(opt.max_frames));
  for (std::size_t i = 0; i < a.est.size(); ++i) {
    ASSERT_EQ(a.est[i].t_ns, b.est[i].t_ns);
    ASSERT_EQ(std::memcmp(a.est[i].R_W_I.data(), b.est[i].R_W_I.data(), sizeof(double) * 9), 0) << i;
    ASSERT_EQ(std::memcmp(a.est[i].p_I_in_W.data(), b.est[i].p_I_in_W.data(), sizeof(double) * 3), 0) << i;
  }
  // The filter moved: the clip is in flight. The slow builds' 15 frames (0.75 s) move a few centimetres:
  // there the estimate must cover at least half of the ground truth's path over the same frames.
  const plv::replay::TrajectoryMetrics m = plv::replay::evaluate_trajectory(a.est, seq.gt_poses);
  ASSERT_TRUE(m.ok) << m.message;
  EXPECT_GT((a.est.back().p_I_in_W - a.est.front().p_I_in_W).norm(), kSlowBuild ? 0.5 * m.path_length_m : 0.5)
      << "ground-truth path " << m.path_length_m << " m";
}

}  // namespace
