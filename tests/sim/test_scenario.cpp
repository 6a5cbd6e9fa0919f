// Whole-run simulation: determinism, observation validity, initial-state sampling.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "plv/estimator/state.hpp"
#include "plv/sim/scenario.hpp"

namespace plv::sim {
namespace {

SimConfig one_loop() {
  SimConfig c;
  c.trajectory.loops = 1;
  return c;
}

bool same_imu(const ImuSample& a, const ImuSample& b) {
  return a.t_ns == b.t_ns && a.gyro_rad_s == b.gyro_rad_s && a.accel_m_s2 == b.accel_m_s2;
}

TEST(SimScenario, SameSeedAndRunGiveIdenticalMeasurements) {
  const SimConfig c = one_loop();
  const SimDataset a = simulate_run(c, 11, 3);
  const SimDataset b = simulate_run(c, 11, 3);
  ASSERT_EQ(a.imu.size(), b.imu.size());
  for (std::size_t i = 0; i < a.imu.size(); ++i) ASSERT_TRUE(same_imu(a.imu[i], b.imu[i])) << i;
  ASSERT_EQ(a.observations.size(), b.observations.size());
  for (std::size_t i = 0; i < a.observations.size(); ++i) {
    ASSERT_EQ(a.observations[i].track_id, b.observations[i].track_id);
    ASSERT_EQ(a.observations[i].uv, b.observations[i].uv);
  }
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t k = 0; k < a.frames.size(); ++k) {
    EXPECT_EQ(a.frames[k].obs_count, b.frames[k].obs_count);
    EXPECT_EQ(a.frames[k].truth.b_a, b.frames[k].truth.b_a);
  }
  EXPECT_EQ(a.initial_error, b.initial_error);
  EXPECT_EQ(a.landmarks, b.landmarks);
}

TEST(SimScenario, RunsShareTruthAndLandmarksButNotNoise) {
  const SimConfig c = one_loop();
  const SimDataset a = simulate_run(c, 11, 0);
  const SimDataset b = simulate_run(c, 11, 1);
  EXPECT_EQ(a.landmarks, b.landmarks);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t k = 0; k < a.frames.size(); ++k) {
    EXPECT_EQ(a.frames[k].truth.p_I_in_G, b.frames[k].truth.p_I_in_G);
    EXPECT_EQ(a.frames[k].obs_count, b.frames[k].obs_count);  // visibility uses the truth
  }
  EXPECT_NE(a.imu[5].gyro_rad_s, b.imu[5].gyro_rad_s);
  EXPECT_NE(a.observations[0].uv, b.observations[0].uv);
  EXPECT_NE(a.initial_error, b.initial_error);
  const SimDataset other_seed = simulate_run(c, 12, 0);
  EXPECT_NE(a.landmarks, other_seed.landmarks);
}

TEST(SimScenario, TimingAndSizes) {
  const SimConfig c;  // ten loops
  EXPECT_EQ(imu_sample_count(c), 25001);
  SimConfig shortened;
  shortened.trajectory.end_time_s = 0.5;
  EXPECT_EQ(imu_sample_count(shortened), 51);
  SimConfig c1 = one_loop();
  const SimDataset d = simulate_run(c1, 1, 0);
  ASSERT_EQ(d.imu.size(), 2501U);
  ASSERT_EQ(d.frames.size(), 251U);
  EXPECT_EQ(d.landmarks.size(), 200U);
  EXPECT_EQ(d.imu.front().t_ns, c1.t0_ns);
  for (std::size_t k = 0; k < d.frames.size(); ++k) {
    const SimFrame& f = d.frames[k];
    EXPECT_EQ(f.imu_index, static_cast<int>(10 * k));
    EXPECT_EQ(f.t_ns, d.imu[static_cast<std::size_t>(f.imu_index)].t_ns);  // camera on every 10th IMU sample
    EXPECT_EQ(f.truth.t_ns, f.t_ns);
  }
  EXPECT_EQ(d.truth0.p_I_in_G, d.frames[0].truth.p_I_in_G);
}

TEST(SimScenario, LandmarksOnTheTwoWalls) {
  const LandmarkConfig lc;
  const std::vector<Vec3> L = make_landmarks(lc, 5);
  ASSERT_EQ(L.size(), 200U);
  for (std::size_t j = 0; j < L.size(); ++j) {
    const double r = L[j].head<2>().norm();
    EXPECT_NEAR(r, j < 100 ? 5.0 : 7.0, 1e-12);
    EXPECT_GE(L[j].z(), lc.z_min_m);
    EXPECT_LE(L[j].z(), lc.z_max_m);
  }
}

// Every observation is of a visible landmark: noise-free reprojection inside the image, within range
// and in front; the noise is 1 px; track id = landmark index; enough points per frame.
TEST(SimScenario, ObservationsAreVisibleLandmarksWithPixelNoise) {
  SimConfig c = one_loop();
  const SimDataset d = simulate_run(c, 2, 0);
  double sum_sq = 0.0;
  std::size_t n = 0;
  for (const SimFrame& f : d.frames) {
    EXPECT_GE(f.obs_count, 20);
    Mat3 R_G_C;
    Vec3 p_C;
    camera_pose(c.camera.T_I_C, f.truth.R_G_I, f.truth.p_I_in_G, R_G_C, p_C);
    std::set<std::uint64_t> seen;
    const PointMeasurement* m = d.frame_obs(f);
    for (int i = 0; i < f.obs_count; ++i) {
      ASSERT_LT(m[i].track_id, d.landmarks.size());
      EXPECT_TRUE(seen.insert(m[i].track_id).second);
      const Vec3& pf = d.landmarks[m[i].track_id];
      const auto uv = project_if_visible(c.camera, R_G_C, p_C, pf);
      ASSERT_TRUE(uv.has_value());
      const Vec3 pc = R_G_C.transpose() * (pf - p_C);
      EXPECT_GT(pc.z(), 0.0);
      EXPECT_LE((pf - p_C).norm(), 20.0);
      sum_sq += (m[i].uv - *uv).squaredNorm();
      n += 2;
    }
    // Landmarks not reported are not visible.
    std::size_t visible = 0;
    for (const Vec3& pf : d.landmarks) visible += project_if_visible(c.camera, R_G_C, p_C, pf).has_value() ? 1 : 0;
    EXPECT_EQ(visible, static_cast<std::size_t>(f.obs_count));
  }
  EXPECT_NEAR(std::sqrt(sum_sq / static_cast<double>(n)) * 458.0, 1.0, 0.03);
}

TEST(SimScenario, InitialEstimateCarriesTheSampledErrorInEachForm) {
  const SimConfig c = one_loop();
  const SimDataset d = simulate_run(c, 3, 7);
  EXPECT_EQ(d.initial_error.segment<3>(idx::kPos), Vec3::Zero());  // position known exactly
  for (ErrorForm form : {ErrorForm::kStandard, ErrorForm::kRightInvariant}) {
    const ImuState x = perturbed_estimate(form, d.truth0, d.initial_error);
    const Vec<15> e = imu_error(form, d.truth0, x);
    EXPECT_LT((e - d.initial_error).norm(), 1e-12) << to_string(form);
  }
}

// The first-order map of a standard-form error into the right-invariant form (InitMode::kCommonEstimate).
TEST(SimScenario, CovarianceInFormMapsSmallErrors) {
  const SimConfig c = one_loop();
  const SimDataset d = simulate_run(c, 3, 1);
  const Vec<15> e = d.initial_error * 1e-2;  // small: second-order terms negligible
  const ImuState x = perturbed_estimate(ErrorForm::kStandard, d.truth0, e);
  const Vec<15> xi = imu_error(ErrorForm::kRightInvariant, d.truth0, x);
  Mat<15, 15> J = Mat<15, 15>::Identity();
  J.block<3, 3>(idx::kVel, idx::kTh) = so3::hat(x.v_I_in_G);
  J.block<3, 3>(idx::kPos, idx::kTh) = so3::hat(x.p_I_in_G);
  EXPECT_LT((xi - J * e).norm(), 1e-3 * (J * e).norm());
  const Mat<15, 15> P = c.prior.covariance();
  const Mat<15, 15> Pi = covariance_in_form(ErrorForm::kRightInvariant, P, x);
  EXPECT_LT((Pi - J * P * J.transpose()).norm(), 1e-15);
  EXPECT_EQ(covariance_in_form(ErrorForm::kStandard, P, x), P);
  // The invariant position variance is about (|p| th)^2 although the standard one is zero.
  EXPECT_GT(Pi(idx::kPos, idx::kPos) + Pi(idx::kPos + 1, idx::kPos + 1), 1e-4);
}

TEST(SimScenario, InitialErrorDistribution) {
  const InitialPrior prior;
  const Mat<15, 15> P0 = prior.covariance();
  EXPECT_DOUBLE_EQ(P0(0, 0), 0.008 * 0.008);
  EXPECT_DOUBLE_EQ(P0(3, 3), 0.0004 * 0.0004);
  EXPECT_DOUBLE_EQ(P0(6, 6), 0.0);
  EXPECT_DOUBLE_EQ(P0(9, 9), 0.01 * 0.01);
  EXPECT_DOUBLE_EQ(P0(12, 12), 0.003 * 0.003);
  Rng rng(9);
  Vec<15> sq = Vec<15>::Zero();
  constexpr int kN = 20000;
  for (int i = 0; i < kN; ++i) sq += sample_initial_error(prior, rng).cwiseAbs2();
  sq /= kN;
  for (int i = 0; i < 15; ++i) EXPECT_NEAR(sq(i), P0(i, i), 0.05 * P0(i, i) + 1e-300) << i;
}

}  // namespace
}  // namespace plv::sim
