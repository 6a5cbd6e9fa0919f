// Health monitor: each rule moves a healthy frame sequence to degraded or lost, with its reason; a
// healthy sequence stays ok. The inputs are what a consistent filter reports (NIS ~ chi2, small
// covariance), built here, not tuned to a clip.
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "plv/estimator/chi2.hpp"
#include "plv/health/health_monitor.hpp"
#include "plv/health/report.hpp"

namespace plv::health {
namespace {

/// A healthy filter at 20 Hz: updates every frame, 40 tracks of 2*5-3 = 7 rows each, NIS drawn from
/// chi2(7) and gated at 95 % like the filter's gate, small covariance, walking speed.
struct HealthyFilter {
  std::mt19937 rng{11};
  int frame = 0;
  FrameHealthInput next() {
    FrameHealthInput in;
    in.t_ns = s_to_ns(100.0 + 0.05 * frame++);
    in.vision_update = true;
    std::chi_squared_distribution<double> chi(7.0);
    const double gate = chi2_quantile(0.95, 7);
    for (int k = 0; k < 40; ++k) {
      const double g = chi(rng);
      ++in.tracks_tested;
      if (g > gate) {
        ++in.tracks_rejected;
      } else {
        in.nis_accepted += g;
        in.dof_accepted += 7;
      }
    }
    in.v_I_in_G = Vec3(1.0, 0.5 * std::sin(0.1 * frame), 0.0);
    Mat<15, 15> P = Mat<15, 15>::Identity() * 1e-4;
    P.block<3, 3>(6, 6) *= 100.0;  // position 0.1 m sigma
    P(2, 2) = 1e-2;                // yaw
    set_covariance(P, in);
    return in;
  }
};

TEST(HealthMonitor, HealthyFilterStaysOk) {
  Registry reg;
  HealthMonitor m(HealthConfig{}, &reg);
  HealthyFilter f;
  for (int i = 0; i < 2000; ++i) {
    const HealthStatus st = m.update(f.next());
    ASSERT_EQ(st.state, HealthState::kOk) << "frame " << i << " reason " << to_string(st.reason);
  }
  EXPECT_EQ(m.summary().final_state, HealthState::kOk);
  EXPECT_EQ(m.summary().degraded_s, 0.0);
  EXPECT_EQ(m.summary().lost_s, 0.0);
  EXPECT_FALSE(m.summary().ever_lost);
  EXPECT_EQ(reg.size(), 0) << format_console(reg);
  EXPECT_TRUE(run_ok(reg, m.summary()));
}

// A run that was lost and recovered ends ok but is not ok throughout: run_ok is false.
TEST(HealthMonitor, RunEverLostIsNotOkEvenWhenItRecovered) {
  Registry reg;
  HealthSummary h;
  EXPECT_TRUE(run_ok(reg, h));
  h.ever_lost = true;
  h.final_state = HealthState::kOk;  // recovered
  EXPECT_FALSE(run_ok(reg, h));
  h.final_state = HealthState::kLost;
  EXPECT_FALSE(run_ok(reg, h));
}

TEST(HealthMonitor, ThresholdsFollowFromThePhysics) {
  const HealthMonitor m(HealthConfig{});
  EXPECT_NEAR(m.no_update_degraded_s(), 1.0, 1e-9);          // sqrt(2 * 0.05 / 0.1)
  EXPECT_NEAR(m.no_update_lost_s(), std::sqrt(20.0), 1e-9);  // sqrt(2 * 1 / 0.1)
  // Wilson-Hilferty beyond the table agrees with the exact quantile.
  for (int dof : {300, 1000, 5000}) {
    EXPECT_NEAR(m.nis_bound(dof) / chi2_quantile(0.999, dof), 1.0, 1e-3) << dof;
  }
  EXPECT_DOUBLE_EQ(m.nis_bound(30), chi2_quantile(0.999, 30));
}

TEST(HealthMonitor, NoUpdateIsDegradedThenLost) {
  Registry reg;
  HealthMonitor m(HealthConfig{}, &reg);
  HealthyFilter f;
  for (int i = 0; i < 100; ++i) m.update(f.next());
  HealthState worst = HealthState::kOk;
  double t_degraded = -1, t_lost = -1;
  for (int i = 1; i <= 200; ++i) {  // 10 s without an update
    FrameHealthInput in = f.next();
    in.vision_update = false;
    in.tracks_tested = in.tracks_rejected = 0;
    in.nis_accepted = 0;
    in.dof_accepted = 0;
    const HealthStatus st = m.update(in);
    if (st.state == HealthState::kDegraded && t_degraded < 0) {
      t_degraded = 0.05 * i;
      EXPECT_EQ(st.reason, HealthReason::kNoUpdate);
    }
    if (st.state == HealthState::kLost && t_lost < 0) {
      t_lost = 0.05 * i;
      EXPECT_EQ(st.reason, HealthReason::kNoUpdateLong);
    }
    worst = std::max(worst, st.state);
  }
  EXPECT_NEAR(t_degraded, 1.05, 1e-6);
  EXPECT_NEAR(t_lost, 4.5, 1e-6);
  EXPECT_EQ(m.summary().final_state, HealthState::kLost);
  EXPECT_TRUE(m.summary().ever_lost);
  EXPECT_NEAR(m.summary().lost_s, 10.0 - 4.5 + 0.05, 1e-6);
  EXPECT_NEAR(m.summary().degraded_s, 4.5 - 1.05, 1e-6);
  EXPECT_EQ(reg.count(Code::kHealthDegraded), 1u) << format_console(reg);
  EXPECT_EQ(reg.count(Code::kHealthLost), 1u);
  EXPECT_FALSE(run_ok(reg, m.summary()));
  // Lost is latched: updates resuming do not make a diverged run ok again ...
  EXPECT_EQ(m.update(f.next()).state, HealthState::kLost);
  // ... until the engine re-initialises the filter.
  m.reset();
  EXPECT_EQ(m.update(f.next()).state, HealthState::kOk);
  EXPECT_NEAR(m.summary().lost_s, 10.0 - 4.5 + 0.05 + 0.05, 1e-6) << "summary times are kept across reset";
}

TEST(HealthMonitor, ZeroVelocityUpdatesCount) {
  // Standing still: no vision update (no parallax), but the ZUPT keeps the filter constrained.
  HealthMonitor m(HealthConfig{});
  HealthyFilter f;
  for (int i = 0; i < 400; ++i) {
    FrameHealthInput in = f.next();
    in.vision_update = false;
    in.zupt_update = true;
    in.tracks_tested = in.tracks_rejected = in.dof_accepted = 0;
    in.nis_accepted = 0;
    ASSERT_EQ(m.update(in).state, HealthState::kOk) << i;
  }
}

TEST(HealthMonitor, FlagsFromTheEngineAreDegraded) {
  struct Case {
    bool FrameHealthInput::*flag;
    HealthReason reason;
  };
  for (const Case c : {Case{&FrameHealthInput::imu_only, HealthReason::kImuOnly},
                       Case{&FrameHealthInput::camera_frozen, HealthReason::kCameraFrozen},
                       Case{&FrameHealthInput::gap_bridged, HealthReason::kGapBridged}}) {
    HealthMonitor m(HealthConfig{});
    HealthyFilter f;
    for (int i = 0; i < 10; ++i) m.update(f.next());
    FrameHealthInput in = f.next();
    in.*(c.flag) = true;
    const HealthStatus st = m.update(in);
    EXPECT_EQ(st.state, HealthState::kDegraded);
    EXPECT_EQ(st.reason, c.reason);
    EXPECT_EQ(m.update(f.next()).state, HealthState::kOk) << "degraded reasons are not latched";
    EXPECT_NEAR(m.summary().degraded_s, 0.05, 1e-9);
  }
}

TEST(HealthMonitor, OverconfidentFilterHasHighNis) {
  // Covariance too small by 4: every gamma 4 times larger; the gate still lets the small ones through.
  HealthMonitor m(HealthConfig{});
  HealthyFilter f;
  std::mt19937 rng(5);
  std::chi_squared_distribution<double> chi(7.0);
  const double gate = chi2_quantile(0.95, 7);
  HealthStatus st;
  for (int i = 0; i < 40; ++i) {
    FrameHealthInput in = f.next();
    in.nis_accepted = 0;
    in.dof_accepted = 0;
    in.tracks_rejected = 0;
    for (int k = 0; k < in.tracks_tested; ++k) {
      const double g = 4.0 * chi(rng);
      if (g > gate) {
        ++in.tracks_rejected;
      } else {
        in.nis_accepted += g;
        in.dof_accepted += 7;
      }
    }
    st = m.update(in);
  }
  EXPECT_NE(st.reasons & bit(HealthReason::kNisHigh), 0u);
  EXPECT_NE(st.reasons & bit(HealthReason::kGateRejecting), 0u) << "4x NIS also fails most gates";
  EXPECT_EQ(st.state, HealthState::kDegraded);
}

TEST(HealthMonitor, GateRejectingMostTracksIsDegraded) {
  HealthMonitor m(HealthConfig{});
  HealthyFilter f;
  HealthStatus st;
  for (int i = 0; i < 30; ++i) {
    FrameHealthInput in = f.next();
    in.tracks_rejected = 30;  // of 40
    st = m.update(in);
  }
  EXPECT_EQ(st.state, HealthState::kDegraded);
  EXPECT_NE(st.reasons & bit(HealthReason::kGateRejecting), 0u);
}

TEST(HealthMonitor, TracksContradictingTheFilterForTheLostTimeIsLost) {
  // Most tracks rejected (gate or contradicting triangulation) while the filter keeps updating with the
  // rest: degraded at once, lost once it has lasted the no-update lost time (4.47 s); a window that agrees
  // again restarts the clock; reset() forgets it.
  Registry reg;
  HealthMonitor m(HealthConfig{}, &reg);
  HealthyFilter f;
  for (int i = 0; i < 100; ++i) m.update(f.next());
  auto contradicted = [&] {
    FrameHealthInput in = f.next();
    in.tracks_tested = 40;
    in.tracks_rejected = 35;
    return m.update(in);
  };
  double t_first = -1, t_lost = -1;
  for (int i = 0; i < 140 && t_lost < 0; ++i) {  // 7 s
    const HealthStatus st = contradicted();
    if (st.state == HealthState::kDegraded && t_first < 0) t_first = 0.05 * i;
    if (st.state == HealthState::kLost) {
      t_lost = 0.05 * i;
      EXPECT_EQ(st.reason, HealthReason::kVisionContradicts);
      EXPECT_NE(st.reasons & bit(HealthReason::kGateRejecting), 0u);
    }
  }
  ASSERT_GE(t_first, 0.0);
  // The 20-frame window is over half rejected after 11 frames; lost the first frame past 4.47 s after that.
  EXPECT_NEAR(t_lost - t_first, 4.5, 1e-6);
  EXPECT_GE(reg.count(Code::kHealthLost), 1u);
  m.reset();
  // Intermittent: 3 s contradicted, 2 s agreeing (the window clears), 3 s contradicted: never lost.
  for (int rep = 0; rep < 2; ++rep) {
    for (int i = 0; i < 60; ++i) EXPECT_NE(contradicted().state, HealthState::kLost) << rep << " " << i;
    for (int i = 0; i < 40; ++i) EXPECT_NE(m.update(f.next()).state, HealthState::kLost);
  }
  EXPECT_EQ(m.status().state, HealthState::kOk);
}

TEST(HealthMonitor, DivergenceIsLost) {
  struct Case {
    const char* what;
    void (*spoil)(FrameHealthInput&);
    HealthReason reason;
  };
  const Case cases[] = {
      {"speed", [](FrameHealthInput& in) { in.v_I_in_G = Vec3(30.0, 0, 0); }, HealthReason::kSpeedImplausible},
      {"nan", [](FrameHealthInput& in) { in.v_I_in_G.x() = std::nan(""); }, HealthReason::kNonFinite},
      {"not pd", [](FrameHealthInput& in) { in.imu_cov_min_eig = -1e-3; }, HealthReason::kCovarianceNotPd},
      {"sigma v", [](FrameHealthInput& in) { in.imu_cov_diag(4) = 36.0; }, HealthReason::kCovarianceTooLarge},
      {"sigma p", [](FrameHealthInput& in) { in.imu_cov_diag(7) = 1e6; }, HealthReason::kCovarianceTooLarge},
      {"accel", [](FrameHealthInput& in) { in.v_I_in_G += Vec3(0, 0, 5.0); }, HealthReason::kAccelImplausible},
      {"accel given",
       [](FrameHealthInput& in) {
         in.has_accel = true;
         in.a_I_in_G = Vec3(0, 0, 100.0);
       },
       HealthReason::kAccelImplausible},
  };
  for (const Case& c : cases) {
    Registry reg;
    HealthMonitor m(HealthConfig{}, &reg);
    HealthyFilter f;
    for (int i = 0; i < 20; ++i) m.update(f.next());
    FrameHealthInput in = f.next();
    c.spoil(in);
    const HealthStatus st = m.update(in);
    EXPECT_EQ(st.state, HealthState::kLost) << c.what;
    EXPECT_EQ(st.reason, c.reason) << c.what << ": " << to_string(st.reason);
    EXPECT_EQ(m.summary().first_lost_t_ns, in.t_ns) << c.what;
    EXPECT_EQ(m.update(f.next()).state, HealthState::kLost) << c.what << ": lost is latched";
    EXPECT_GE(reg.count(Code::kHealthLost), 1u) << c.what << "\n" << format_console(reg);
  }
}

TEST(HealthMonitor, VelocityUncertainIsDegraded) {
  HealthMonitor m(HealthConfig{});
  HealthyFilter f;
  m.update(f.next());
  FrameHealthInput in = f.next();
  in.imu_cov_diag(3) = 1.0;  // 1 m/s sigma
  EXPECT_EQ(m.update(in).reason, HealthReason::kVelocityUncertain);
}

TEST(HealthMonitor, SetCovarianceFindsTheSmallestEigenvalue) {
  FrameHealthInput in;
  Mat<15, 15> P = Mat<15, 15>::Identity();
  P(0, 1) = P(1, 0) = 2.0;  // eigenvalues -1 and 3 in that block
  set_covariance(P, in);
  EXPECT_NEAR(in.imu_cov_min_eig, -1.0, 1e-12);
  EXPECT_EQ(in.imu_cov_diag(0), 1.0);
  P(3, 3) = std::nan("");
  set_covariance(P, in);
  EXPECT_TRUE(std::isnan(in.imu_cov_min_eig));
}

}  // namespace
}  // namespace plv::health
