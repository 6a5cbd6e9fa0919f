// Issue 13 on the real engine: the MH_05 clip with 60 s of IMU before its first frame (a camera that
// starts late; the clip's own IMU starts 1 s before it). The clip ships only that 1 s, so the 60 s are
// prepended in memory: the first real sample's reading repeated at 200 Hz (the dataset itself is read in
// place and never changed). The frames and the real samples are the same, so the run must reach the
// accuracy of the plain clip (SE3 ATE within 5 mm, issue 13's bound), and the threaded pipeline (fast
// mode with backpressure, on the 200 Hz loop) must equal run_sequential to the bit with no overflow and
// no estimator-thread allocation after start-up. Before the fix the 4096-sample queues filled with the
// old samples and refused the ones the frames needed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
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
constexpr std::int64_t kImuPeriodNs = 5'000'000;  // EuRoC imu0: 200 Hz
constexpr int kLeadSamples = 12000;               // 60 s (the acceptance case)

using plv::frontend::FramePacket;

/// The configured ../shared path, or $PLV_EUROC_DIR (a worktree whose ../shared is elsewhere).
std::string euroc_dir() {
  const char* env = std::getenv("PLV_EUROC_DIR");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string(PLV_EUROC_DIR);
}

void prepend_imu(plv::drivers::euroc::EurocSequence* seq, int n) {
  const plv::platform::ImuSample first = seq->imu.front();
  std::vector<plv::platform::ImuSample> rows;
  rows.reserve(seq->imu.size() + static_cast<std::size_t>(n));
  for (int i = n; i > 0; --i) {
    plv::platform::ImuSample r = first;
    r.t_ns = first.t_ns - i * kImuPeriodNs;
    rows.push_back(r);
  }
  rows.insert(rows.end(), seq->imu.begin(), seq->imu.end());
  seq->imu = std::move(rows);
}

TEST(LateCameraReplay, SixtySecondsOfImuBeforeTheFirstFrameCostNothing) {
  const std::string dir = euroc_dir() + "/MH_05_difficult_clip";
  if (!std::ifstream(dir + "/mav0/cam0/data.csv")) GTEST_SKIP() << "EuRoC clips not found at " << euroc_dir();
  plv::drivers::euroc::EurocSequence seq;
  std::string err;
  ASSERT_TRUE(seq.load(dir, &err)) << err;
  plv::replay::ReplayOptions opt;
  opt.variant = "plv-iekf";
  opt.init = plv::vio::InitMethod::kGroundTruth;
  opt.max_frames = kFrames;
  const plv::replay::ReplayResult plain = plv::replay::run_replay(seq, opt);
  ASSERT_TRUE(plain.ok) << plain.message;

  plv::drivers::euroc::EurocSequence late = seq;
  prepend_imu(&late, kLeadSamples);
  ASSERT_GT(seq.images.front().t_ns - late.imu.front().t_ns, 60 * 1'000'000'000LL);
  const plv::replay::ReplayResult seq_r = plv::replay::run_replay(late, opt);
  ASSERT_TRUE(seq_r.ok) << seq_r.message;
  for (const std::string& w : seq_r.warnings) EXPECT_EQ(w.find("lost"), std::string::npos) << w;
  ASSERT_EQ(seq_r.est.size(), plain.est.size());
  const plv::eval::AteResult m_plain = plv::replay::evaluate_trajectory(plain.est, seq.gt_poses).ate_se3;
  const plv::eval::AteResult m_late = plv::replay::evaluate_trajectory(seq_r.est, seq.gt_poses).ate_se3;
  ASSERT_TRUE(m_plain.ok);
  ASSERT_TRUE(m_late.ok);
  const double ate_plain = m_plain.position_rmse_m;
  const double ate_late = m_late.position_rmse_m;
  std::printf("SE3 ATE over %d frames: cropped IMU %.4f m, 60 s of IMU before the camera %.4f m\n", kFrames, ate_plain,
              ate_late);
  EXPECT_LE(std::abs(ate_late - ate_plain), 0.005);
  EXPECT_EQ(seq_r.counters.filter.updates, plain.counters.filter.updates);

  const plv::test::Threaded thr = plv::test::run_threaded(late, kFrames, true);
  ASSERT_TRUE(thr.result.ok) << thr.result.message;
  EXPECT_EQ(thr.stats.ring_overflows(), 0u);
  EXPECT_EQ(thr.stats.frames_updated, static_cast<std::uint64_t>(kFrames));
  EXPECT_GT(thr.stats.imu_early_frontend, 0u);
  EXPECT_GT(thr.stats.imu_early_estimator, 0u);
  ASSERT_EQ(thr.result.est.size(), seq_r.est.size());
  for (std::size_t i = 0; i < seq_r.est.size(); ++i) {
    const auto& a = seq_r.est[i];
    const auto& b = thr.result.est[i];
    ASSERT_EQ(a.t_ns, b.t_ns) << i;
    ASSERT_EQ(std::memcmp(a.R_W_I.data(), b.R_W_I.data(), sizeof(double) * 9), 0) << "rotation differs at " << i;
    ASSERT_EQ(std::memcmp(a.p_I_in_W.data(), b.p_I_in_W.data(), sizeof(double) * 3), 0) << "position differs at " << i;
  }
  EXPECT_EQ(thr.estimator_allocations, 0) << "estimator-thread heap allocations after start-up";
}

}  // namespace
