// Consistency acceptance (issue 2), short version for CI: over 30 Monte-Carlo runs of two loops of
// the paper's scenario, the right-invariant filter's pose ANEES per degree of freedom must lie in a
// band around 1, and the same bounds must FAIL for a deliberately mis-modelled filter (claiming
// 3x smaller pixel noise than the data has), so the test can tell a consistent filter from an
// inconsistent one. The full study (30 runs, 10 loops) is plv_sim's; see docs/results.md.
#include <gtest/gtest.h>

#include <string>

#include "plv/sim/filter_study.hpp"

namespace plv::sim {
namespace {

MonteCarloConfig ci_study() {
  MonteCarloConfig cfg;
  cfg.runs = 30;
  cfg.seed = 11;
  cfg.sim.trajectory.loops = 2;
  cfg.variants = {{"iekf", ErrorForm::kRightInvariant}};
  return cfg;
}

// 30 runs x 6 dof: the per-step ANEES is chi2(180)/180, sd 0.105, so for a consistent filter its
// whole-run mean lies well inside [0.8, 1.25] and [0.55, 1.6] bounds all 500 steps with margin.
::testing::AssertionResult consistent(const VariantResult& v) {
  if (v.failed_runs > 0) return ::testing::AssertionFailure() << v.failures.front();
  if (!(v.anees_pose >= 0.8 && v.anees_pose <= 1.25))
    return ::testing::AssertionFailure() << v.variant.name << ": mean pose ANEES " << v.anees_pose;
  if (!(v.anees_pose_min >= 0.55 && v.anees_pose_max <= 1.6))
    return ::testing::AssertionFailure() << v.variant.name << ": pose ANEES range [" << v.anees_pose_min << ", "
                                         << v.anees_pose_max << "]";
  return ::testing::AssertionSuccess() << v.variant.name << ": mean " << v.anees_pose << " in [" << v.anees_pose_min
                                       << ", " << v.anees_pose_max << "]";
}

bool slow_build() {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  return true;
#else
  return false;
#endif
}

TEST(Consistency, InvariantFilterIsConsistent) {
  if (slow_build())
    GTEST_SKIP() << "a 30,000-frame study is too slow under sanitizers; runs in the host and aarch64 presets";
  const StudyResult r = run_study(ci_study());
  const VariantResult* v = r.find("iekf");
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->runs, 30);
  EXPECT_TRUE(consistent(*v));
  std::printf("iekf: ANEES pose %.3f [%.3f, %.3f], RMSE %.3f m\n", v->anees_pose, v->anees_pose_min, v->anees_pose_max,
              v->rmse_position_m);
}

TEST(Consistency, MisModelledFilterFailsTheSameBounds) {
  if (slow_build())
    GTEST_SKIP() << "a 30,000-frame study is too slow under sanitizers; runs in the host and aarch64 presets";
  MonteCarloConfig cfg = ci_study();
  FilterConfig f = matched_filter_config(cfg.sim);
  f.pixel_sigma_norm /= 3.0;  // overconfident measurements
  cfg.filter = f;
  const StudyResult r = run_study(cfg);
  const VariantResult* v = r.find("iekf");
  ASSERT_NE(v, nullptr);
  EXPECT_FALSE(consistent(*v));
  std::printf("mis-modelled iekf: ANEES pose %.3f [%.3f, %.3f]\n", v->anees_pose, v->anees_pose_min, v->anees_pose_max);
}

}  // namespace
}  // namespace plv::sim
