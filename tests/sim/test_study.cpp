// A small end-to-end study with PLV's filter: runs, is thread-count independent, and is sane.
// (The consistency acceptance test with the paper-sized study lives with the filter's tests.)
#include <gtest/gtest.h>

#include <cmath>

#include "plv/sim/filter_study.hpp"

namespace plv::sim {
namespace {

// Short: the filter is slow in Debug + sanitizer builds (~0.3 s per frame) and under qemu.
MonteCarloConfig small(double seconds) {
  MonteCarloConfig cfg;
  cfg.runs = 2;
  cfg.sim.trajectory.end_time_s = seconds;
  cfg.seed = 5;
  return cfg;
}

TEST(SimStudy, SmallStudyRunsAndIsThreadCountIndependent) {
  MonteCarloConfig cfg = small(4.0);  // 40 frames: the window (20) fills and tracks end
  cfg.variants = {{"iekf", ErrorForm::kRightInvariant}};
  cfg.threads = 1;
  const StudyResult a = run_study(cfg);
  cfg.threads = 2;
  const StudyResult b = run_study(cfg);
  ASSERT_EQ(a.variants.size(), 1U);
  for (std::size_t v = 0; v < a.variants.size(); ++v) {
    const VariantResult& x = a.variants[v];
    const VariantResult& y = b.variants[v];
    EXPECT_EQ(x.failed_runs, 0) << (x.failures.empty() ? "" : x.failures.front());
    EXPECT_EQ(x.runs, 2);
    ASSERT_EQ(x.steps.size(), 40U);
    ASSERT_EQ(y.steps.size(), 40U);
    for (std::size_t k = 0; k < x.steps.size(); ++k) ASSERT_EQ(x.steps[k].anees_pose, y.steps[k].anees_pose) << k;
    EXPECT_EQ(x.rmse_position_m, y.rmse_position_m);
    // Sanity only (two runs are far too few for a consistency verdict).
    EXPECT_TRUE(std::isfinite(x.anees_pose));
    EXPECT_GT(x.anees_pose, 0.1) << x.variant.name;
    EXPECT_LT(x.anees_pose, 10.0) << x.variant.name;
    EXPECT_LT(x.rmse_position_m, 0.5) << x.variant.name;
    EXPECT_GT(x.tracks_used, 20U) << x.variant.name;
    EXPECT_GT(x.updates, 5U) << x.variant.name;
  }
}

TEST(SimStudy, LineVariantsFuseLinesAndVanishingPoints) {
  MonteCarloConfig cfg = small(3.0);  // 30 frames: line tracks end and are used
  cfg.variants.clear();
  for (const char* name : {"iekf", "pl-iekf", "plv-iekf", "plv-msckf"}) {
    Variant v;
    ASSERT_TRUE(variant_from_name(name, v)) << name;
    cfg.variants.push_back(v);
  }
  Variant bad;
  EXPECT_FALSE(variant_from_name("plv-ekf", bad));
  EXPECT_FALSE(variant_from_name("lv-iekf", bad));
  const StudyResult r = run_study(cfg);
  for (const VariantResult& v : r.variants) {
    EXPECT_EQ(v.failed_runs, 0) << v.variant.name << (v.failures.empty() ? "" : v.failures.front());
    EXPECT_LT(v.rmse_position_m, 0.5) << v.variant.name;
    if (!v.variant.use_lines) {
      EXPECT_EQ(v.lines_used, 0U) << v.variant.name;
      continue;
    }
    EXPECT_GT(v.lines_used, 20U) << v.variant.name;
    EXPECT_LT(v.lines_chi2, v.lines_used / 4 + 3) << v.variant.name;
    if (v.variant.use_vps) {
      EXPECT_GT(v.vp_rows, 4 * v.lines_used) << v.variant.name;
    } else {
      EXPECT_EQ(v.vp_rows, 0U) << v.variant.name;
    }
  }
}

TEST(SimStudy, FilterSeesTheSimulatedInitialUncertainty) {
  // With the filter's P0 inflated a hundredfold (sigmas x 10) the early NEES collapses far below 1.
  MonteCarloConfig cfg = small(0.5);  // both variants
  const StudyResult matched = run_study(cfg);
  cfg.filter_prior = cfg.sim.prior.scaled(10.0);
  const StudyResult inflated = run_study(cfg);
  ASSERT_EQ(matched.variants.size(), 2U);
  for (std::size_t v = 0; v < 2; ++v) {
    EXPECT_EQ(matched.variants[v].failed_runs, 0);
    EXPECT_LT(inflated.variants[v].steps.front().anees_ori, 0.1 * matched.variants[v].steps.front().anees_ori);
  }
}

}  // namespace
}  // namespace plv::sim
