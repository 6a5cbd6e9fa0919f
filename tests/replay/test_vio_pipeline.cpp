// The threaded runtime (platform::Pipeline: IMU, camera, front-end and estimator threads over rings)
// driving the real VIO engine on the MH_05 clip gives the same trajectory as the single-threaded replay
// (platform::run_sequential, what plv_replay runs), to the bit, and the estimator thread allocates
// nothing after start-up (counted on that thread with plv::alloc_counter). The same on the V1_01 clip
// with static initialization, where the estimator runs the standstill detector and zero-velocity updates.
// Fast mode with backpressure (deterministic); skips when ../shared/data/euroc is absent and runs a
// shorter clip in unoptimised / sanitizer / emulator builds.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <memory>

#include "common/slow_build.hpp"
#include "plv/app/alloc_counting_engine.hpp"
#include "plv/app/euroc_replay.hpp"
#include "plv/app/euroc_vio.hpp"
#include "plv/app/replay_runner.hpp"
#include "plv/app/trajectory_metrics.hpp"
#include "plv/platform/pipeline.hpp"
#include "threaded_replay.hpp"

namespace {

constexpr int kFrames = plv::test::kSlowBuild ? 12 : 80;

using plv::frontend::FramePacket;

TEST(VioPipeline, ThreadedEqualsSequentialToTheBitAndEstimatorDoesNotAllocate) {
  const std::string dir = std::string(PLV_EUROC_DIR) + "/MH_05_difficult_clip";
  if (!std::ifstream(dir + "/mav0/cam0/data.csv")) GTEST_SKIP() << "EuRoC clips not found at " << PLV_EUROC_DIR;
  plv::drivers::euroc::EurocSequence seq;
  std::string err;
  ASSERT_TRUE(seq.load(dir, &err)) << err;

  plv::replay::ReplayOptions opt;
  opt.variant = "plv-iekf";
  opt.init = plv::vio::InitMethod::kGroundTruth;
  opt.max_frames = kFrames;
  const plv::replay::ReplayResult seq_r = plv::replay::run_replay(seq, opt);
  ASSERT_TRUE(seq_r.ok) << seq_r.message;
  ASSERT_EQ(seq_r.est.size(), static_cast<std::size_t>(kFrames));

  // Estimator waiting for data, then on the 200 Hz fixed-rate loop.
  for (const bool fixed_rate : {false, true}) {
    SCOPED_TRACE(fixed_rate ? "fixed-rate loop" : "wait for data");
    const plv::test::Threaded thr = plv::test::run_threaded(seq, kFrames, fixed_rate);
    ASSERT_TRUE(thr.result.ok) << thr.result.message;
    EXPECT_EQ(thr.stats.ring_overflows(), 0u);
    EXPECT_EQ(thr.stats.frames_updated, static_cast<std::uint64_t>(kFrames));
    EXPECT_GE(thr.stats.poses_published, static_cast<std::uint64_t>(kFrames));  // one after each update at least
    ASSERT_EQ(thr.result.est.size(), seq_r.est.size());
    for (std::size_t i = 0; i < seq_r.est.size(); ++i) {
      const auto& a = seq_r.est[i];
      const auto& b = thr.result.est[i];
      ASSERT_EQ(a.t_ns, b.t_ns) << i;
      ASSERT_EQ(std::memcmp(a.R_W_I.data(), b.R_W_I.data(), sizeof(double) * 9), 0) << "rotation differs at " << i;
      ASSERT_EQ(std::memcmp(a.p_I_in_W.data(), b.p_I_in_W.data(), sizeof(double) * 3), 0)
          << "position differs at " << i;
    }
    EXPECT_EQ(thr.result.counters.filter.tracks_used, seq_r.counters.filter.tracks_used);
    EXPECT_EQ(thr.result.counters.filter.updates, seq_r.counters.filter.updates);
    // Zero heap allocations on the estimator thread after start-up (the filter's first frame).
    EXPECT_EQ(thr.estimator_allocations, 0) << "estimator-thread heap allocations after start-up";
  }
  // The filter did work (it is not a trivially equal standstill). The short clip of the slow builds
  // (12 frames, 0.6 s) moves less than a fixed few centimetres: there the estimate must cover at least
  // half of the ground truth's path over the same frames.
  EXPECT_GE(seq_r.counters.filter.updates, static_cast<std::uint64_t>(kFrames / 3));  // 5 of 12 frames, 71 of 80
  const plv::replay::TrajectoryMetrics m = plv::replay::evaluate_trajectory(seq_r.est, seq.gt_poses);
  ASSERT_TRUE(m.ok) << m.message;
  EXPECT_GT((seq_r.est.back().p_I_in_W - seq_r.est.front().p_I_in_W).norm(),
            kFrames >= 40 ? 0.5 : 0.5 * m.path_length_m)
      << "ground-truth path " << m.path_length_m << " m";
}

TEST(VioPipeline, StaticStartWithZeroVelocityUpdatesThreadedEqualsSequential) {
  const std::string dir = std::string(PLV_EUROC_DIR) + "/V1_01_easy_clip";
  if (!std::ifstream(dir + "/mav0/cam0/data.csv")) GTEST_SKIP() << "EuRoC clips not found at " << PLV_EUROC_DIR;
  plv::drivers::euroc::EurocSequence seq;
  std::string err;
  ASSERT_TRUE(seq.load(dir, &err)) << err;
  // Static initialization needs the 1 s window (21 frames); then a few frames with ZUPTs at least.
  const int frames = kFrames >= 40 ? 0 : 26;
  plv::replay::ReplayOptions opt;
  opt.variant = "plv-iekf";
  opt.init = plv::vio::InitMethod::kStatic;
  opt.max_frames = frames;
  const plv::replay::ReplayResult seq_r = plv::replay::run_replay(seq, opt);
  ASSERT_TRUE(seq_r.ok) << seq_r.message;
  ASSERT_GT(seq_r.counters.zupt.applied, 3u);
  const plv::test::Threaded thr = plv::test::run_threaded(seq, frames, true, plv::vio::InitMethod::kStatic);
  ASSERT_TRUE(thr.result.ok) << thr.result.message;
  ASSERT_EQ(thr.result.est.size(), seq_r.est.size());
  for (std::size_t i = 0; i < seq_r.est.size(); ++i) {
    const auto& a = seq_r.est[i];
    const auto& b = thr.result.est[i];
    ASSERT_EQ(a.t_ns, b.t_ns) << i;
    ASSERT_EQ(std::memcmp(a.R_W_I.data(), b.R_W_I.data(), sizeof(double) * 9), 0) << "rotation differs at " << i;
    ASSERT_EQ(std::memcmp(a.p_I_in_W.data(), b.p_I_in_W.data(), sizeof(double) * 3), 0) << "position differs at " << i;
  }
  EXPECT_EQ(thr.result.counters.zupt.applied, seq_r.counters.zupt.applied);
  EXPECT_EQ(thr.result.counters.zupt_still_frames, seq_r.counters.zupt_still_frames);
  EXPECT_EQ(thr.estimator_allocations, 0) << "estimator-thread heap allocations after start-up";
}

}  // namespace
