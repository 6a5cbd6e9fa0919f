// The room trajectory (exact derivatives, rest, smooth start, range of motion) and the IMU samples
// derived from it (integrating them reproduces the ground truth).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "plv/estimator/so3.hpp"
#include "plv/render/room_trajectory.hpp"
#include "plv/render/scene.hpp"
#include "plv/render/sequence.hpp"

namespace plv::render {
namespace {

constexpr double kRadToDeg = 57.29577951308232;

RoomTrajectoryConfig shaped(TrajectoryShape shape, double rest_s = 1.0, double ramp_s = 1.5) {
  RoomTrajectoryConfig c;
  c.shape = shape;
  c.rest_s = rest_s;
  c.ramp_s = ramp_s;
  return c;
}

// Both shapes, from rest and in motion from the start: v, a and w are the exact derivatives of p and R.
TEST(RenderTrajectory, DerivativesMatchFiniteDifferences) {
  for (const TrajectoryShape shape : {TrajectoryShape::kSines, TrajectoryShape::kOrbit})
    for (const double ramp : {1.5, 0.0}) {
      const RoomTrajectory traj(7, shaped(shape, ramp > 0.0 ? 1.0 : 0.0, ramp));
      const double h = 1e-5;
      for (const double t : {0.0, 0.5, 1.3, 2.0, 2.49, 3.7, 11.1, 27.3}) {
        const sim::TrajectoryState s = traj.at(t), sp = traj.at(t + h), sm = traj.at(t - h);
        const std::string at =
            std::string(to_string(shape)) + " ramp " + std::to_string(ramp) + " t " + std::to_string(t);
        EXPECT_NEAR((s.v_I_in_G - (sp.p_I_in_G - sm.p_I_in_G) / (2 * h)).norm(), 0.0, 1e-7) << at;
        EXPECT_NEAR((s.a_I_in_G - (sp.v_I_in_G - sm.v_I_in_G) / (2 * h)).norm(), 0.0, 1e-6) << at;
        // dR/dt = R [w]x  =>  w = vee(R^T dR/dt).
        const Mat3 W = s.R_G_I.transpose() * (sp.R_G_I - sm.R_G_I) / (2 * h);
        EXPECT_NEAR((s.w_I - so3::vee(0.5 * (W - W.transpose()))).norm(), 0.0, 1e-7) << at;
        EXPECT_NEAR((s.R_G_I.transpose() * s.R_G_I - Mat3::Identity()).norm(), 0.0, 1e-12);
      }
    }
}

TEST(RenderTrajectory, RestsThenStartsSmoothly) {
  for (const TrajectoryShape shape : {TrajectoryShape::kSines, TrajectoryShape::kOrbit}) {
    const RoomTrajectoryConfig cfg = shaped(shape);
    const RoomTrajectory traj(2, cfg);
    const sim::TrajectoryState s0 = traj.at(0.0);
    for (const double t : {0.1, 0.5, 0.999}) {
      const sim::TrajectoryState s = traj.at(t);
      EXPECT_EQ(s.p_I_in_G, s0.p_I_in_G);
      EXPECT_EQ(s.R_G_I, s0.R_G_I);
      EXPECT_EQ(s.v_I_in_G.norm(), 0.0);
      EXPECT_EQ(s.a_I_in_G.norm(), 0.0);
      EXPECT_EQ(s.w_I.norm(), 0.0);
    }
    // C2: acceleration continuous where the ramp starts and ends.
    for (const double T : {cfg.rest_s, cfg.rest_s + cfg.ramp_s}) {
      const double e = 1e-7;
      EXPECT_NEAR((traj.at(T + e).a_I_in_G - traj.at(T - e).a_I_in_G).norm(), 0.0, 1e-5) << to_string(shape) << T;
      EXPECT_NEAR((traj.at(T + e).w_I - traj.at(T - e).w_I).norm(), 0.0, 1e-6) << to_string(shape) << T;
    }
    EXPECT_GT(traj.at(cfg.rest_s + cfg.ramp_s + 0.5).v_I_in_G.norm(), 0.1);
  }
}

// --rest 0 --ramp 0: the first sample is already in full motion, and the motion is the one the default
// start reaches after its ramp (motion time u = t instead of t - rest - ramp / 2): the same shapes.
TEST(RenderTrajectory, MovingStartIsInFullMotionAtTimeZero) {
  for (const TrajectoryShape shape : {TrajectoryShape::kSines, TrajectoryShape::kOrbit})
    for (const std::uint64_t seed : {1ULL, 2ULL, 3ULL}) {
      const RoomTrajectory moving(seed, shaped(shape, 0.0, 0.0)), ramped(seed, shaped(shape));
      const sim::TrajectoryState s0 = moving.at(0.0);
      EXPECT_GT(s0.v_I_in_G.norm(), 0.2) << to_string(shape) << seed;  // the shapes' slowest is ~0.3 m/s
      EXPECT_GT(s0.w_I.norm() + s0.a_I_in_G.norm(), 0.0);
      for (const double t : {2.5, 2.55, 3.5, 6.2}) {  // after the default's ramp (rest 1 s + ramp 1.5 s)
        const sim::TrajectoryState a = moving.at(t - 1.0 - 0.75), b = ramped.at(t);
        EXPECT_NEAR((a.p_I_in_G - b.p_I_in_G).norm(), 0.0, 1e-12) << t;
        EXPECT_NEAR((a.v_I_in_G - b.v_I_in_G).norm(), 0.0, 1e-12) << t;
        EXPECT_NEAR((a.R_G_I - b.R_G_I).norm(), 0.0, 1e-12) << t;
        EXPECT_NEAR((a.w_I - b.w_I).norm(), 0.0, 1e-12) << t;
      }
    }
}

// The path keeps 0.5 m (horizontally) inside the free zone (scene.hpp: no box there), whose edge is
// itself 0.95 m and more from every pillar and crate the path flies by; 0.4 m above the low crates and
// 1 m below the ceiling; speeds and rates of a MAV indoors.
void expect_dynamic_and_inside(const RoomTrajectory& traj, const std::string& what, double t_from) {
  const RoomSpec room;
  std::vector<double> speed;
  double max_rate = 0.0, max_acc = 0.0;
  for (double t = t_from; t < 60.0; t += 0.01) {
    const sim::TrajectoryState s = traj.at(t);
    speed.push_back(s.v_I_in_G.norm());
    max_rate = std::max(max_rate, s.w_I.norm());
    max_acc = std::max(max_acc, s.a_I_in_G.norm());
    EXPECT_LT(std::abs(s.p_I_in_G.x()), static_cast<double>(room.free_x) - 0.5) << what << " " << t;
    EXPECT_LT(std::abs(s.p_I_in_G.y()), static_cast<double>(room.free_y) - 0.5) << what << " " << t;
    EXPECT_GT(s.p_I_in_G.z(), static_cast<double>(room.free_z_floor) + 0.4) << what << " " << t;
    EXPECT_LT(s.p_I_in_G.z(), static_cast<double>(room.hi.z()) - 1.0) << what << " " << t;
  }
  std::sort(speed.begin(), speed.end());
  const double median = speed[speed.size() / 2];
  EXPECT_GT(median, 0.5) << what;
  EXPECT_LT(median, 1.5) << what;
  EXPECT_GT(max_rate * kRadToDeg, 20.0) << what;  // tens of degrees per second
  EXPECT_LT(max_rate * kRadToDeg, 120.0) << what;
  EXPECT_LT(max_acc, 5.0) << what;
}

TEST(RenderTrajectory, DynamicAndInsideTheFreeZone) {
  for (const std::uint64_t seed : {1ULL, 2ULL, 3ULL, 12345ULL}) {
    expect_dynamic_and_inside(RoomTrajectory(seed), "sines " + std::to_string(seed), 3.0);
    expect_dynamic_and_inside(RoomTrajectory(seed, shaped(TrajectoryShape::kOrbit)), "orbit " + std::to_string(seed),
                              3.0);
    expect_dynamic_and_inside(RoomTrajectory(seed, shaped(TrajectoryShape::kOrbit, 0.0, 0.0)),
                              "moving orbit " + std::to_string(seed), 0.0);
  }
}

// The orbit is a genuinely different shape: it goes round the room's centre (the heading of the camera
// turns through every direction, so all four walls are seen each lap) in the seed's direction, while
// the sines stay within +-1.2 rad of one heading; and the walls it looks at are far enough for
// features: the optical axis meets a surface 1.5 m away or more (pillars 0.95 m from the zone's edge
// are the nearest boxes).
TEST(RenderTrajectory, OrbitGoesRoundTheRoomLookingAtTheWalls) {
  const Scene scene = build_room_scene(1);
  const CameraModel cam = euroc_cam0();
  int directions[2] = {0, 0};
  for (const std::uint64_t seed : {1ULL, 2ULL, 3ULL, 4ULL, 5ULL, 6ULL, 12345ULL}) {
    const RoomTrajectory orbit(seed, shaped(TrajectoryShape::kOrbit, 0.0, 0.0)), sines(seed);
    const auto heading = [](const sim::TrajectoryState& s) {
      const Vec3 fwd = s.R_G_I.col(2);  // IMU z: the camera's viewing direction
      return std::atan2(fwd.y(), fwd.x());
    };
    double turned = 0.0, prev = heading(orbit.at(0.0)), min_sines = 1e9, max_sines = -1e9, sines_prev = 0.0;
    double sines_h = 0.0, min_hit = 1e9;
    for (double t = 0.0; t <= 16.0; t += 0.05) {
      const sim::TrajectoryState s = orbit.at(t);
      const double h = heading(s);
      turned += std::remainder(h - prev, 2.0 * kPi);
      prev = h;
      // The sines' heading, unwrapped, relative to its start.
      const double hs = heading(sines.at(t + 3.0));
      if (t > 0.0) sines_h += std::remainder(hs - sines_prev, 2.0 * kPi);
      sines_prev = hs;
      min_sines = std::min(min_sines, sines_h);
      max_sines = std::max(max_sines, sines_h);
      Mat3 R_G_C;
      Vec3 p_C;
      camera_pose(cam, s, &R_G_C, &p_C);
      const Vec3 axis = R_G_C.col(2);
      const Hit hit = cast_ray(scene, p_C.cast<float>(), axis.cast<float>());
      min_hit = std::min(min_hit, static_cast<double>(hit.t));
    }
    // One 16 s mean lap, the rate varying by +-35 % over 5.1 s: about one turn.
    EXPECT_GT(std::abs(turned), 0.8 * 2.0 * kPi) << seed;
    EXPECT_LT(std::abs(turned), 1.2 * 2.0 * kPi) << seed;
    ++directions[turned > 0.0 ? 1 : 0];
    EXPECT_LT(max_sines - min_sines, 2.4 + 0.1) << seed;
    EXPECT_GT(min_hit, 1.5) << seed;
  }
  EXPECT_GT(directions[0], 0);  // both directions among the seeds
  EXPECT_GT(directions[1], 0);
}

// Integrate the IMU samples (trapezoidal on the rates and on the acceleration in G), with the true
// biases removed, from the true state at sample k0 for n samples; the pose error at the end.
void integrate(const SequenceData& d, std::size_t k0, std::size_t n, double* pos_err, double* rot_err_deg) {
  const Vec3 g(0, 0, -9.81);
  Mat3 R = d.truth[k0].R_G_I;
  Vec3 v = d.truth[k0].v_I_in_G, p = d.truth[k0].p_I_in_G;
  for (std::size_t k = k0; k < k0 + n; ++k) {
    const double dt = ns_to_s(d.imu[k + 1].t_ns - d.imu[k].t_ns);
    const Vec3 w0 = d.imu[k].gyro_rad_s - d.bias[k].b_g, w1 = d.imu[k + 1].gyro_rad_s - d.bias[k + 1].b_g;
    const Vec3 f0 = d.imu[k].accel_m_s2 - d.bias[k].b_a, f1 = d.imu[k + 1].accel_m_s2 - d.bias[k + 1].b_a;
    const Mat3 R1 = R * so3::Exp(0.5 * (w0 + w1) * dt);
    const Vec3 a0 = R * f0 + g, a1 = R1 * f1 + g;
    p += v * dt + (2.0 * a0 + a1) / 6.0 * dt * dt;
    v += 0.5 * (a0 + a1) * dt;
    R = R1;
  }
  const sim::TrajectoryState& s = d.truth[k0 + n];
  *pos_err = (p - s.p_I_in_G).norm();
  *rot_err_deg = so3::Log(R * s.R_G_I.transpose()).norm() * kRadToDeg;
}

TEST(RenderImu, IntegratingNoiseFreeSamplesReproducesTheTruth) {
  SequenceConfig cfg;
  cfg.seconds = 8.0;
  cfg.seed = 5;
  cfg.imu_white_noise = false;
  cfg.imu_bias_walk = false;
  SequenceData d;
  std::string err;
  ASSERT_TRUE(make_sequence_data(cfg, &d, &err)) << err;
  ASSERT_EQ(d.imu.size(), 1601U);
  // At rest the accelerometer reads -g rotated into the IMU frame, plus the bias.
  const Vec3 f_rest = d.truth[0].R_G_I.transpose() * Vec3(0, 0, 9.81) + d.bias[0].b_a;
  EXPECT_NEAR((d.imu[10].accel_m_s2 - f_rest).norm(), 0.0, 1e-12);
  EXPECT_NEAR((d.imu[10].gyro_rad_s - d.bias[0].b_g).norm(), 0.0, 1e-15);
  EXPECT_GT(d.bias[0].b_g.norm(), 0.0);
  double pe = 0, re = 0;
  integrate(d, 0, 1600, &pe, &re);  // 8 s of open-loop dead reckoning
  EXPECT_LT(pe, 0.02);
  EXPECT_LT(re, 0.02);
}

// The orbit, and both shapes in full motion from the first sample (the ground truth's first row has
// the motion's velocity): the samples are the exact derivatives there too.
TEST(RenderImu, OrbitAndMovingStartSamplesReproduceTheTruth) {
  for (const TrajectoryShape shape : {TrajectoryShape::kSines, TrajectoryShape::kOrbit})
    for (const double ramp : {1.5, 0.0}) {
      if (shape == TrajectoryShape::kSines && ramp > 0.0) continue;  // the test above
      SequenceConfig cfg;
      cfg.seconds = 8.0;
      cfg.seed = 5;
      cfg.trajectory = shaped(shape, ramp > 0.0 ? 1.0 : 0.0, ramp);
      cfg.imu_white_noise = false;
      cfg.imu_bias_walk = false;
      SequenceData d;
      std::string err;
      ASSERT_TRUE(make_sequence_data(cfg, &d, &err)) << err;
      const std::string what = std::string(to_string(shape)) + " ramp " + std::to_string(ramp);
      if (ramp == 0.0) {
        const RoomTrajectory traj(cfg.seed, cfg.trajectory);
        EXPECT_EQ(d.truth[0].v_I_in_G, traj.at(0.0).v_I_in_G) << what;
        EXPECT_GT(d.truth[0].v_I_in_G.norm(), 0.2) << what;
        // The first sample measures the motion's acceleration besides gravity.
        const Vec3 f_g = d.truth[0].R_G_I.transpose() * Vec3(0, 0, 9.81) + d.bias[0].b_a;
        EXPECT_NEAR((d.imu[0].accel_m_s2 - f_g - d.truth[0].R_G_I.transpose() * d.truth[0].a_I_in_G).norm(), 0.0, 1e-12)
            << what;
      }
      double pe = 0, re = 0;
      integrate(d, 0, 1600, &pe, &re);
      EXPECT_LT(pe, 0.02) << what;
      EXPECT_LT(re, 0.02) << what;
    }
}

TEST(RenderImu, NoisySamplesReproduceTheTruthWithinTheNoise) {
  SequenceConfig cfg;
  cfg.seconds = 4.0;
  cfg.seed = 9;
  SequenceData d;
  std::string err;
  ASSERT_TRUE(make_sequence_data(cfg, &d, &err)) << err;
  double pe = 0, re = 0;
  integrate(d, 200, 600, &pe, &re);  // 3 s while moving
  // ADIS16448 white noise over 3 s: ~1e-3 rad of attitude and a few cm of position at most.
  EXPECT_LT(pe, 0.1);
  EXPECT_LT(re, 0.3);
  // The noise is there and of the right size: per-sample accel noise sigma = 2e-3 * sqrt(200).
  double ss = 0;
  for (std::size_t k = 0; k < 180; ++k) {  // at rest
    const Vec3 f = d.truth[k].R_G_I.transpose() * Vec3(0, 0, 9.81) + d.bias[k].b_a;
    ss += (d.imu[k].accel_m_s2 - f).squaredNorm();
  }
  const double sigma = std::sqrt(ss / (3.0 * 180.0));
  EXPECT_NEAR(sigma, 2e-3 * std::sqrt(200.0), 0.2 * 2e-3 * std::sqrt(200.0));
}

}  // namespace
}  // namespace plv::render
