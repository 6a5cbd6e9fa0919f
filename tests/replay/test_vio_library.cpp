// core/vio's interface without a dataset: make_vio_engine refuses what it cannot run (unknown variant, a
// ground-truth start without ground truth), filter_config derives the filter's noise and sigmas from the
// Calibration (the bias walks x10 of docs/replay.md, pixel sigmas 1 px / focal), and apps/common's
// calibration_of copies an EurocSequence's calibration field by field; the health input counts the tracks
// whose triangulation contradicts the filter's poses, not the uninformative ones.
#include <gtest/gtest.h>

#include "plv/app/euroc_vio.hpp"
#include "plv/estimator/line_triangulation.hpp"
#include "plv/vio/engine.hpp"
#include "plv/vio/engine_health.hpp"
#include "plv/vio/variant.hpp"
#include "plv/vio/vio_config.hpp"

namespace {

plv::vio::Calibration test_calibration() {
  plv::vio::Calibration c;
  c.cam.width = 752;
  c.cam.height = 480;
  c.cam.fx = 458.0;
  c.cam.fy = 457.0;
  c.cam.cx = 367.0;
  c.cam.cy = 248.0;
  c.cam.R_I_C = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  c.cam.p_C_in_I = Eigen::Vector3d(-0.02, 0.06, 0.01);
  c.imu_noise.gyro_noise_density = 1.7e-4;
  c.imu_noise.gyro_random_walk = 1.9e-5;
  c.imu_noise.accel_noise_density = 2.0e-3;
  c.imu_noise.accel_random_walk = 3.0e-3;
  c.imu_rate_hz = 200.0;
  return c;
}

TEST(VioLibrary, EngineRefusesUnknownVariantAndGroundTruthStartWithoutGroundTruth) {
  const plv::vio::Calibration c = test_calibration();
  plv::vio::EngineOptions o;
  o.max_frames = 4;
  o.variant = "plv-ekf";
  EXPECT_EQ(plv::vio::make_vio_engine(c, o), nullptr);
  o.variant = "plv-iekf";
  o.init = plv::vio::InitMethod::kGroundTruth;
  EXPECT_EQ(plv::vio::make_vio_engine(c, o), nullptr);  // no ground_truth.state_at
  o.ground_truth.state_at = [](std::int64_t, plv::ImuState*) { return false; };
  EXPECT_NE(plv::vio::make_vio_engine(c, o), nullptr);
  o.init = plv::vio::InitMethod::kStatic;
  o.ground_truth = {};
  const auto e = plv::vio::make_vio_engine(c, o);
  ASSERT_NE(e, nullptr);
  EXPECT_FALSE(e->started());
  EXPECT_TRUE(e->trajectory().empty());
  EXPECT_EQ(e->counters().init, plv::vio::InitMethod::kStatic);
}

TEST(VioLibrary, FilterConfigFromCalibration) {
  const plv::vio::Calibration c = test_calibration();
  plv::vio::Variant v;
  ASSERT_TRUE(plv::vio::variant_from_name("pl-msckf", v));
  const plv::FilterConfig f = plv::vio::filter_config(c, v);
  EXPECT_EQ(f.error_form, plv::ErrorForm::kStandard);
  EXPECT_TRUE(f.use_lines);
  EXPECT_FALSE(f.use_vps);
  EXPECT_EQ(f.imu_noise.gyro_noise_density, c.imu_noise.gyro_noise_density);
  EXPECT_EQ(f.imu_noise.accel_noise_density, c.imu_noise.accel_noise_density);
  EXPECT_DOUBLE_EQ(f.imu_noise.gyro_random_walk, 10.0 * c.imu_noise.gyro_random_walk);
  EXPECT_DOUBLE_EQ(f.imu_noise.accel_random_walk, 10.0 * c.imu_noise.accel_random_walk);
  EXPECT_EQ(f.T_I_C.R_I_C, c.cam.R_I_C);
  EXPECT_EQ(f.T_I_C.p_C_in_I, c.cam.p_C_in_I);
  EXPECT_DOUBLE_EQ(f.pixel_sigma_norm, 1.0 / 457.5);
  EXPECT_DOUBLE_EQ(f.vp_sigma_norm, 2.0 / 457.5);
  const plv::frontend::FrontendConfig fc = plv::vio::frontend_config(v);
  EXPECT_TRUE(fc.enable_lines);
  EXPECT_FALSE(fc.enable_vps);
}

TEST(VioLibrary, VariantNamesAreTheKnownOnes) {
  ASSERT_EQ(plv::vio::variant_names().size(), 6u);
  for (const std::string& n : plv::vio::variant_names()) EXPECT_TRUE(plv::vio::known_variant(n)) << n;
  EXPECT_FALSE(plv::vio::known_variant(""));
  EXPECT_FALSE(plv::vio::known_variant("lv-iekf"));
}

TEST(VioLibrary, CalibrationOfAnEurocSequenceCopiesEveryField) {
  plv::drivers::euroc::EurocSequence seq;
  const plv::vio::Calibration ref = test_calibration();
  seq.cam = ref.cam;
  seq.imu_calib.gyro_noise_density = ref.imu_noise.gyro_noise_density;
  seq.imu_calib.gyro_random_walk = ref.imu_noise.gyro_random_walk;
  seq.imu_calib.accel_noise_density = ref.imu_noise.accel_noise_density;
  seq.imu_calib.accel_random_walk = ref.imu_noise.accel_random_walk;
  seq.imu_calib.rate_hz = ref.imu_rate_hz;
  const plv::vio::Calibration c = plv::replay::calibration_of(seq);
  EXPECT_EQ(c.cam.fx, ref.cam.fx);
  EXPECT_EQ(c.cam.R_I_C, ref.cam.R_I_C);
  EXPECT_EQ(c.cam.p_C_in_I, ref.cam.p_C_in_I);
  EXPECT_EQ(c.imu_noise.gyro_noise_density, ref.imu_noise.gyro_noise_density);
  EXPECT_EQ(c.imu_noise.gyro_random_walk, ref.imu_noise.gyro_random_walk);
  EXPECT_EQ(c.imu_noise.accel_noise_density, ref.imu_noise.accel_noise_density);
  EXPECT_EQ(c.imu_noise.accel_random_walk, ref.imu_noise.accel_random_walk);
  EXPECT_EQ(c.imu_rate_hz, ref.imu_rate_hz);
  // No ground truth: the state is never found and the front end's bias stays zero.
  const plv::vio::GroundTruth g = plv::replay::ground_truth_of(seq);
  plv::ImuState x;
  EXPECT_FALSE(g.state_at(0, &x));
  EXPECT_EQ(g.frontend_gyro_bias, plv::Vec3::Zero());
}

TEST(VioLibrary, ContradictingTracksAreBehindOutOfRangeOrLargeResidualSinceTheLastCount) {
  plv::FilterStats st;
  std::array<std::uint64_t, 8> seen_p{}, seen_l{};
  auto at = [](auto status) { return static_cast<std::size_t>(status); };
  using plv::LineTriangulationStatus;
  using plv::TriangulationStatus;
  st.tracks_geometry[at(TriangulationStatus::kLowParallax)] = 50;  // no information: not a contradiction
  st.tracks_geometry[at(TriangulationStatus::kIllConditioned)] = 4;
  st.tracks_geometry[at(TriangulationStatus::kRankDeficient)] = 3;
  st.tracks_geometry[at(TriangulationStatus::kBehindCamera)] = 2;
  st.tracks_geometry[at(TriangulationStatus::kOutOfRange)] = 3;
  st.tracks_geometry[at(TriangulationStatus::kLargeResidual)] = 5;
  st.lines_geometry[at(LineTriangulationStatus::kSmallParallax)] = 9;
  st.lines_geometry[at(LineTriangulationStatus::kThroughCameraCentre)] = 2;
  st.lines_geometry[at(LineTriangulationStatus::kBehindCamera)] = 1;
  st.lines_geometry[at(LineTriangulationStatus::kLargeResidual)] = 1;
  EXPECT_EQ(plv::vio::contradicting_tracks(st, &seen_p, &seen_l), 2 + 3 + 5 + 1 + 1);
  EXPECT_EQ(plv::vio::contradicting_tracks(st, &seen_p, &seen_l), 0);  // counted once
  st.tracks_geometry[at(TriangulationStatus::kLargeResidual)] += 4;
  st.tracks_geometry[at(TriangulationStatus::kLowParallax)] += 7;
  st.lines_geometry[at(LineTriangulationStatus::kOutOfRange)] += 2;
  EXPECT_EQ(plv::vio::contradicting_tracks(st, &seen_p, &seen_l), 4 + 2);
  // In the health input they are tested and rejected tracks.
  plv::FrameReport rep;
  rep.tracks_used = 10;
  rep.tracks_chi2 = 1;
  rep.lines_used = 3;
  plv::vio::FrameFacts facts;
  facts.tracks_contradicting = 6;
  const plv::health::FrameHealthInput in =
      plv::vio::frame_health_input(0, rep, facts, plv::ImuState{}, plv::Mat<15, 15>::Identity());
  EXPECT_EQ(in.tracks_tested, 10 + 1 + 3 + 6);
  EXPECT_EQ(in.tracks_rejected, 1 + 6);
}

}  // namespace
