#pragma once
// Benchmark input: a full window of N perturbed camera clones moving forward at 1 m/s and 10 Hz,
// a covariance with clone uncertainties and strong cross-correlations, and finished point and line
// tracks (lengths 5..N) observed from the TRUE poses with noise, so residuals carry pose error and
// the full chi-square gate runs.
#include <array>
#include <memory>
#include <random>
#include <vector>

#include "plv/estimator/filter_impl.hpp"  // the benchmarks instantiate N = 10 and 30, and MsckfUpdate<N>

namespace plv::bench {

template <int N>
struct WindowFixture {
  static constexpr int kDim = 15 + 6 * N;
  std::array<CameraClone, N> truth;
  std::array<CameraClone, N> clones;
  linalg::Buffer<kDim, kDim> P0;
  FilterConfig cfg;
  std::mt19937_64 rng;
  std::normal_distribution<double> n{0.0, 1.0};
  std::uniform_real_distribution<double> u{-1.0, 1.0};

  explicit WindowFixture(unsigned seed) : rng(seed) {
    const double sigma_th = 0.002, sigma_p = 0.01;
    for (int s = 0; s < N; ++s) {
      truth[s].R_G_C = so3::Exp(Vec3(0, 0.01 * s, 0));  // slow yaw
      truth[s].p_C_in_G = Vec3(0.02 * s, 0.0, 0.1 * s);
      clones[s] = truth[s];
      retract_rt(ErrorForm::kRightInvariant, sigma_th * gauss3(), sigma_p * gauss3(), clones[s].R_G_C,
                 clones[s].p_C_in_G);
    }
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(kDim, kDim);
    for (int i = 0; i < kDim; ++i)
      for (int j = 0; j <= i; ++j) J(i, j) = 0.1 * n(rng);
    Eigen::MatrixXd P = 1e-4 * J * J.transpose();
    for (int s = 0; s < N; ++s) {
      P.block<3, 3>(15 + 6 * s, 15 + 6 * s) += sigma_th * sigma_th * Mat3::Identity();
      P.block<3, 3>(18 + 6 * s, 18 + 6 * s) += sigma_p * sigma_p * Mat3::Identity();
    }
    P.diagonal().head<15>().array() += 1e-4;
    P0.m() = P;
  }

  Vec3 gauss3() {
    const double a = n(rng), b = n(rng), c = n(rng);
    return Vec3(a, b, c);
  }
  int track_length() { return 5 + static_cast<int>((N - 5) * 0.5 * (u(rng) + 1.0)); }

  Vec2 project(int s, const Vec3& p_in_G) const {
    const Vec3 pc = truth[s].R_G_C.transpose() * (p_in_G - truth[s].p_C_in_G);
    return pc.head<2>() / pc.z();
  }

  std::vector<PointTrack<N>> point_tracks(int count) {
    std::vector<PointTrack<N>> out;
    for (int t = 0; t < count; ++t) {
      const Vec3 p_f(4.0 * u(rng), 2.0 * u(rng), 6.0 + 4.0 * u(rng) + 0.1 * N);
      const int len = track_length();
      PointTrack<N> tr;
      tr.id = static_cast<std::uint64_t>(t);
      for (int s = N - len; s < N; ++s) {
        tr.obs[s] = project(s, p_f) + cfg.pixel_sigma_norm * Vec2(n(rng), n(rng));
        tr.slot_mask |= std::uint64_t{1} << s;
      }
      out.push_back(tr);
    }
    return out;
  }

  /// Segments in front of the window along the three axes of a Manhattan frame turned against the
  /// camera (so all three VPs are finite), with VPs of 2 px angular sigma when with_vps; every fifth
  /// line is oblique (no VP).
  std::vector<LineTrack<N>> line_tracks(int count, bool with_vps) {
    std::vector<LineTrack<N>> out;
    const double vp_sigma = 2.0 * cfg.pixel_sigma_norm;
    for (int t = 0; t < count; ++t) {
      const int axis = t % 5 == 4 ? -1 : t % 3;
      const Mat3 R_G_M = so3::Exp(Vec3(0.5, 0.6, 0.3));
      const Vec3 dir = axis >= 0 ? Vec3(R_G_M.col(axis)) : Vec3(1.0, 1.0, 0.3).normalized();
      const Vec3 c(3.0 * u(rng), 1.5 * u(rng), 7.0 + 3.0 * u(rng) + 0.1 * N);
      const Vec3 a = c - 0.8 * dir, b = c + 0.8 * dir;
      const int len = track_length();
      LineTrack<N> tr;
      tr.id = static_cast<std::uint64_t>(t);
      for (int s = N - len; s < N; ++s) {
        LineMeasurement& m = tr.obs[s];
        m.uv_s = project(s, a) + cfg.line_sigma_norm * Vec2(n(rng), n(rng));
        m.uv_e = project(s, b) + cfg.line_sigma_norm * Vec2(n(rng), n(rng));
        const Vec3 dC = truth[s].R_G_C.transpose() * dir;
        if (with_vps && axis >= 0 && std::abs(dC.z()) > 0.17) {
          m.has_vp = true;
          m.vp_uv = dC.head<2>() / dC.z();
          m.vp_sigma = vp_sigma * (1.0 + m.vp_uv.squaredNorm());
          m.vp_uv += m.vp_sigma * Vec2(n(rng), n(rng));
        }
        tr.slot_mask |= std::uint64_t{1} << s;
      }
      out.push_back(tr);
    }
    return out;
  }
};

}  // namespace plv::bench
