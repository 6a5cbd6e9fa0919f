// The dynamic initializer's cached window integration (core/init/src/dynamic_init_steps.cpp) against the
// uncached integrate_window_full, bit for bit, and integrate_mean against its formula before the increment split.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <random>

#include "common/jacobian_check.hpp"
#include "dynamic_init_workspace.hpp"
#include "plv/estimator/so3.hpp"
#include "plv/estimator/state.hpp"

namespace plv {
namespace {

using init::DynamicInitWorkspace;
using init::detail::camera_jacobians;
using init::detail::camera_of;
using init::detail::integrate_window;
using init::detail::integrate_window_full;
using init::detail::perturb;
using init::detail::prepare_window_steps;
using init::detail::ReadingOffset;
using init::detail::Vec12;

template <class A>
bool same_bits(const A& a, const A& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

bool same_bits(const ImuState& a, const ImuState& b) {
  return a.t_ns == b.t_ns && same_bits(a.R_G_I, b.R_G_I) && same_bits(a.v_I_in_G, b.v_I_in_G) &&
         same_bits(a.p_I_in_G, b.p_I_in_G) && same_bits(a.b_g, b.b_g) && same_bits(a.b_a, b.b_a);
}

/// integrate_mean as it was before the split into imu_increment and apply_imu_increment (f76b278).
void integrate_mean_before(const ImuState& x0, const Vec3& w, const Vec3& a, const Vec3& g, double s, Mat3& R, Vec3& v,
                           Vec3& p) {
  const Vec3 phi = w * s;
  R = x0.R_G_I * so3::Exp(phi);
  v = x0.v_I_in_G + g * s + x0.R_G_I * (so3::Jl(phi) * a) * s;
  p = x0.p_I_in_G + x0.v_I_in_G * s + 0.5 * g * s * s + x0.R_G_I * (so3::Gamma2(phi) * a) * (s * s);
}

TEST(DynamicInitSteps, IntegrateMeanKeepsItsBitsThroughTheIncrementSplit) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01;
  const Vec3 g(0.0, 0.0, -9.81);
  int cases = 0;
  // Rates from 1e-7 to 3 rad/s: the small-angle branches (|phi|^2 < 1e-10, < 1e-8) and the trigonometric one.
  for (double scale : {1e-7, 1e-5, 1e-3, 0.1, 3.0}) {
    for (double s : {0.0025, 0.005, 0.0013}) {
      for (int rep = 0; rep < 20; ++rep) {
        ImuState x0;
        x0.R_G_I = so3::Exp(Vec3(n01(rng), n01(rng), n01(rng)));
        x0.v_I_in_G = Vec3(n01(rng), n01(rng), n01(rng));
        x0.p_I_in_G = 10.0 * Vec3(n01(rng), n01(rng), n01(rng));
        const Vec3 w = scale * Vec3(n01(rng), n01(rng), n01(rng));
        const Vec3 a = g.cwiseAbs() + Vec3(n01(rng), n01(rng), n01(rng));
        Mat3 R0, R1, R2;
        Vec3 v0, v1, v2, p0, p1, p2;
        integrate_mean_before(x0, w, a, g, s, R0, v0, p0);
        integrate_mean(x0, w, a, g, s, R1, v1, p1);
        apply_imu_increment(x0, imu_increment(w, s), a, g, s, R2, v2, p2);
        EXPECT_TRUE(same_bits(R0, R1) && same_bits(v0, v1) && same_bits(p0, p1)) << scale << " " << s;
        EXPECT_TRUE(same_bits(R0, R2) && same_bits(v0, v2) && same_bits(p0, p2)) << scale << " " << s;
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 300);
}

/// A window of nf frames at 20 Hz over 200 Hz samples with varying readings. Frame times fall between
/// samples (interpolated readings), except every fourth, which falls on a sample.
std::unique_ptr<DynamicInitWorkspace> make_window(int nf, std::uint64_t seed) {
  auto ws = std::make_unique<DynamicInitWorkspace>();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01;
  constexpr TimeNs kImuDt = 5'000'000, kT0 = 1'000'000'000;
  ws->nf = nf;
  for (int k = 0; k < nf; ++k) ws->t_ns[k] = kT0 + 10 * kImuDt * k + (k % 4 == 0 ? 0 : 1'234'567 + 1000 * k);
  ws->nimu = 0;
  for (TimeNs t = kT0 - kImuDt; t <= ws->t_ns[nf - 1] + kImuDt; t += kImuDt) {
    ImuSample s;
    s.t_ns = t;
    const double u = 1e-9 * static_cast<double>(t - kT0);
    s.gyro_rad_s = Vec3(0.3 * std::sin(3.0 * u), -0.2 * std::cos(2.0 * u), 0.5 * std::sin(u)) +
                   0.01 * Vec3(n01(rng), n01(rng), n01(rng));
    s.accel_m_s2 =
        Vec3(0.5 * std::sin(4.0 * u), 9.81 + 0.3 * std::cos(5.0 * u), -0.4) + 0.05 * Vec3(n01(rng), n01(rng), n01(rng));
    ws->imu[ws->nimu++] = s;
  }
  return ws;
}

ImuState first_state() {
  ImuState x;
  x.t_ns = 0;
  x.R_G_I = so3::Exp(Vec3(0.3, -1.2, 0.7));
  x.v_I_in_G = Vec3(0.4, -0.1, 0.25);
  x.b_g = Vec3(0.004, -0.012, 0.02);
  x.b_a = Vec3(-0.05, 0.08, 0.11);
  return x;
}

constexpr int kFrames = 31;

/// Cached and uncached integration of x from ws's steps (prepared for b_g), compared state by state.
::testing::AssertionResult cached_equals_uncached(const DynamicInitWorkspace& ws, const ImuState& x,
                                                  const ReadingOffset& off = {}) {
  std::array<ImuState, init::DynamicInitializer::kMaxFrames> ref{}, got{};
  const bool ok_ref = integrate_window_full(ws, x, Vec3(0.0, 0.0, -9.81), ref.data(), off);
  const bool ok_got = integrate_window(ws, x, Vec3(0.0, 0.0, -9.81), got.data(), off);
  if (!ok_ref || !ok_got) return ::testing::AssertionFailure() << "integration failed";
  for (int k = 0; k < ws.nf; ++k) {
    if (!same_bits(ref[k], got[k])) return ::testing::AssertionFailure() << "frame " << k << " differs";
  }
  return ::testing::AssertionSuccess();
}

TEST(DynamicInitSteps, CachedIntegrationIsBitwiseTheUncachedOneForEveryParameterBlock) {
  auto ws = make_window(kFrames, 11);
  const ImuState x = first_state();
  ASSERT_TRUE(prepare_window_steps(*ws, x.b_g));
  EXPECT_GT(ws->steps.n, 10 * (kFrames - 1));  // samples and frame cuts
  EXPECT_TRUE(cached_equals_uncached(*ws, x));
  for (int j = 0; j < init::detail::kParams; ++j) {
    for (double e : {1e-6, -1e-6, 0.05}) {
      EXPECT_TRUE(cached_equals_uncached(*ws, perturb(x, e * Vec12::Unit(j)))) << "parameter " << j << " step " << e;
    }
  }
}

TEST(DynamicInitSteps, CachedIntegrationIsBitwiseTheUncachedOneWithAReadingOffset) {
  auto ws = make_window(kFrames, 12);
  const ImuState x = first_state();
  ASSERT_TRUE(prepare_window_steps(*ws, x.b_g));
  for (int m : {0, 1, 7, kFrames - 2}) {
    for (int c = 0; c < 6; ++c) {
      ReadingOffset off;
      off.interval = m;
      (c < 3 ? off.d_gyro : off.d_accel)(c % 3) = c < 3 ? 1e-5 : 1e-4;
      EXPECT_TRUE(cached_equals_uncached(*ws, x, off)) << "interval " << m << " component " << c;
      EXPECT_TRUE(cached_equals_uncached(*ws, perturb(x, 1e-6 * Vec12::Unit(10)), off)) << m << " " << c;
    }
  }
}

TEST(DynamicInitSteps, TheCacheIsUsedAndFollowsBgAndTheWindow) {
  auto ws = make_window(kFrames, 13);
  ImuState x = first_state();
  ASSERT_TRUE(prepare_window_steps(*ws, x.b_g));
  // The cached path does use the stored increments: a corrupted one shows (so the comparisons can fail).
  const Mat3 saved = ws->steps.step[5].inc.R_Ia_Ib;
  ws->steps.step[5].inc.R_Ia_Ib = so3::Exp(Vec3(1e-9, 0.0, 0.0)) * saved;
  EXPECT_FALSE(cached_equals_uncached(*ws, x));
  ws->steps.step[5].inc.R_Ia_Ib = saved;
  EXPECT_TRUE(cached_equals_uncached(*ws, x));
  // A prepare for another b_g rebuilds; the same b_g keeps them.
  x.b_g += Vec3(1e-3, 0.0, 0.0);
  ws->steps.step[5].inc.R_Ia_Ib = Mat3::Zero();
  ASSERT_TRUE(prepare_window_steps(*ws, x.b_g));
  EXPECT_TRUE(cached_equals_uncached(*ws, x));
  ws->steps.step[5].inc.R_Ia_Ib = Mat3::Zero();
  ASSERT_TRUE(prepare_window_steps(*ws, x.b_g));
  EXPECT_FALSE(cached_equals_uncached(*ws, x));
  // A new window: invalidated, rebuilt.
  ws->t_ns[3] += 777;
  ws->steps.valid = false;
  ASSERT_TRUE(prepare_window_steps(*ws, x.b_g));
  EXPECT_TRUE(cached_equals_uncached(*ws, x));
  // Samples that do not cover the window: both refuse.
  ws->nimu = 20;
  ws->steps.valid = false;
  EXPECT_FALSE(prepare_window_steps(*ws, x.b_g));
  std::array<ImuState, init::DynamicInitializer::kMaxFrames> out{};
  EXPECT_FALSE(integrate_window(*ws, x, Vec3(0.0, 0.0, -9.81), out.data()));
}

TEST(DynamicInitJacobians, CameraPoseJacobiansMatchCentralDifferencesOfTheFullIntegration) {
  // The refinement's camera Jacobians (R_G_I0 and v0 in closed form, b_g and b_a by differences through the
  // cached steps) against central differences of integrate_window_full in every parameter, with a lever arm,
  // p0 != 0 and gravity (the closed form's terms).
  auto ws = make_window(kFrames, 14);
  ImuState x = first_state();
  x.p_I_in_G = Vec3(1.5, -2.0, 0.7);
  const Vec3 g(0.0, 0.0, -9.81);
  Extrinsics T;
  T.R_I_C = so3::Exp(Vec3(1.2, -0.4, 0.3));
  T.p_C_in_I = Vec3(-0.02, -0.065, 0.01);
  ASSERT_TRUE(camera_jacobians(*ws, g, T, x));
  int checked = 0;
  for (int k : {0, 1, 9, kFrames / 2, kFrames - 1}) {
    const CameraClone nominal = ws->cam[k];
    const Mat<6, init::detail::kParams> J = ws->J_cam[k];
    test::expect_jacobian_near(
        J,
        [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
          std::array<ImuState, init::DynamicInitializer::kMaxFrames> out{};
          EXPECT_TRUE(integrate_window_full(*ws, perturb(x, Vec12(d)), g, out.data()));
          const CameraClone c = camera_of(out[k], T);
          return pose_error(ErrorForm::kStandard, c.R_G_C, c.p_C_in_G, nominal.R_G_C, nominal.p_C_in_G);
        },
        1e-6, "camera " + std::to_string(k));
    ++checked;
  }
  EXPECT_EQ(checked, 5);
  // The first camera does not move with v0, b_g or b_a, and turns with R_G_I0 about the first IMU position.
  EXPECT_EQ(ws->J_cam[0].rightCols<9>().cwiseAbs().maxCoeff(), 0.0);
  // A window the samples do not cover is refused.
  ws->nimu = 20;
  ws->steps.valid = false;
  EXPECT_FALSE(camera_jacobians(*ws, g, T, x));
}

}  // namespace
}  // namespace plv
