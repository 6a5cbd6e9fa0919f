// Issue 14's "rendered sequences that start in motion": plv_render's two trajectory shapes (sines,
// orbit), two seeds each, in full motion from the first frame (rest 0, ramp 0), rendered into a
// temporary folder and replayed with --init dynamic. Bounds are the acceptance, as for MH_05
// (test_dynamic_start.cpp): initialized within 2.0 s of data, SE3 ATE <= 0.15 m over the initialized
// part; gravity direction within 3 deg at the instant (3 x the initializer's tilt sigma from its
// accelerometer-bias prior, docs/init.md). 5 s sequences (100 frames): the 1.5 s window plus 3.5 s of
// tracking, about 2-3 s of CPU per case in the host build (rendering ~1.5 s of it).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <ostream>
#include <string>
#include <tuple>

#include "common/slow_build.hpp"
#include "common/temp_dir.hpp"
#include "plv/app/replay_runner.hpp"
#include "plv/app/trajectory_metrics.hpp"
#include "plv/render/sequence.hpp"

namespace plv::render {
// The shape's name in gtest's messages (instead of the enum's bytes).
void PrintTo(TrajectoryShape s, std::ostream* os) { *os << to_string(s); }
}  // namespace plv::render

namespace {

using plv::render::TrajectoryShape;
using plv::test::kSlowBuild;

constexpr double kInitBoundS = 2.0;
constexpr double kAteBoundM = 0.15;
constexpr double kGravityBoundDeg = 3.0;

using Case = std::tuple<TrajectoryShape, std::uint64_t>;

class RenderedMovingStart : public ::testing::TestWithParam<Case> {};

TEST_P(RenderedMovingStart, DynamicInitWithinTwoSecondsAndTracks) {
  if (kSlowBuild) GTEST_SKIP() << "render + 100-frame replay skipped in unoptimised / sanitizer / emulator builds";
  const auto [shape, seed] = GetParam();
  plv::test::TempDir dir;
  ASSERT_FALSE(dir.path().empty());
  plv::render::SequenceConfig cfg;
  cfg.seconds = 5.0;
  cfg.seed = seed;
  cfg.trajectory.shape = shape;
  cfg.trajectory.rest_s = 0.0;
  cfg.trajectory.ramp_s = 0.0;
  std::string err;
  ASSERT_TRUE(plv::render::write_sequence(dir.path(), cfg, nullptr, &err)) << err;

  plv::drivers::euroc::EurocSequence seq;
  ASSERT_TRUE(seq.load(dir.path(), &err)) << err;
  ASSERT_EQ(seq.images.size(), 100U);
  ASSERT_FALSE(seq.gt_poses.empty());
  // In motion at the first frame: the ground truth there moves (a start from rest would be 0).
  const plv::render::RoomTrajectory traj(seed, cfg.trajectory);
  ASSERT_GT(traj.at(0.0).v_I_in_G.norm(), 0.2);

  plv::replay::ReplayOptions opt;
  opt.init = plv::vio::InitMethod::kDynamic;
  const plv::replay::ReplayResult r = plv::replay::run_replay(seq, opt);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.init.mode, "dynamic");
  EXPECT_GE(r.init.attempts, 1U);
  EXPECT_LE(r.init.t_s, kInitBoundS);
  ASSERT_TRUE(r.init.have_errors);
  EXPECT_LT(r.init.gravity_error_deg, kGravityBoundDeg);
  ASSERT_FALSE(r.est.empty());
  EXPECT_EQ(r.est.front().t_ns, r.counters.t_init_ns);  // the output starts at the initialization frame
  const plv::replay::TrajectoryMetrics m = plv::replay::evaluate_trajectory(r.est, seq.gt_poses);
  ASSERT_TRUE(m.ok) << m.message;
  std::printf(
      "%s seed %llu: init %s at %.2f s (%llu attempts), gravity %.2f deg, speed %.3f m/s, scale %.1f %%, "
      "SE3 ATE %.3f m over %.1f m\n",
      plv::render::to_string(shape), static_cast<unsigned long long>(seed), r.init.mode.c_str(), r.init.t_s,
      static_cast<unsigned long long>(r.init.attempts), r.init.gravity_error_deg, r.init.speed_error_m_s,
      r.init.scale_error_pct, m.ate_se3.position_rmse_m, m.path_length_m);
  EXPECT_LE(m.ate_se3.position_rmse_m, kAteBoundM);
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  return std::string(plv::render::to_string(std::get<0>(info.param))) + "_seed" +
         std::to_string(std::get<1>(info.param));
}

INSTANTIATE_TEST_SUITE_P(ShapesAndSeeds, RenderedMovingStart,
                         ::testing::Combine(::testing::Values(TrajectoryShape::kSines, TrajectoryShape::kOrbit),
                                            ::testing::Values(std::uint64_t{1}, std::uint64_t{2})),
                         case_name);

}  // namespace
