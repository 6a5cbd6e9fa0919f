#pragma once
// A small closed-form scenario for functional filter tests (the consistency study uses the
// measurement-level simulator in core/sim): the IMU drives a circle of radius v/w at constant speed
// and yaw rate, with a forward-looking camera and points on a cylinder wall around the circle.
// Its noise comes from plv::sim::Rng, not the std distributions: under Clang they evaluate two `logl` per
// draw, a 128-bit software type on aarch64 (docs/results.md, CI), and their bits differ between libraries.
#include <cmath>
#include <vector>

#include "plv/estimator/filter.hpp"
#include "plv/sim/rng.hpp"

namespace plv::test {

struct CircleScenario {
  double speed = 1.0;     // m/s
  double yaw_rate = 0.3;  // rad/s
  double wall_radius = 7.0;
  int num_points = 300;
  double imu_rate = 200.0;
  double cam_rate = 20.0;
  double pixel_sigma = 1.0 / 458.0;
  ImuNoise noise;
  Vec3 g = Vec3(0, 0, -9.81);
  Extrinsics T_I_C;
  std::vector<Vec3> points;
  struct Segment {
    Vec3 a, b;
  };
  std::vector<Segment> lines;  ///< vertical and horizontal segments on the wall (Manhattan directions)

  explicit CircleScenario(unsigned seed = 1) {
    // Camera optical axis z along body x, camera x along -body y, camera y along -body z.
    T_I_C.R_I_C << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    T_I_C.p_C_in_I = Vec3(0.05, -0.02, 0.01);
    sim::Rng rng(seed);
    const Vec3 c = center();
    for (int i = 0; i < num_points; ++i) {
      const double a = rng.uniform(0.0, 2 * kPi);
      const double h = rng.uniform(-1.5, 2.5);
      points.push_back(c + Vec3(wall_radius * std::cos(a), wall_radius * std::sin(a), h));
    }
    for (int i = 0; i < 60; ++i) {
      const double a = 2 * kPi * i / 60.0;
      const Vec3 base = c + Vec3(wall_radius * std::cos(a), wall_radius * std::sin(a), 0.0);
      if (i % 2 == 0) {
        lines.push_back(Segment{base + Vec3(0, 0, -1.2), base + Vec3(0, 0, 2.2)});  // vertical
      } else {
        const Vec3 t(-std::sin(a), std::cos(a), 0.0);  // horizontal, along the wall
        lines.push_back(Segment{base + Vec3(0, 0, 1.5) - 0.6 * t, base + Vec3(0, 0, 1.5) + 0.6 * t});
      }
    }
  }

  double radius() const { return speed / yaw_rate; }
  Vec3 center() const { return Vec3(0, radius(), 0); }

  ImuState truth(double t) const {
    ImuState x;
    x.t_ns = s_to_ns(t);
    const double psi = yaw_rate * t;
    x.R_G_I = so3::Exp(Vec3(0, 0, psi));
    x.p_I_in_G = Vec3(radius() * std::sin(psi), radius() * (1 - std::cos(psi)), 0);
    x.v_I_in_G = speed * Vec3(std::cos(psi), std::sin(psi), 0);
    return x;
  }

  ImuSample imu(double t, sim::Rng* rng) const {
    ImuSample s;
    s.t_ns = s_to_ns(t);
    s.gyro_rad_s = Vec3(0, 0, yaw_rate);
    s.accel_m_s2 = Vec3(0, speed * yaw_rate, 9.81);  // centripetal minus gravity, body frame
    if (rng != nullptr) {
      s.gyro_rad_s += rng->normal3(noise.gyro_noise_density * std::sqrt(imu_rate));
      s.accel_m_s2 += rng->normal3(noise.accel_noise_density * std::sqrt(imu_rate));
    }
    return s;
  }

  /// Observations of the points visible from the truth at time t.
  int observe(double t, sim::Rng* rng, std::vector<PointObservation>& out) const {
    out.clear();
    const ImuState x = truth(t);
    const Mat3 R_G_C = x.R_G_I * T_I_C.R_I_C;
    const Vec3 p_C = x.p_I_in_G + x.R_G_I * T_I_C.p_C_in_I;
    for (int i = 0; i < static_cast<int>(points.size()); ++i) {
      const Vec3 pc = R_G_C.transpose() * (points[i] - p_C);
      if (pc.z() < 0.3 || pc.z() > 20.0) continue;
      Vec2 uv = pc.head<2>() / pc.z();
      if (std::abs(uv.x()) > 0.8 || std::abs(uv.y()) > 0.5) continue;
      if (rng != nullptr) uv += rng->normal2(pixel_sigma);
      out.push_back(PointObservation{static_cast<std::uint64_t>(i), uv});
    }
    return static_cast<int>(out.size());
  }

  /// Line observations (endpoints clipped to the field of view, VP of vertical lines).
  int observe_lines(double t, sim::Rng* rng, std::vector<LineObservation>& out) const {
    out.clear();
    const ImuState x = truth(t);
    const Mat3 R_G_C = x.R_G_I * T_I_C.R_I_C;
    const Vec3 p_C = x.p_I_in_G + x.R_G_I * T_I_C.p_C_in_I;
    for (int i = 0; i < static_cast<int>(lines.size()); ++i) {
      const Vec3 a = R_G_C.transpose() * (lines[i].a - p_C), b = R_G_C.transpose() * (lines[i].b - p_C);
      if (a.z() < 0.5 || b.z() < 0.5 || a.z() > 20.0 || b.z() > 20.0) continue;
      Vec2 ua = a.head<2>() / a.z(), ub = b.head<2>() / b.z();
      if (std::abs(ua.x()) > 0.8 || std::abs(ub.x()) > 0.8 || std::abs(ua.y()) > 0.6 || std::abs(ub.y()) > 0.6)
        continue;
      if ((ua - ub).norm() < 0.05) continue;
      LineObservation o;
      o.track_id = static_cast<std::uint64_t>(i);
      o.uv_s = ua;
      o.uv_e = ub;
      if (rng != nullptr) {
        o.uv_s += rng->normal2(pixel_sigma);
        o.uv_e += rng->normal2(pixel_sigma);
      }
      Vec3 dC = R_G_C.transpose() * (lines[i].b - lines[i].a);
      if (dC.z() < 0) dC = -dC;
      if (dC.z() > 0.2 * dC.norm()) {
        // A VP with an angular error of vp_sigma_rad, as a front end measures it on the sphere.
        const double vp_sigma_rad = 2.0 * pixel_sigma;
        if (rng != nullptr) dC = so3::Exp(rng->normal3(vp_sigma_rad)) * dC.normalized();
        o.has_vp = true;
        o.vp_uv = dC.head<2>() / dC.z();
        o.vp_sigma = vp_sigma_rad * (1.0 + o.vp_uv.squaredNorm());
      }
      out.push_back(o);
    }
    return static_cast<int>(out.size());
  }

  FilterConfig config(ErrorForm form) const {
    FilterConfig cfg;
    cfg.error_form = form;
    cfg.imu_noise = noise;
    cfg.gravity_in_G = g;
    cfg.T_I_C = T_I_C;
    cfg.pixel_sigma_norm = pixel_sigma;
    return cfg;
  }

  static Mat<15, 15> initial_covariance() {
    Mat<15, 15> P0 = Mat<15, 15>::Zero();
    P0.diagonal() << Vec3::Constant(1e-6), Vec3::Constant(1e-6), Vec3::Constant(1e-10), Vec3::Constant(1e-6),
        Vec3::Constant(1e-4);
    return P0;
  }
};

/// Drive a filter through the scenario for `seconds`; calls on_start() once the harness has set
/// itself up (nothing in the loop allocates except the filter, if it did) and on_frame(filter, t)
/// after each frame.
template <typename FilterT, typename OnFrame, typename OnStart>
void run_circle(const CircleScenario& sc, FilterT& f, double seconds, unsigned seed, OnFrame&& on_frame,
                OnStart&& on_start) {
  sim::Rng rng(seed);
  f.initialize(sc.truth(0.0), CircleScenario::initial_covariance());
  const int imu_per_cam = static_cast<int>(std::lround(sc.imu_rate / sc.cam_rate));
  const int steps = static_cast<int>(seconds * sc.imu_rate);
  std::vector<PointObservation> obs;
  obs.reserve(sc.points.size());
  std::vector<LineObservation> lobs;
  lobs.reserve(sc.lines.size());
  on_start();
  for (int k = 0; k <= steps; ++k) {
    const double t = k / sc.imu_rate;
    f.add_imu(sc.imu(t, &rng));
    if (k > 0 && k % imu_per_cam == 0) {
      const int n = sc.observe(t, &rng, obs);
      const int nl = f.config().use_lines ? sc.observe_lines(t, &rng, lobs) : 0;
      f.add_frame(s_to_ns(t), obs.data(), n, lobs.data(), nl);
      on_frame(f, t);
    }
  }
}

template <typename FilterT, typename OnFrame>
void run_circle(const CircleScenario& sc, FilterT& f, double seconds, unsigned seed, OnFrame&& on_frame) {
  run_circle(sc, f, seconds, seed, on_frame, [] {});
}

}  // namespace plv::test
