// Consistency acceptance (issues 2 and 3), short version for CI: over 30 Monte-Carlo runs of two loops
// of the paper's scenario, the right-invariant filters' pose ANEES per degree of freedom must lie in a
// band around 1 — with points (IEKF) and with points, lines and vanishing points (PLV-IEKF) — and the
// same bounds must FAIL for a deliberately mis-modelled filter (claiming 3x smaller pixel noise than
// the data has), so the test can tell a consistent filter from an inconsistent one. PLV-IEKF's
// position RMSE must be below IEKF's on the same data. Overconfident line noise is caught by the
// chi-square gate instead (asserted). The full study (30 runs, 10 loops, five
// variants) is plv_sim's; see docs/simulation.md and docs/results.md.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "plv/sim/filter_study.hpp"

namespace plv::sim {
namespace {

Variant variant(const char* name) {
  Variant v;
  EXPECT_TRUE(variant_from_name(name, v)) << name;
  return v;
}

MonteCarloConfig ci_study(std::initializer_list<const char*> names) {
  MonteCarloConfig cfg;
  cfg.runs = 30;
  cfg.seed = 11;
  cfg.sim.trajectory.loops = 2;
  cfg.variants.clear();
  for (const char* n : names) cfg.variants.push_back(variant(n));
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

void print(const char* what, const VariantResult& v) {
  std::printf("%s %s: ANEES pose %.3f [%.3f, %.3f], RMSE %.4f m, lines used %llu, VP rows %llu\n", what,
              v.variant.name.c_str(), v.anees_pose, v.anees_pose_min, v.anees_pose_max, v.rmse_position_m,
              static_cast<unsigned long long>(v.lines_used), static_cast<unsigned long long>(v.vp_rows));
}

/// Empty if the study can run here; otherwise why not.
const char* skip_reason() {
#if defined(PLV_SANITIZE_ADDRESS) || defined(PLV_SANITIZE_THREAD)
  return "a 30,000-frame study is too slow under sanitizers; it runs in the host preset";
#elif defined(PLV_UNDER_EMULATOR)
  return "a 30,000-frame study takes tens of minutes under qemu; it is a statistic of the algorithm, run in the "
         "host preset (the aarch64 build runs the small studies of test_sim_study)";
#else
  return nullptr;
#endif
}

TEST(Consistency, InvariantFiltersAreConsistentAndLinesHelp) {
  if (const char* why = skip_reason()) GTEST_SKIP() << why;
  const StudyResult r = run_study(ci_study({"iekf", "plv-iekf"}));
  const VariantResult* iekf = r.find("iekf");
  const VariantResult* plv = r.find("plv-iekf");
  ASSERT_NE(iekf, nullptr);
  ASSERT_NE(plv, nullptr);
  EXPECT_EQ(iekf->runs, 30);
  EXPECT_EQ(plv->runs, 30);
  EXPECT_TRUE(consistent(*iekf));
  EXPECT_TRUE(consistent(*plv));
  EXPECT_GT(plv->lines_used, 10000u);
  EXPECT_GT(plv->vp_rows, 100000u);
  EXPECT_LT(plv->rmse_position_m, iekf->rmse_position_m) << "lines and VPs must improve the position estimate";
  print("", *iekf);
  print("", *plv);
}

TEST(Consistency, MisModelledFilterFailsTheSameBounds) {
  if (const char* why = skip_reason()) GTEST_SKIP() << why;
  MonteCarloConfig cfg = ci_study({"iekf"});
  FilterConfig f = matched_filter_config(cfg.sim);
  f.pixel_sigma_norm /= 3.0;  // overconfident point measurements
  cfg.filter = f;
  const StudyResult r = run_study(cfg);
  ASSERT_NE(r.find("iekf"), nullptr);
  EXPECT_FALSE(consistent(*r.find("iekf")));
  print("pixel sigma / 3:", *r.find("iekf"));
}

TEST(Consistency, TheGateProtectsAgainstOverconfidentLineNoise) {
  // A filter that claims 3x smaller line noise than the data has (its triangulation bounds, in sigmas,
  // scaled by 3 so lines reach the gate) does not become inconsistent: its chi-square gate rejects the lines,
  // whose residuals are then 9x too large in chi-square terms, and it falls back to its points.
  if (const char* why = skip_reason()) GTEST_SKIP() << why;
  MonteCarloConfig cfg = ci_study({"plv-iekf"});
  FilterConfig f = matched_filter_config(cfg.sim);
  f.line_sigma_norm /= 3.0;
  f.max_reprojection_norm *= 3.0;
  cfg.filter = f;
  const StudyResult r = run_study(cfg);
  const VariantResult* v = r.find("plv-iekf");
  ASSERT_NE(v, nullptr);
  EXPECT_GT(v->lines_chi2, 100 * v->lines_used) << "lines rejected by the gate";
  EXPECT_TRUE(consistent(*v));
  print("line sigma / 3:", *v);
}

}  // namespace
}  // namespace plv::sim
