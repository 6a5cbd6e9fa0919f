// Filter-level functional tests on the closed-form circle scenario: accuracy, covariance health,
// bad input handling, and both error forms on the same code path.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "circle_scenario.hpp"
#include "common/ref_math.hpp"  // symmetric_eigenvalues, compiled once in plv_test_math

namespace plv {
namespace {

// The robot's window, Filter<kRobotWindow>: its one instantiation (plv::filter) is shared, not compiled again here.
using RobotFilter = Filter<kRobotWindow>;

class FilterForms : public ::testing::TestWithParam<ErrorForm> {};

TEST_P(FilterForms, TracksTheCircleWithAHealthyCovariance) {
  const test::CircleScenario sc;
  auto f = std::make_unique<RobotFilter>(sc.config(GetParam()));
  double max_pos_err = 0.0;
  double final_err = 0.0, final_sigma = 0.0;
  int frames = 0;
  test::run_circle(sc, *f, 20.0, 7, [&](RobotFilter& filt, double t) {
    ++frames;
    const ImuState truth = sc.truth(t);
    final_err = (filt.imu().p_I_in_G - truth.p_I_in_G).norm();
    final_sigma = std::sqrt(filt.pose_covariance().template bottomRightCorner<3, 3>().trace());
    max_pos_err = std::max(max_pos_err, final_err);
    if (frames % 25 == 0) {
      const auto P = filt.covariance();
      EXPECT_LT((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_GT(test::symmetric_eigenvalues(P).minCoeff(), -1e-10) << "frame " << frames;
    }
  });
  EXPECT_EQ(frames, 400);
  // 20 m of travel along a weakly textured wall: a few decimetres of drift at most, and the error
  // stays inside the filter's own 3-sigma.
  EXPECT_LT(max_pos_err, 0.5);
  EXPECT_LT(final_err, 3.0 * final_sigma);
  EXPECT_GT(f->stats().tracks_used, 1000u);
  EXPECT_EQ(f->stats().update_failures, 0u);
  EXPECT_EQ(f->stats().imu_rejected_total(), 0u);
  EXPECT_EQ(f->num_clones(), RobotFilter::kWindow);
}

TEST_P(FilterForms, RejectsBadImuSamplesAndKeepsAValidState) {
  const test::CircleScenario sc;
  auto f = std::make_unique<RobotFilter>(sc.config(GetParam()));
  f->initialize(sc.truth(0.0), test::CircleScenario::initial_covariance());
  ImuSample s = sc.imu(0.0, nullptr);
  EXPECT_TRUE(f->add_imu(s));
  ImuSample nan = sc.imu(0.005, nullptr);
  nan.gyro_rad_s.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(f->add_imu(nan));
  ImuSample inf = sc.imu(0.005, nullptr);
  inf.accel_m_s2.z() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(f->add_imu(inf));
  EXPECT_TRUE(f->add_imu(sc.imu(0.005, nullptr)));
  EXPECT_FALSE(f->add_imu(sc.imu(0.004, nullptr)));  // backwards
  EXPECT_FALSE(f->add_imu(sc.imu(0.005, nullptr)));  // duplicate
  ImuSample big = sc.imu(0.010, nullptr);
  big.accel_m_s2.x() = 1e6;
  EXPECT_FALSE(f->add_imu(big));
  EXPECT_FALSE(f->add_imu(sc.imu(1.0, nullptr)));   // gap over 50 ms
  EXPECT_TRUE(f->add_imu(sc.imu(1.005, nullptr)));  // resumes after the reported gap
  const auto& st = f->stats();
  EXPECT_EQ(st.imu_rejected[static_cast<int>(ImuReject::kNonFinite)], 2u);
  EXPECT_EQ(st.imu_rejected[static_cast<int>(ImuReject::kNonMonotonic)], 2u);
  EXPECT_EQ(st.imu_rejected[static_cast<int>(ImuReject::kOutOfRange)], 1u);
  EXPECT_EQ(st.imu_rejected[static_cast<int>(ImuReject::kGap)], 1u);
  f->propagate_to(s_to_ns(1.005));
  EXPECT_TRUE(f->imu().p_I_in_G.allFinite());
  EXPECT_TRUE(f->imu_covariance().allFinite());
}

TEST_P(FilterForms, SamplesBeforeInitializationAreBoundedAndCounted) {
  const test::CircleScenario sc;
  auto f = std::make_unique<RobotFilter>(sc.config(GetParam()));
  constexpr int kBefore = RobotFilter::kImuBuffer + 476;
  for (int i = 0; i < kBefore; ++i) EXPECT_TRUE(f->add_imu(sc.imu(0.005 * i, nullptr)));
  EXPECT_EQ(f->stats().imu_rejected[static_cast<int>(ImuReject::kBufferFull)], 476u);
  EXPECT_EQ(f->stats().imu_accepted, static_cast<std::uint64_t>(kBefore));
  // initialize() discards them; the filter then runs from the new state as usual.
  const double t0 = 0.005 * kBefore;
  f->initialize(sc.truth(t0), test::CircleScenario::initial_covariance());
  for (int i = 0; i <= 20; ++i) EXPECT_TRUE(f->add_imu(sc.imu(t0 + 0.005 * i, nullptr)));
  f->propagate_to(s_to_ns(t0 + 0.1));
  EXPECT_LT((f->imu().p_I_in_G - sc.truth(t0 + 0.1).p_I_in_G).norm(), 1e-3);
}

TEST_P(FilterForms, RejectsBadFramesAndObservations) {
  const test::CircleScenario sc;
  auto f = std::make_unique<RobotFilter>(sc.config(GetParam()));
  std::vector<PointObservation> obs;
  EXPECT_FALSE(f->add_frame(0, obs.data(), 0).accepted);  // not initialised
  f->initialize(sc.truth(0.0), test::CircleScenario::initial_covariance());
  for (int k = 0; k <= 20; ++k) f->add_imu(sc.imu(k / 200.0, nullptr));
  sc.observe(0.1, nullptr, obs);
  ASSERT_GT(obs.size(), 5u);
  obs[0].uv.x() = std::numeric_limits<double>::quiet_NaN();
  obs.push_back(obs[1]);  // duplicate id in one frame
  EXPECT_TRUE(f->add_frame(s_to_ns(0.1), obs.data(), static_cast<int>(obs.size())).accepted);
  EXPECT_FALSE(f->add_frame(s_to_ns(0.05), obs.data(), 0).accepted);  // time backwards
  EXPECT_FALSE(f->add_frame(s_to_ns(0.1), obs.data(), 0).accepted);   // same time again
  const auto& st = f->stats();
  EXPECT_EQ(st.obs_rejected[static_cast<int>(ObsReject::kNonFinite)], 1u);
  EXPECT_EQ(st.obs_rejected[static_cast<int>(ObsReject::kDuplicate)], 1u);
  EXPECT_EQ(st.frames_rejected[static_cast<int>(FrameReject::kTimeBackwards)], 2u);
  EXPECT_EQ(st.frames_rejected[static_cast<int>(FrameReject::kNotInitialized)], 1u);
}

TEST_P(FilterForms, DegenerateTracksAreRejectedWithAReason) {
  // A standing camera cannot triangulate: every finished track is rejected for low parallax.
  test::CircleScenario sc;
  sc.speed = 0.0;
  sc.yaw_rate = 1e-9;
  auto f = std::make_unique<RobotFilter>(sc.config(GetParam()));
  f->initialize(sc.truth(0.0), test::CircleScenario::initial_covariance());
  std::vector<PointObservation> obs;
  for (int k = 0; k <= 400; ++k) {
    ImuSample s = sc.imu(k / 200.0, nullptr);
    s.accel_m_s2 = Vec3(0, 0, 9.81);
    f->add_imu(s);
    if (k > 0 && k % 10 == 0) {
      sc.observe(k / 200.0, nullptr, obs);
      f->add_frame(s_to_ns(k / 200.0), obs.data(), static_cast<int>(obs.size()));
    }
  }
  const auto& st = f->stats();
  EXPECT_EQ(st.tracks_used, 0u);
  EXPECT_GT(st.tracks_geometry[static_cast<int>(TriangulationStatus::kLowParallax)], 0u);
  EXPECT_TRUE(f->imu().p_I_in_G.allFinite());
}

TEST_P(FilterForms, LinesAndVanishingPointsAreUsed) {
  // The same run with lines (PL-) and with lines and VPs (PLV-): lines are triangulated and fused,
  // VP rows are added only when asked for, and the estimate stays healthy.
  const test::CircleScenario sc;
  for (const bool vps : {false, true}) {
    FilterConfig cfg = sc.config(GetParam());
    cfg.use_lines = true;
    cfg.use_vps = vps;
    auto f = std::make_unique<RobotFilter>(cfg);
    double final_err = 0.0, final_sigma = 0.0;
    test::run_circle(sc, *f, 20.0, 7, [&](RobotFilter& filt, double t) {
      final_err = (filt.imu().p_I_in_G - sc.truth(t).p_I_in_G).norm();
      final_sigma = std::sqrt(filt.pose_covariance().template bottomRightCorner<3, 3>().trace());
    });
    const auto& st = f->stats();
    EXPECT_GT(st.lines_used, 50u) << "vps " << vps;
    EXPECT_LT(st.lines_chi2, st.lines_used / 5 + 5) << "vps " << vps;
    if (vps) {
      EXPECT_GT(st.vp_rows, 200u);
    } else {
      EXPECT_EQ(st.vp_rows, 0u);
    }
    EXPECT_EQ(st.update_failures, 0u);
    EXPECT_LT(final_err, 3.0 * final_sigma) << "vps " << vps;
    EXPECT_LT(final_err, 0.5) << "vps " << vps;
  }
}

TEST_P(FilterForms, LineWithAWrongVanishingPointIsUsedWithoutIt) {
  // Every third line's VP is replaced by one 10 degrees off its direction (the front end assigned the
  // line to the wrong VP, or the VP is off): those tracks fail the gate with their VP rows and are
  // used once more without them (counted in lines_vp_dropped), so lines are not lost to bad VPs.
  const test::CircleScenario sc;
  FilterConfig cfg = sc.config(GetParam());
  cfg.use_lines = true;
  cfg.use_vps = true;
  auto f = std::make_unique<RobotFilter>(cfg);
  sim::Rng rng(11);
  f->initialize(sc.truth(0.0), test::CircleScenario::initial_covariance());
  const int imu_per_cam = static_cast<int>(std::lround(sc.imu_rate / sc.cam_rate));
  std::vector<PointObservation> obs;
  std::vector<LineObservation> lobs;
  const Mat3 R_off = so3::Exp(Vec3(10.0 * kDegToRad, 0.0, 0.0));
  int corrupted = 0;
  for (int k = 0; k <= static_cast<int>(20.0 * sc.imu_rate); ++k) {
    const double t = k / sc.imu_rate;
    f->add_imu(sc.imu(t, &rng));
    if (k == 0 || k % imu_per_cam != 0) continue;
    const int n = sc.observe(t, &rng, obs);
    const int nl = sc.observe_lines(t, &rng, lobs);
    for (int i = 0; i < nl; ++i) {
      LineObservation& o = lobs[static_cast<std::size_t>(i)];
      if (!o.has_vp || o.track_id % 3 != 0) continue;
      const Vec3 d = R_off * Vec3(o.vp_uv.x(), o.vp_uv.y(), 1.0);
      o.vp_uv = d.head<2>() / d.z();
      ++corrupted;
    }
    f->add_frame(s_to_ns(t), obs.data(), n, lobs.data(), nl);
  }
  const auto& st = f->stats();
  ASSERT_GT(corrupted, 200);
  EXPECT_GT(st.lines_vp_dropped, 10u);
  EXPECT_GT(st.lines_used, 50u);
  EXPECT_LT(st.lines_chi2, st.lines_used / 5 + 5);
  EXPECT_GT(st.vp_rows, 200u);  // the lines with good VPs keep them
  EXPECT_LT((f->imu().p_I_in_G - sc.truth(20.0).p_I_in_G).norm(), 0.5);
}

INSTANTIATE_TEST_SUITE_P(BothForms, FilterForms, ::testing::Values(ErrorForm::kRightInvariant, ErrorForm::kStandard));

}  // namespace
}  // namespace plv
