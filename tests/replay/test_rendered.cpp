// The whole pipeline on a rendered sequence (core/render -> ASL folder -> EuRoC replay sources -> front
// end -> PLV-IEKF), with static initialization on the sequence's first second at rest, against the
// renderer's exact ground truth. The bound (SE3 ATE under 0.15 m over 8 s) fails for a broken estimator
// or front end: the same replay with a camera whose focal length is 8 % wrong (a front end measuring
// wrong geometry) is asserted to miss it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "common/slow_build.hpp"
#include "plv/app/replay_runner.hpp"
#include "plv/app/trajectory_metrics.hpp"
#include "plv/render/sequence.hpp"

namespace {

using plv::test::kSlowBuild;

constexpr double kAteBoundM = 0.15;

class Rendered : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (kSlowBuild) return;
    dir_ = new std::string(::testing::TempDir() + "plv_rendered_" + std::to_string(getpid()));
    plv::render::SequenceConfig cfg;
    cfg.seconds = 8.0;
    cfg.seed = 7;
    cfg.overwrite = true;
    plv::render::SequenceStats stats;
    std::string err;
    ok_ = plv::render::write_sequence(*dir_, cfg, &stats, &err);
    if (!ok_) std::fprintf(stderr, "render failed: %s\n", err.c_str());
  }
  static void TearDownTestSuite() {
    if (dir_ != nullptr) {
      std::error_code ec;
      std::filesystem::remove_all(*dir_, ec);
      delete dir_;
      dir_ = nullptr;
    }
  }
  static plv::replay::TrajectoryMetrics replay(const plv::drivers::euroc::EurocSequence& seq) {
    plv::replay::ReplayOptions opt;
    opt.variant = "plv-iekf";
    opt.init = plv::vio::InitMethod::kStatic;
    const plv::replay::ReplayResult r = plv::replay::run_replay(seq, opt);
    EXPECT_TRUE(r.ok) << r.message;
    EXPECT_EQ(r.frames_dropped, 0u);
    return plv::replay::evaluate_trajectory(r.est, seq.gt_poses);
  }
  static std::string* dir_;
  static bool ok_;
};
std::string* Rendered::dir_ = nullptr;
bool Rendered::ok_ = false;

TEST_F(Rendered, PlvIekfTracksTheRenderedSequence) {
  if (kSlowBuild) GTEST_SKIP() << "render + 160-frame replay skipped in unoptimised / sanitizer / emulator builds";
  ASSERT_TRUE(ok_);
  plv::drivers::euroc::EurocSequence seq;
  std::string err;
  ASSERT_TRUE(seq.load(*dir_, &err)) << err;
  ASSERT_EQ(seq.images.size(), 160u);
  const plv::replay::TrajectoryMetrics m = replay(seq);
  ASSERT_TRUE(m.ok) << m.message;
  EXPECT_GT(m.path_length_m, 3.0);
  std::printf("rendered: SE3 ATE %.4f m over %.1f m, rotation %.2f deg\n", m.ate_se3.position_rmse_m, m.path_length_m,
              m.ate_se3.rotation_rmse_deg);
  EXPECT_LT(m.ate_se3.position_rmse_m, kAteBoundM);
  EXPECT_LT(m.ate_se3.rotation_rmse_deg, 2.0);
}

TEST_F(Rendered, WrongCameraGeometryMissesTheBound) {
  if (kSlowBuild) GTEST_SKIP() << "render + 160-frame replay skipped in unoptimised / sanitizer / emulator builds";
  ASSERT_TRUE(ok_);
  plv::drivers::euroc::EurocSequence seq;
  std::string err;
  ASSERT_TRUE(seq.load(*dir_, &err)) << err;
  seq.cam.fx *= 1.08;  // the front end now measures wrong bearings
  seq.cam.fy *= 1.08;
  const plv::replay::TrajectoryMetrics m = replay(seq);
  ASSERT_TRUE(m.ok) << m.message;
  std::printf("wrong focal: SE3 ATE %.4f m\n", m.ate_se3.position_rmse_m);
  EXPECT_GT(m.ate_se3.position_rmse_m, kAteBoundM);
}

}  // namespace
