// The dynamic initializer refuses degenerate windows with their reason, counts bad input, survives
// garbage, and initializes on a later window after a refusal (docs/init.md, "Refusals").
#include <gtest/gtest.h>

#include <cmath>

#include "dynamic_init_test_util.hpp"

namespace plv {
namespace {

using init::DynamicInitializer;
using init::DynamicInitStatus;

init::DynamicInitResult run(const test::WindowSpec& spec) {
  const test::SimWindow w = test::simulate_window(spec);
  auto di = std::make_unique<DynamicInitializer>(w.filter);
  test::feed(*di, w, w.frame_t.back());
  return di->try_initialize(w.frame_t.back());
}

void print(const char* what, const init::DynamicInitResult& r) {
  const auto& d = r.diag;
  std::printf(
      "%s: %s  (tracks %d, parallax %.4f / raw %.4f / min %.4f rad, rotation %.3f rad, excitation %.4f m/s2 "
      "chi2 %.1f / %.1f, sigma_v %.3f)\n",
      what, init::to_string(r.status), d.tracks, d.parallax_rad, d.raw_parallax_rad, d.min_parallax_rad, d.rotation_rad,
      d.excitation_m_s2, d.excitation_chi2, d.excitation_chi2_bound, d.sigma_velocity_m_s);
}

class Seeds : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(Seeds, ConstantVelocityIsRefusedForNoExcitation) {
  test::WindowSpec spec;
  spec.motion = test::Motion::kConstantVelocity;
  spec.seed = GetParam();
  const auto r = run(spec);
  print("constant velocity", r);
  EXPECT_EQ(r.status, DynamicInitStatus::kNoExcitation);
}

TEST_P(Seeds, PureRotationIsRefused) {
  test::WindowSpec spec;
  spec.motion = test::Motion::kPureRotation;
  spec.seed = GetParam();
  const auto r = run(spec);
  print("pure rotation", r);
  EXPECT_EQ(r.status, DynamicInitStatus::kPureRotation);
  EXPECT_GT(r.diag.raw_parallax_rad, r.diag.min_parallax_rad);
}

/// MH_05's gyro bias (ground truth at the clip's start): 0.08 rad/s about z, 0.12 rad over the window.
const Vec3 kEurocGyroBias(-0.0018, 0.0209, 0.0769);

TEST_P(Seeds, PureRotationWithABiasedGyroIsRefused) {
  test::WindowSpec spec;
  spec.motion = test::Motion::kPureRotation;
  spec.seed = GetParam();
  spec.gyro_bias_offset = kEurocGyroBias;
  const auto r = run(spec);
  print("pure rotation, biased gyro", r);
  EXPECT_EQ(r.status, DynamicInitStatus::kPureRotation);
  EXPECT_LE(r.diag.rotation_only_chi2, r.diag.rotation_only_chi2_bound);
}

TEST_P(Seeds, SlowTranslationWithABiasedGyroInitializes) {
  // MH_05's take-off: 0.1-0.2 m/s accelerating to 0.35-0.55 m/s (0.3-0.5 m over the window) with scene
  // depths of 6-11 m and a 0.08 rad/s gyro bias. A fitted constant bias absorbs the common part of the
  // translational flow, so the median angle the rotation leaves is under the two-view bound (the old test's
  // "pure rotation"); the rotation-only model does not fit the tracks, and the triangulation gives depths
  // to better than 10 %.
  test::WindowSpec spec;
  spec.motion = test::Motion::kSlowTranslation;
  spec.seed = GetParam();
  spec.gyro_bias_offset = kEurocGyroBias;
  spec.min_depth_m = 6.0;
  spec.max_depth_m = 11.0;
  spec.duration_s = 1.5;
  const test::SimWindow w = test::simulate_window(spec);
  auto di = std::make_unique<DynamicInitializer>(w.filter);
  test::feed(*di, w, w.frame_t.back());
  const auto r = di->try_initialize(w.frame_t.back());
  print("slow translation, biased gyro", r);
  const auto& d = r.diag;
  std::printf(
      "  rotation-only chi2 %.0f / %.0f (%d tracks gated), compensated %.4f rad, triangulation %.4f rad, depth "
      "sigma %.3f (bound %.3f); refined: %d tracks, %d outliers, chi2 %.0f / %.0f\n",
      d.rotation_only_chi2, d.rotation_only_chi2_bound, d.rotation_only_outliers, d.compensated_parallax_rad,
      d.parallax_rad, d.depth_rel_sigma, d.max_depth_rel_sigma, d.tracks, d.outlier_tracks, d.chi2, d.chi2_bound);
  ASSERT_EQ(r.status, DynamicInitStatus::kOk);
  EXPECT_LT(d.compensated_parallax_rad, d.min_parallax_rad);
  EXPECT_LE(d.depth_rel_sigma, d.max_depth_rel_sigma);
  const std::size_t k0 = test::frame_index(w, r.t_first_ns), k = w.frame_t.size() - 1;
  const ImuState truth = test::truth_in_gauge(w, k0, k, r.yaw_axis, 0.0);
  const Vec3 up_true = truth.R_G_I.transpose() * Vec3::UnitZ(), up_est = r.x0.R_G_I.transpose() * Vec3::UnitZ();
  const double tilt = std::atan2(up_true.cross(up_est).norm(), up_true.dot(up_est));
  const double dv = (r.x0.v_I_in_G - truth.v_I_in_G).norm(), dbg = (r.x0.b_g - truth.b_g).norm();
  std::printf("  tilt %.3f deg (s %.3f), |dv| %.4f m/s (s %.4f), b_g %.5f rad/s (s %.5f)\n", tilt * 180.0 / M_PI,
              d.sigma_tilt_rad * 180.0 / M_PI, dv, d.sigma_velocity_m_s, dbg, d.sigma_gyro_bias_rad_s);
  // The accuracy test's bounds (test_dynamic_init.cpp): 5 sigma of P0 and 3 deg, 0.1 m/s, 0.003 rad/s.
  EXPECT_LT(tilt, 5.0 * d.sigma_tilt_rad);
  EXPECT_LT(dv, 5.0 * d.sigma_velocity_m_s);
  EXPECT_LT(dbg, 5.0 * d.sigma_gyro_bias_rad_s);
  EXPECT_LT(tilt, 3.0 * M_PI / 180.0);
  EXPECT_LT(dv, 0.1);
  EXPECT_LT(dbg, 0.003);
}

TEST_P(Seeds, StaticPlatformIsRefusedForLowParallax) {
  test::WindowSpec spec;
  spec.motion = test::Motion::kStatic;
  spec.seed = GetParam();
  const auto r = run(spec);
  print("static", r);
  EXPECT_EQ(r.status, DynamicInitStatus::kLowParallax);
}

TEST_P(Seeds, TooFewTracksIsRefused) {
  test::WindowSpec spec;
  spec.seed = GetParam();
  spec.landmarks_per_view = 5;  // 15 landmarks < min_tracks = 20
  const auto r = run(spec);
  print("few tracks", r);
  EXPECT_EQ(r.status, DynamicInitStatus::kTooFewTracks);
}

INSTANTIATE_TEST_SUITE_P(ThreeSeeds, Seeds, ::testing::Values(11u, 12u, 13u));

TEST(DynamicInitRefusals, NotEnoughDataBeforeTheWindowIsCovered) {
  test::WindowSpec spec;
  const test::SimWindow w = test::simulate_window(spec);
  auto di = std::make_unique<DynamicInitializer>(w.filter);
  EXPECT_EQ(di->try_initialize(w.frame_t.back()).status, DynamicInitStatus::kNotEnoughData);  // nothing yet
  test::feed(*di, w, w.frame_t[20]);                                                          // 1.0 s < W = 1.5 s
  EXPECT_EQ(di->try_initialize(w.frame_t[20]).status, DynamicInitStatus::kNotEnoughData);
  // Frames but no IMU.
  auto di2 = std::make_unique<DynamicInitializer>(w.filter);
  for (std::size_t k = 0; k < w.frame_t.size(); ++k) {
    di2->add_frame(w.frame_t[k], w.obs[k].data(), static_cast<int>(w.obs[k].size()));
  }
  EXPECT_EQ(di2->try_initialize(w.frame_t.back()).status, DynamicInitStatus::kNotEnoughData);
}

TEST(DynamicInitRefusals, RefusedWhileStaticThenInitializesOnceMoving) {
  // At rest for 1.6 s, then the motion ramps in (smoothly, over 0.5 s), tried at every frame like the engine:
  // the windows at rest are refused for their parallax or excitation, a window after the start initializes.
  test::WindowSpec spec;
  spec.duration_s = 3.6;
  spec.start_s = 1.6;
  const test::SimWindow w = test::simulate_window(spec);
  auto di = std::make_unique<DynamicInitializer>(w.filter);
  std::size_t j = 0;
  int tries = 0;
  bool refused_static = false, initialized = false;
  double t_init = 0.0;
  for (std::size_t k = 0; k < w.frame_t.size(); ++k) {
    const TimeNs t = w.frame_t[k];
    test::feed_frame(*di, w, k, j);
    const auto r = di->try_initialize(t);
    const double t_s = ns_to_s(t - w.frame_t[0]);
    if (r.status != DynamicInitStatus::kNotEnoughData) ++tries;
    if (t_s <= spec.start_s) {  // refused for what a platform at rest lacks: parallax or excitation
      const bool at_rest = r.status == DynamicInitStatus::kLowParallax || r.status == DynamicInitStatus::kNoExcitation;
      EXPECT_TRUE(at_rest || r.status == DynamicInitStatus::kNotEnoughData)
          << "at rest, " << t_s << " s: " << init::to_string(r.status);
      refused_static = refused_static || at_rest;
    }
    if (r.status == DynamicInitStatus::kOk) {
      initialized = true;
      t_init = t_s - spec.start_s;
      // The start is right to the noise: tilt and velocity against the truth in the estimate's yaw gauge.
      const std::size_t k0 = test::frame_index(w, r.t_first_ns);
      const ImuState truth = test::truth_in_gauge(w, k0, k, r.yaw_axis, 0.0);
      const Vec3 up_true = truth.R_G_I.transpose() * Vec3::UnitZ(), up = r.x0.R_G_I.transpose() * Vec3::UnitZ();
      const double tilt = std::atan2(up_true.cross(up).norm(), up_true.dot(up));
      const double dv = (r.x0.v_I_in_G - truth.v_I_in_G).norm();
      std::printf("tilt %.3f deg (sigma %.3f), velocity %.3f m/s off by %.4f (sigma %.4f)\n", tilt * 180.0 / M_PI,
                  r.diag.sigma_tilt_rad * 180.0 / M_PI, truth.v_I_in_G.norm(), dv, r.diag.sigma_velocity_m_s);
      EXPECT_LT(tilt, 5.0 * r.diag.sigma_tilt_rad);
      EXPECT_LT(dv, 5.0 * r.diag.sigma_velocity_m_s);
      break;
    }
  }
  std::printf("initialized %.2f s after the motion began (%d tries)\n", t_init, tries);
  EXPECT_TRUE(refused_static);
  EXPECT_TRUE(initialized);
  EXPECT_GT(t_init, 0.0);
}

TEST(DynamicInitRefusals, AWindowOverTwoUnrelatedMotionsIsRefusedForItsResidualsAndALaterOneInitializes) {
  // One clock, two simulations: a static one's data up to 1.6 s, a moving one's after it (the track ids of
  // both are the same numbers). The window over the switch fits no single motion: the per-track gate rejects
  // more than max_outlier_fraction of the tracks and the window is refused for its residuals. The first
  // window wholly after the switch initializes (a refusal in the refinement leaves nothing behind).
  test::WindowSpec spec;
  spec.duration_s = 3.6;
  test::WindowSpec still_spec = spec;
  still_spec.motion = test::Motion::kStatic;
  const test::SimWindow still = test::simulate_window(still_spec);
  const test::SimWindow moving = test::simulate_window(spec);
  auto di = std::make_unique<DynamicInitializer>(moving.filter);
  const TimeNs t_switch = still.frame_t[32];
  const std::size_t k_try = 45;    // the window (1.5 s, 30 frames) from frame 15 to 45 straddles frame 32
  const std::size_t k_after = 63;  // the window from frame 33 to 63: wholly after the switch
  ASSERT_GT(still.frame_t.size(), k_after);
  std::size_t j = 0;
  for (std::size_t k = 0; k <= k_after; ++k) {
    const TimeNs t = still.frame_t[k];  // the moving simulation's frames have the same times
    test::feed_frame(*di, t <= t_switch ? still : moving, k, j);
    if (k == k_try) {
      const auto r = di->try_initialize(t);
      std::printf("%s: %d of %d tracks outliers\n", init::to_string(r.status), r.diag.outlier_tracks,
                  r.diag.candidate_tracks);
      EXPECT_EQ(r.status, DynamicInitStatus::kLargeResidual) << init::to_string(r.status);
      EXPECT_GT(r.diag.outlier_tracks, di->config().max_outlier_fraction * r.diag.candidate_tracks);
    }
  }
  const auto r = di->try_initialize(still.frame_t[k_after]);
  EXPECT_EQ(r.status, DynamicInitStatus::kOk) << init::to_string(r.status);
}

TEST(DynamicInitInput, BadInputIsCountedNotUsed) {
  test::WindowSpec spec;
  const test::SimWindow w = test::simulate_window(spec);
  auto di = std::make_unique<DynamicInitializer>(w.filter);
  const double nan = std::nan("");
  ImuSample bad = w.imu[0];
  bad.gyro_rad_s.x() = nan;
  di->add_imu(bad);
  di->add_imu(w.imu[1]);
  di->add_imu(w.imu[0]);  // not after the newest
  EXPECT_EQ(di->input_stats().imu_non_finite, 1u);
  EXPECT_EQ(di->input_stats().imu_not_increasing, 1u);
  EXPECT_EQ(di->input_stats().imu_accepted, 1u);
  std::vector<PointObservation> obs = {
      {1, Vec2(0.1, 0.1)}, {1, Vec2(0.2, 0.1)}, {2, Vec2(nan, 0.0)}, {3, Vec2(1e6, 0.0)}, {4, Vec2(0.0, 0.0)}};
  EXPECT_EQ(di->add_frame(w.frame_t[1], obs.data(), static_cast<int>(obs.size())), 2);
  EXPECT_EQ(di->add_frame(w.frame_t[0], obs.data(), static_cast<int>(obs.size())), 0);  // time backwards
  EXPECT_EQ(di->add_frame(w.frame_t[2], nullptr, 3), 0);
  const auto& st = di->input_stats();
  EXPECT_EQ(st.obs_duplicate, 1u);
  EXPECT_EQ(st.obs_invalid, 2u);
  EXPECT_EQ(st.frames_not_increasing, 1u);
  EXPECT_EQ(st.frames_accepted, 2u);
  std::vector<PointObservation> many(DynamicInitializer::kMaxObsPerFrame + 5);
  for (std::size_t i = 0; i < many.size(); ++i) many[i] = {i, Vec2(0.001 * static_cast<double>(i), 0.0)};
  EXPECT_EQ(di->add_frame(w.frame_t[3], many.data(), static_cast<int>(many.size())),
            DynamicInitializer::kMaxObsPerFrame);
  EXPECT_EQ(di->input_stats().obs_overflow, 5u);
}

TEST(DynamicInitInput, GarbageWindowsAreRefusedWithoutCrashing) {
  // Random observations (ids from a small pool, coordinates anywhere plausible) and random IMU data;
  // also truncated windows of a good sequence: never kOk on garbage, never a non-finite result.
  sim::Rng rng(99);
  const test::SimWindow w = test::simulate_window(test::WindowSpec{});
  for (int trial = 0; trial < 20; ++trial) {
    auto di = std::make_unique<DynamicInitializer>(w.filter);
    for (std::size_t k = 0; k < w.frame_t.size(); ++k) {
      for (int s = 0; s < 10; ++s) {
        ImuSample imu;
        imu.t_ns = w.frame_t[k] - 50'000'000 + s * 5'000'000;
        imu.gyro_rad_s = Vec3(rng.normal(), rng.normal(), rng.normal()) * (trial % 2 ? 5.0 : 0.1);
        imu.accel_m_s2 = Vec3(rng.normal(), rng.normal(), rng.normal()) * (trial % 3 ? 20.0 : 1.0);
        di->add_imu(imu);
      }
      std::vector<PointObservation> obs;
      for (int i = 0; i < 150; ++i) {
        obs.push_back({static_cast<std::uint64_t>(rng.uniform(0.0, 200.0)),
                       Vec2(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0))});
      }
      di->add_frame(w.frame_t[k], obs.data(), static_cast<int>(obs.size()));
    }
    const auto r = di->try_initialize(w.frame_t.back());
    EXPECT_NE(r.status, DynamicInitStatus::kOk) << trial;
    EXPECT_TRUE(r.P0.allFinite());
  }
  // Good frames, wrong IMU (accelerometer scaled by 2: the metric disagrees with gravity).
  test::SimWindow bad = w;
  for (auto& s : bad.imu) s.accel_m_s2 *= 2.0;
  auto di = std::make_unique<DynamicInitializer>(bad.filter);
  test::feed(*di, bad, bad.frame_t.back());
  const auto r = di->try_initialize(bad.frame_t.back());
  std::printf("accelerometer x2: %s (scale %.3f, chi2 %.1f / %.1f)\n", init::to_string(r.status), r.diag.scale,
              r.diag.chi2, r.diag.chi2_bound);
  EXPECT_NE(r.status, DynamicInitStatus::kOk);
}

}  // namespace
}  // namespace plv
