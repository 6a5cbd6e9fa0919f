// Manhattan VPs on synthetic scenes: lines along the three axes of a random rotation, seen by a
// pinhole camera with pixel noise, plus random clutter lines. Checks directions, line association,
// reported sigma, VP identity and sign across frames (with and without a rotation prior), and that
// too few lines give no VPs.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "plv/frontend/evaluation.hpp"
#include "plv/frontend/vanishing_points.hpp"

namespace {

using namespace plv::frontend;

constexpr double kF = 460.0;  // focal length for the noise level [px]
constexpr double kPi = 3.14159265358979323846;

struct Lines {
  std::vector<Eigen::Vector2d> s, e;
  std::vector<double> w;
  std::vector<int> truth;  // axis 0..2, -1 clutter
};

// World lines: for each axis, segments through random points; the camera is at the origin with
// attitude R_C_W (camera coordinates = R_C_W * world).
struct World {
  std::vector<Eigen::Vector3d> p0, p1;
  std::vector<int> axis;
};

World make_world(std::mt19937& rng, int per_axis, int clutter) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  World w;
  for (int a = 0; a < 3; ++a) {
    for (int i = 0; i < per_axis; ++i) {
      const Eigen::Vector3d c(3.0 * u(rng), 2.0 * u(rng), 5.0 + 1.5 * u(rng));
      const double half = 0.25 + 0.25 * (u(rng) + 1.0);  // 0.5 .. 1.5 m at ~5 m: about 45 .. 140 px
      w.p0.push_back(c - half * Eigen::Vector3d::Unit(a));
      w.p1.push_back(c + half * Eigen::Vector3d::Unit(a));
      w.axis.push_back(a);
    }
  }
  for (int i = 0; i < clutter; ++i) {
    const Eigen::Vector3d c(3.0 * u(rng), 2.0 * u(rng), 5.0 + 1.5 * u(rng));
    const Eigen::Vector3d d = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    w.p0.push_back(c - 0.5 * d);
    w.p1.push_back(c + 0.5 * d);
    w.axis.push_back(-1);
  }
  return w;
}

// The world is placed in front of the camera in camera coordinates already (centred on z = 5); the
// Manhattan frame is rotated by R_C_W about the scene centre.
Lines observe(const World& w, const Eigen::Matrix3d& R_C_W, double noise_px, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, noise_px / kF);
  Lines l;
  const Eigen::Vector3d centre(0, 0, 5.0);
  for (std::size_t i = 0; i < w.p0.size(); ++i) {
    const Eigen::Vector3d a = centre + R_C_W * (w.p0[i] - centre), b = centre + R_C_W * (w.p1[i] - centre);
    if (a.z() < 0.5 || b.z() < 0.5) continue;
    l.s.push_back(a.hnormalized() + Eigen::Vector2d(g(rng), g(rng)));
    l.e.push_back(b.hnormalized() + Eigen::Vector2d(g(rng), g(rng)));
    l.w.push_back(kF * (l.e.back() - l.s.back()).norm());
    l.truth.push_back(w.axis[i]);
  }
  return l;
}

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
}

int estimate(VanishingPointEstimator* est, const Lines& l, const Eigen::Matrix3d* prior, VpResult* r,
             std::vector<int>* assoc) {
  assoc->assign(l.s.size(), -2);
  return est->estimate(l.s.data(), l.e.data(), l.w.data(), static_cast<int>(l.s.size()), prior, r, assoc->data());
}

TEST(VanishingPoints, RecoversManhattanDirectionsAndLines) {
  std::mt19937 rng(2024);
  std::vector<double> errs;
  double sum_z2 = 0.0;
  for (int scene = 0; scene < 10; ++scene) {
    const World w = make_world(rng, 14, 12);
    const Eigen::Matrix3d R = random_rotation(rng);
    const Lines l = observe(w, R, 0.5, rng);
    VanishingPointEstimator est;
    VpResult r;
    std::vector<int> assoc;
    ASSERT_EQ(estimate(&est, l, nullptr, &r, &assoc), 3) << "scene " << scene;
    // Each VP is one of the true axes, each axis found once.
    std::array<int, 3> axis_of{};
    std::array<bool, 3> seen{false, false, false};
    for (int v = 0; v < 3; ++v) {
      int best = 0;
      for (int a = 1; a < 3; ++a)
        if (eval::axis_angle_deg(r.dir[v], R.col(a)) < eval::axis_angle_deg(r.dir[v], R.col(best))) best = a;
      // 14 segments of 45 .. 140 px with 0.5 px endpoint noise fix a direction to a few tenths of a
      // degree (a least-squares fit with the true labels does about as well).
      const double err = eval::axis_angle_deg(r.dir[v], R.col(best));
      EXPECT_LT(err, 1.5) << "scene " << scene;
      errs.push_back(err);
      const double z = err / (r.sigma_rad[v] * 180.0 / kPi);
      sum_z2 += z * z;
      EXPECT_FALSE(seen[best]);
      seen[best] = true;
      axis_of[v] = best;
      EXPECT_NEAR(r.dir[v].norm(), 1.0, 1e-12);
      EXPECT_GT(r.sigma_rad[v], 0.0);
      EXPECT_LT(r.sigma_rad[v], 1.0 * kPi / 180.0);
    }
    int structured = 0, right = 0, wrong = 0, clutter = 0, clutter_assigned = 0;
    for (std::size_t i = 0; i < l.truth.size(); ++i) {
      ASSERT_GE(assoc[i], -1);
      if (l.truth[i] >= 0) {
        ++structured;
        right += assoc[i] >= 0 && axis_of[assoc[i]] == l.truth[i];
        wrong += assoc[i] >= 0 && axis_of[assoc[i]] != l.truth[i];
      } else {
        ++clutter;
        clutter_assigned += assoc[i] >= 0;
      }
    }
    // A 45 px segment's own angle noise (0.5 px at each end) is 0.9 degrees, so the 1.5 degree gate
    // leaves some structural lines out; it must not put them with the wrong VP.
    EXPECT_GE(right, 0.8 * structured) << "scene " << scene;
    EXPECT_LE(wrong, 0.05 * structured) << "scene " << scene;
    EXPECT_LE(clutter_assigned, 0.35 * clutter) << "scene " << scene;
  }
  std::sort(errs.begin(), errs.end());
  EXPECT_LT(errs[errs.size() / 2], 0.3) << "median VP error [deg]";
  // The reported sigma is the larger axis of a 2D error: E[(err / sigma)^2] <= 2 when it is right.
  EXPECT_LT(std::sqrt(sum_z2 / static_cast<double>(errs.size())), 2.5) << "RMS of error / sigma";
}

}  // namespace

namespace {

// Frame 2 rotates the camera by dR; VPs keep ids and signs and follow dR.
void check_tracking(double step_deg, bool use_prior, bool expect_same_ids) {
  std::mt19937 rng(99);
  const World w = make_world(rng, 14, 8);
  const Eigen::Matrix3d R1 = random_rotation(rng);
  // About the triplet's diagonal, so that every VP moves by step * sin(54.7 deg).
  const Eigen::Vector3d axis = (R1.col(0) + R1.col(1) + R1.col(2)).normalized();
  const Eigen::Matrix3d dR = Eigen::AngleAxisd(step_deg * kPi / 180.0, axis).toRotationMatrix();
  const Lines l1 = observe(w, R1, 0.5, rng);
  const Lines l2 = observe(w, dR * R1, 0.5, rng);
  VanishingPointEstimator est;
  VpResult r1, r2;
  std::vector<int> a1, a2;
  ASSERT_EQ(estimate(&est, l1, nullptr, &r1, &a1), 3);
  ASSERT_EQ(estimate(&est, l2, use_prior ? &dR : nullptr, &r2, &a2), 3);
  for (int v = 0; v < 3; ++v) {
    int match = -1;
    for (int u = 0; u < 3; ++u)
      if (r2.id[u] == r1.id[v]) match = u;
    if (!expect_same_ids) {
      EXPECT_EQ(match, -1) << "a VP kept its id across a " << step_deg << " degree jump without a prior";
      continue;
    }
    ASSERT_GE(match, 0) << "VP id " << r1.id[v] << " lost";
    const Eigen::Vector3d pred = dR * r1.dir[v];
    EXPECT_GT(pred.dot(r2.dir[match]), 0.0) << "sign flipped";
    EXPECT_LT(eval::axis_angle_deg(pred, r2.dir[match]), 1.5);  // two noisy estimates
  }
}

TEST(VanishingPoints, TracksIdsAndSignsWithPrior) { check_tracking(12.0, true, true); }
TEST(VanishingPoints, TracksSmallMotionWithoutPrior) { check_tracking(1.5, false, true); }
TEST(VanishingPoints, LargeUnpredictedJumpGivesNewIds) { check_tracking(12.0, false, false); }

TEST(VanishingPoints, TooFewLinesGiveNone) {
  std::mt19937 rng(5);
  const World w = make_world(rng, 2, 0);
  const Lines l = observe(w, random_rotation(rng), 0.5, rng);
  VanishingPointEstimator est;
  VpResult r;
  std::vector<int> assoc;
  EXPECT_EQ(estimate(&est, l, nullptr, &r, &assoc), 0);
  for (int a : assoc) EXPECT_EQ(a, -1);
}

TEST(VanishingPoints, ClutterOnlyGivesNoConfidentTriplet) {
  std::mt19937 rng(6);
  const World w = make_world(rng, 0, 40);
  const Lines l = observe(w, random_rotation(rng), 0.5, rng);
  VanishingPointEstimator est;
  VpResult r;
  std::vector<int> assoc;
  estimate(&est, l, nullptr, &r, &assoc);
  int assigned = 0;
  for (int a : assoc) assigned += a >= 0;
  // Random directions: a VP may collect a few chance alignments, never most of the lines.
  EXPECT_LT(assigned, 20);
}

TEST(VanishingPoints, ResidualIsTheImageAngleAtTheMidpoint) {
  // A horizontal segment through the principal point (where the sphere's tangent plane is the image
  // plane): a VP straight to the right gives residual 0, one at image point (1, -1) 45 degrees.
  const Eigen::Vector3d a(-0.1, 0.0, 1.0), b(0.1, 0.0, 1.0);
  const Eigen::Vector3d n = a.cross(b).normalized();
  const Eigen::Vector3d m = (a.normalized() + b.normalized()).normalized();
  EXPECT_NEAR(vp_line_residual_sin(n, m, Eigen::Vector3d::UnitX()), 0.0, 1e-12);
  EXPECT_NEAR(vp_line_residual_sin(n, m, Eigen::Vector3d(1.0, -1.0, 1.0).normalized()), std::sin(kPi / 4), 1e-12);
  EXPECT_NEAR(vp_line_residual_sin(n, m, Eigen::Vector3d(0.0, 1.0, 0.0)), 1.0, 1e-12);  // perpendicular
}

}  // namespace
