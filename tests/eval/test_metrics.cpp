// ATE and RPE on trajectories with known errors; association by time with interpolation.
#include <gtest/gtest.h>

#include <cmath>

#include "plv/estimator/so3.hpp"
#include "plv/eval/metrics.hpp"

namespace plv::eval {
namespace {

constexpr TimeNs kT0 = 1'000'000'000;

/// A helix at about 1 m/s (straight: a line at 1 m/s) at s seconds after kT0.
StampedPose pose_at(double s, bool straight) {
  StampedPose p;
  p.t_ns = kT0 + s_to_ns(s);
  p.p_I_in_W = straight ? Vec3(0.8 * s, 0.6 * s, 0.0) : Vec3(3 * std::cos(s / 3), 3 * std::sin(s / 3), 0.2 * s);
  p.R_W_I = so3::Exp(Vec3(0.05 * std::sin(s), 0.03 * std::cos(2 * s), s / 3 + M_PI / 2));
  return p;
}

/// Sampled at rate_hz for seconds, starting offset_s after kT0.
Trajectory helix(double rate_hz, double seconds, double offset_s = 0.0, bool straight = false) {
  Trajectory t;
  const int n = static_cast<int>(seconds * rate_hz);
  for (int i = 0; i <= n; ++i) t.push_back(pose_at(offset_s + i / rate_hz, straight));
  return t;
}

Trajectory rigidly_moved(const Trajectory& t, const Mat3& R, const Vec3& v) {
  Trajectory o = t;
  for (StampedPose& p : o) {
    p.R_W_I = R * p.R_W_I;
    p.p_I_in_W = R * p.p_I_in_W + v;
  }
  return o;
}

TEST(Metrics, AteIsZeroForARigidlyMovedCopyAndSe3NeedsNoYawOnly) {
  const Trajectory gt = helix(20, 20);
  const Trajectory est = rigidly_moved(gt, so3::Exp(Vec3(0.1, 0.05, 1.0)), Vec3(5, -2, 1));
  const Association a = associate(est, gt, 100'000'000);
  ASSERT_EQ(a.dropped, 0);
  const AteResult se3 = absolute_trajectory_error(a, AlignMode::kSe3);
  ASSERT_TRUE(se3.ok);
  EXPECT_LT(se3.position_rmse_m, 1e-9);
  EXPECT_LT(se3.rotation_rmse_deg, 1e-6);
  const AteResult yaw = absolute_trajectory_error(a, AlignMode::kPositionYaw);
  ASSERT_TRUE(yaw.ok);
  EXPECT_GT(yaw.position_rmse_m, 0.05) << "roll and pitch of the transform cannot be absorbed";
  const Trajectory est_yaw = rigidly_moved(gt, so3::Exp(Vec3(0, 0, 1.0)), Vec3(5, -2, 1));
  EXPECT_LT(absolute_trajectory_error(associate(est_yaw, gt, 100'000'000), AlignMode::kPositionYaw).position_rmse_m,
            1e-9);
}

TEST(Metrics, AteOfAKnownOffsetPattern) {
  // An error of +-e alternating along z (zero mean, no rotation): no rigid motion removes it.
  const Trajectory gt = helix(20, 20);
  Trajectory est = gt;
  const double e = 0.1;
  for (std::size_t i = 0; i < est.size(); ++i) est[i].p_I_in_W.z() += (i % 2 == 0 ? e : -e);
  const AteResult r = absolute_trajectory_error(associate(est, gt, 100'000'000), AlignMode::kSe3);
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(r.position_rmse_m, e, 2e-3);
  EXPECT_NEAR(r.position_max_m, e, 5e-3);
}

TEST(Metrics, RpeMeasuresScaleDriftAndIgnoresAGlobalTransform) {
  const Trajectory gt = helix(50, 30, 0.0, true);
  // A 1 % scale error on a straight path: the relative translation error over distance d is 0.01 d.
  Trajectory est = gt;
  for (StampedPose& p : est) p.p_I_in_W *= 1.01;
  est = rigidly_moved(est, so3::Exp(Vec3(0.3, -0.2, 2.0)), Vec3(1, 2, 3));
  const auto rpe = relative_pose_error(associate(est, gt, 100'000'000), {1.0, 5.0, 10.0, 1000.0});
  ASSERT_EQ(rpe.size(), 4u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_GT(rpe[k].pairs, 100);
    EXPECT_NEAR(rpe[k].translation_rmse_m, 0.01 * rpe[k].distance_m, 0.0005 * rpe[k].distance_m + 1e-3);
    EXPECT_LT(rpe[k].rotation_rmse_deg, 1e-6);
  }
  EXPECT_EQ(rpe[3].pairs, 0) << "longer than the trajectory";
  EXPECT_NEAR(path_length_m(gt), 30.0, 1e-9);
  EXPECT_NEAR(path_length_m(helix(50, 30)), 30.0 * std::sqrt(1.0 + 0.04), 0.05);
}

TEST(Metrics, AssociationInterpolatesAndDropsWhatTheGroundTruthDoesNotCover) {
  const Trajectory gt = helix(200, 5);          // 200 Hz
  const Trajectory est = helix(20, 7, 0.0025);  // 20 Hz, 2.5 ms after the ground-truth samples, 2 s longer
  const Association a = associate(est, gt, 20'000'000);
  EXPECT_EQ(a.dropped, 41) << "the estimates after the last ground truth at 5 s";
  ASSERT_EQ(a.est.size(), a.gt.size());
  for (std::size_t i = 0; i < a.est.size(); ++i) {
    EXPECT_EQ(a.gt[i].t_ns, a.est[i].t_ns);
    EXPECT_LT((a.gt[i].p_I_in_W - a.est[i].p_I_in_W).norm(), 1e-5) << "linear interpolation of a smooth path";
    EXPECT_LT(so3::Log(a.gt[i].R_W_I * a.est[i].R_W_I.transpose()).norm(), 1e-5);
  }
  // A gap larger than max_gap drops the estimates inside it.
  Trajectory holey;
  for (std::size_t i = 0; i < gt.size(); ++i)
    if (i < 300 || i > 500) holey.push_back(gt[i]);
  const Association b = associate(est, holey, 20'000'000);
  EXPECT_GT(b.dropped, a.dropped + 15);
}

}  // namespace
}  // namespace plv::eval
