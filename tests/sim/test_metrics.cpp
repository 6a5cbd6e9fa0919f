// NEES/RMSE computation and the filter-independent Monte-Carlo reduction.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "plv/sim/monte_carlo.hpp"
#include "plv/sim/pose_metrics.hpp"
#include "plv/sim/rng.hpp"

namespace plv::sim {
namespace {

TEST(SimMetrics, NeesOfAKnownError) {
  const Mat3 R = so3::Exp(Vec3(0.2, -0.1, 1.0));
  const Vec3 p(6.0, 1.0, 1.0);
  Vec6 sd;
  sd << 0.01, 0.02, 0.03, 0.1, 0.2, 0.3;
  const Mat6 P = sd.cwiseAbs2().asDiagonal();
  // Estimate with a standard-form error of (1 sigma on th_x, 2 sigma on p_z).
  const Mat3 R_est = so3::Exp(Vec3(-0.01, 0.0, 0.0)) * R;
  const Vec3 p_est = p - Vec3(0.0, 0.0, 0.6);
  const PoseMetrics m = evaluate_pose(ErrorForm::kStandard, R, p, R_est, p_est, P);
  EXPECT_NEAR(m.nees_ori, 1.0 / 3.0, 1e-9);
  EXPECT_NEAR(m.nees_pos, 4.0 / 3.0, 1e-9);
  EXPECT_NEAR(m.nees_pose, 5.0 / 6.0, 1e-9);
  EXPECT_NEAR(m.sq_ori_err_rad2, 1e-4, 1e-12);
  EXPECT_NEAR(m.sq_pos_err_m2, 0.36, 1e-12);
  EXPECT_TRUE(m.finite());
  // Invariant form: the same estimate has a different (rotation-coupled) position error.
  const PoseMetrics mi = evaluate_pose(ErrorForm::kRightInvariant, R, p, R_est, p_est, P);
  EXPECT_NEAR(mi.nees_ori, m.nees_ori, 1e-12);
  EXPECT_GT(std::abs(mi.nees_pos - m.nees_pos), 1e-3);
  EXPECT_DOUBLE_EQ(mi.sq_pos_err_m2, m.sq_pos_err_m2);
}

TEST(SimMetrics, NonPositiveDefiniteCovarianceGivesNaN) {
  Mat6 P = Mat6::Identity();
  P(4, 4) = 0.0;
  const PoseMetrics m =
      evaluate_pose(ErrorForm::kStandard, Mat3::Identity(), Vec3::Zero(), Mat3::Identity(), Vec3(0.0, 0.1, 0.0), P);
  EXPECT_TRUE(std::isnan(m.nees_pose));
  EXPECT_TRUE(std::isnan(m.nees_pos));
  EXPECT_FALSE(m.finite());
  EXPECT_NEAR(m.nees_ori, 0.0, 1e-15);
}

// Errors drawn from exactly the covariance the "filter" reports have ANEES ~ 1.
TEST(SimMetrics, GaussianErrorsAreConsistent) {
  Rng rng(4);
  Vec6 sd;
  sd << 0.01, 0.01, 0.02, 0.05, 0.07, 0.03;
  const Mat6 P = sd.cwiseAbs2().asDiagonal();
  double sum = 0.0;
  constexpr int kN = 5000;  // std of the mean: sqrt(2/6)/sqrt(kN) = 0.008
  for (int i = 0; i < kN; ++i) {
    Vec6 e;
    for (int j = 0; j < 6; ++j) e(j) = sd(j) * rng.normal();
    Mat3 R = Mat3::Identity();
    Vec3 p(6.0, 0.0, 1.0);
    // estimate = truth (-) e: retract the truth by -e.
    retract_rt(ErrorForm::kRightInvariant, -e.head<3>(), -e.tail<3>(), R, p);
    sum += evaluate_pose(ErrorForm::kRightInvariant, Mat3::Identity(), Vec3(6.0, 0.0, 1.0), R, p, P).nees_pose;
  }
  EXPECT_NEAR(sum / kN, 1.0, 0.03);
}

TEST(SimMonteCarlo, ReduceRunsAveragesOverRunsThenTime) {
  PoseMetrics a, b;
  a.nees_pose = 1.0;
  a.nees_ori = 2.0;
  a.nees_pos = 3.0;
  a.sq_pos_err_m2 = 0.01;
  a.sq_ori_err_rad2 = 1e-4;
  b.nees_pose = 3.0;
  b.nees_ori = 0.0;
  b.nees_pos = 1.0;
  b.sq_pos_err_m2 = 0.03;
  b.sq_ori_err_rad2 = 3e-4;
  std::vector<RunTrace> traces(3);
  traces[0].steps = {a, a};
  traces[1].steps = {b, a};
  traces[2].steps = {a};  // wrong length: excluded and counted as failed
  const VariantResult r = reduce_runs(Variant{"x", ErrorForm::kStandard}, traces, {0.1, 0.2});
  EXPECT_EQ(r.runs, 2);
  EXPECT_EQ(r.failed_runs, 1);
  ASSERT_EQ(r.steps.size(), 2U);
  EXPECT_DOUBLE_EQ(r.steps[0].anees_pose, 2.0);
  EXPECT_DOUBLE_EQ(r.steps[1].anees_pose, 1.0);
  EXPECT_DOUBLE_EQ(r.steps[0].anees_ori, 1.0);
  EXPECT_DOUBLE_EQ(r.steps[0].rmse_pos_m, std::sqrt(0.02));
  EXPECT_NEAR(r.steps[0].rmse_ori_deg, std::sqrt(2e-4) * 180.0 / 3.141592653589793, 1e-12);
  EXPECT_DOUBLE_EQ(r.anees_pose, 1.5);
  EXPECT_DOUBLE_EQ(r.anees_pose_min, 1.0);
  EXPECT_DOUBLE_EQ(r.anees_pose_max, 2.0);
  EXPECT_DOUBLE_EQ(r.rmse_position_m, std::sqrt((0.02 + 0.01) / 2.0));
  EXPECT_DOUBLE_EQ(r.steps[1].t_s, 0.2);
}

// A stand-in "filter" that reports metrics computed from the dataset's own noise: the study must give
// bit-identical results for any thread count and must hand every variant the same dataset.
TEST(SimMonteCarlo, ResultsDoNotDependOnTheThreadCount) {
  MonteCarloConfig cfg;
  cfg.sim.trajectory.loops = 1;
  cfg.sim.trajectory.loop_period_s = 2.0;  // short: 21 frames
  cfg.runs = 7;
  cfg.seed = 3;
  const auto fake = [](const SimDataset& d, std::size_t v) {
    RunTrace t;
    for (std::size_t k = 1; k < d.frames.size(); ++k) {
      const ImuSample& s = d.imu[static_cast<std::size_t>(d.frames[k].imu_index)];
      PoseMetrics m;
      m.nees_pose = s.gyro_rad_s.squaredNorm() + static_cast<double>(v);
      m.nees_ori = d.initial_error.squaredNorm();
      m.nees_pos =
          d.frames[k].obs_count > 0 ? d.observations[static_cast<std::size_t>(d.frames[k].obs_begin)].uv.x() : 0.0;
      m.sq_pos_err_m2 = s.accel_m_s2.squaredNorm();
      m.sq_ori_err_rad2 = 1e-6;
      t.steps.push_back(m);
    }
    return t;
  };
  cfg.threads = 1;
  const StudyResult r1 = run_study_with(cfg, fake);
  cfg.threads = 2;
  const StudyResult r2 = run_study_with(cfg, fake);
  cfg.threads = 5;
  const StudyResult r5 = run_study_with(cfg, fake);
  ASSERT_EQ(r1.variants.size(), 2U);
  EXPECT_EQ(r1.variants[0].variant.name, "msckf");
  EXPECT_EQ(r1.variants[1].variant.name, "iekf");
  for (const StudyResult* r : {&r2, &r5}) {
    for (std::size_t v = 0; v < 2; ++v) {
      const VariantResult& a = r1.variants[v];
      const VariantResult& b = r->variants[v];
      ASSERT_EQ(a.steps.size(), b.steps.size());
      EXPECT_EQ(a.runs, 7);
      for (std::size_t k = 0; k < a.steps.size(); ++k) {
        EXPECT_EQ(a.steps[k].anees_pose, b.steps[k].anees_pose);
        EXPECT_EQ(a.steps[k].anees_pos, b.steps[k].anees_pos);
        EXPECT_EQ(a.steps[k].rmse_pos_m, b.steps[k].rmse_pos_m);
      }
      EXPECT_EQ(a.anees_pose, b.anees_pose);
    }
  }
  // Same dataset for both variants: the fake adds exactly the variant index.
  EXPECT_NEAR(r1.variants[1].anees_pose - r1.variants[0].anees_pose, 1.0, 1e-12);
  EXPECT_EQ(r1.variants[0].anees_orientation, r1.variants[1].anees_orientation);
  EXPECT_EQ(r1.variants[0].steps.size(), 20U);
  EXPECT_EQ(r1.true_positions.size(), 21U);
  EXPECT_EQ(r1.landmarks.size(), 200U);
}

TEST(SimMonteCarlo, WorkerExceptionsPropagate) {
  MonteCarloConfig cfg;
  cfg.sim.trajectory.loops = 1;
  cfg.sim.trajectory.loop_period_s = 1.0;
  cfg.runs = 3;
  EXPECT_THROW(run_study_with(cfg, [](const SimDataset&, std::size_t) -> RunTrace { throw std::runtime_error("x"); }),
               std::runtime_error);
  cfg.runs = 0;
  EXPECT_THROW(run_study_with(cfg, [](const SimDataset&, std::size_t) { return RunTrace{}; }), std::invalid_argument);
}

TEST(SimMonteCarlo, VariantNames) {
  Variant v;
  ASSERT_TRUE(variant_from_name("msckf", v));
  EXPECT_EQ(v.form, ErrorForm::kStandard);
  ASSERT_TRUE(variant_from_name("iekf", v));
  EXPECT_EQ(v.form, ErrorForm::kRightInvariant);
  EXPECT_FALSE(variant_from_name("ekf", v));
}

}  // namespace
}  // namespace plv::sim
