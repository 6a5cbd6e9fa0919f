// The Monte-Carlo runner's threading (run_study_with), with a cheap stand-in for the filter: results
// do not depend on the thread count, every (run, variant) pair runs exactly once, the progress
// callback is serialised, and a worker's exception reaches the caller. Labelled "threads": the
// ThreadSanitizer preset runs it (without compiling the filter; test_sim_study covers the filter).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <set>
#include <stdexcept>
#include <utility>

#include "plv/sim/monte_carlo.hpp"

namespace plv::sim {
namespace {

MonteCarloConfig small_config(int threads) {
  MonteCarloConfig cfg;
  cfg.runs = 6;
  cfg.seed = 3;
  cfg.threads = threads;
  cfg.sim.trajectory.end_time_s = 1.0;  // ~10 frames: the dataset is all the runner needs
  cfg.variants = {{"a", ErrorForm::kStandard}, {"b", ErrorForm::kRightInvariant}};
  return cfg;
}

// A deterministic "filter": metrics computed from the run's dataset (its initial error vector and
// observation counts), so a run mixed up with another, or read while being written, changes them.
RunTrace fake_run(const SimDataset& d, std::size_t variant) {
  RunTrace t;
  const double e = d.initial_error.squaredNorm() + 0.1 * static_cast<double>(variant + 1);
  for (std::size_t k = 1; k < d.frames.size(); ++k) {
    PoseMetrics m;
    const double s = e * (1.0 + 0.01 * static_cast<double>(k)) + 1e-3 * d.frames[k].obs_count;
    m.nees_pose = s;
    m.nees_ori = 0.5 * s;
    m.nees_pos = 1.5 * s;
    m.sq_pos_err_m2 = 1e-4 * s;
    m.sq_ori_err_rad2 = 1e-6 * s;
    t.steps.push_back(m);
  }
  t.tracks_used = static_cast<std::uint64_t>(d.observations.size());
  t.updates = static_cast<std::uint64_t>(d.frames.size());
  return t;
}

TEST(MonteCarloRunner, ResultsDoNotDependOnTheThreadCount) {
  const StudyResult one = run_study_with(small_config(1), fake_run);
  for (const int threads : {2, 4}) {
    const StudyResult many = run_study_with(small_config(threads), fake_run);
    ASSERT_EQ(many.variants.size(), one.variants.size());
    for (std::size_t v = 0; v < one.variants.size(); ++v) {
      const VariantResult& x = one.variants[v];
      const VariantResult& y = many.variants[v];
      EXPECT_EQ(x.runs, 6);
      EXPECT_EQ(y.runs, 6);
      ASSERT_GE(x.steps.size(), 5U);
      ASSERT_EQ(y.steps.size(), x.steps.size());
      for (std::size_t k = 0; k < x.steps.size(); ++k) {
        ASSERT_EQ(x.steps[k].anees_pose, y.steps[k].anees_pose) << threads << " threads, step " << k;
        ASSERT_EQ(x.steps[k].rmse_pos_m, y.steps[k].rmse_pos_m) << threads << " threads, step " << k;
      }
      EXPECT_EQ(x.tracks_used, y.tracks_used);
      EXPECT_EQ(x.updates, y.updates);
      EXPECT_GT(x.tracks_used, 0U);
    }
  }
  // The two variants differ (the stand-in adds 0.1 per variant index): the runner kept them apart.
  EXPECT_NE(one.variants[0].anees_pose, one.variants[1].anees_pose);
}

TEST(MonteCarloRunner, EveryRunAndVariantRunsOnceAndProgressIsSerialised) {
  MonteCarloConfig cfg = small_config(3);
  std::mutex m;
  std::set<std::pair<double, std::size_t>> seen;  // (dataset fingerprint, variant)
  std::atomic<int> calls{0};
  int progress_calls = 0;  // plain int: the runner must serialise the callback (TSan checks)
  int last_done = 0;
  cfg.progress = [&](int done, int total) {
    ++progress_calls;
    EXPECT_EQ(total, 6);
    EXPECT_EQ(done, last_done + 1);
    last_done = done;
  };
  const StudyResult r = run_study_with(cfg, [&](const SimDataset& d, std::size_t v) {
    ++calls;
    {
      const std::lock_guard<std::mutex> lock(m);
      EXPECT_TRUE(seen.insert({d.initial_error.squaredNorm(), v}).second) << "a (run, variant) ran twice";
    }
    return fake_run(d, v);
  });
  EXPECT_EQ(calls.load(), 12);
  EXPECT_EQ(seen.size(), 12U);
  EXPECT_EQ(progress_calls, 6);
  EXPECT_EQ(last_done, 6);
  ASSERT_EQ(r.variants.size(), 2U);
}

TEST(MonteCarloRunner, AWorkersExceptionReachesTheCaller) {
  std::atomic<int> calls{0};
  const auto throwing = [&](const SimDataset& d, std::size_t v) {
    if (++calls == 3) throw std::runtime_error("stand-in failure");
    return fake_run(d, v);
  };
  EXPECT_THROW(run_study_with(small_config(2), throwing), std::runtime_error);
}

TEST(MonteCarloRunner, DivergedRunsAreExcludedAndNamed) {
  // Variant b diverges (a non-finite step) in every run; variant a never does.
  const StudyResult r = run_study_with(small_config(2), [](const SimDataset& d, std::size_t v) {
    RunTrace t = fake_run(d, v);
    if (v == 1) t.steps[3].nees_pose = std::nan("");
    return t;
  });
  const VariantResult* a = r.find("a");
  const VariantResult* b = r.find("b");
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(a->failed_runs, 0);
  EXPECT_EQ(a->runs, 6);
  EXPECT_TRUE(std::isfinite(a->anees_pose));
  EXPECT_EQ(b->failed_runs, 6);
  EXPECT_EQ(b->runs, 0);
  ASSERT_EQ(b->failures.size(), 6U);
  EXPECT_EQ(b->failures.front().rfind("run 0: ", 0), 0U) << b->failures.front();
}

}  // namespace
}  // namespace plv::sim
