// Estimator kernels: one IMU propagation step, clone + marginalise, and the point update with
// 50 / 100 / 150 finished tracks, at window sizes N = 10, 20, 30.
//
//   build/host/apps/bench/bench_estimator --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
//
// The point update benchmark is one whole frame's update: triangulation, linearisation, null-space
// projection, chi-square gating, compression and the EKF covariance update, on tracks with lengths
// 5..N drawn from perturbed clone poses (so residuals carry pose error and the full gate runs).
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

#include "plv/estimator/filter.hpp"

namespace plv {
namespace {

template <int N>
struct UpdateFixture {
  static constexpr int kDim = 15 + 6 * N;
  std::array<CameraClone, N> clones;
  std::vector<PointTrack<N>> tracks;
  linalg::Buffer<kDim, kDim> P0;
  FilterConfig cfg;

  UpdateFixture(int num_tracks, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double sigma_th = 0.002, sigma_p = 0.01;
    std::array<CameraClone, N> truth;
    for (int s = 0; s < N; ++s) {
      // Forward motion at 1 m/s, 10 Hz, with a slow yaw.
      truth[s].R_G_C = so3::Exp(Vec3(0, 0.01 * s, 0));
      truth[s].p_C_in_G = Vec3(0.02 * s, 0.0, 0.1 * s);
      clones[s] = truth[s];
      retract_rt(ErrorForm::kRightInvariant, sigma_th * Vec3(n(rng), n(rng), n(rng)),
                 sigma_p * Vec3(n(rng), n(rng), n(rng)), clones[s].R_G_C, clones[s].p_C_in_G);
    }
    for (int t = 0; t < num_tracks; ++t) {
      const Vec3 p_f(4.0 * u(rng), 2.0 * u(rng), 6.0 + 4.0 * u(rng) + 0.1 * N);
      const int len = 5 + static_cast<int>((N - 5) * 0.5 * (u(rng) + 1.0));
      PointTrack<N> tr;
      tr.id = static_cast<std::uint64_t>(t);
      for (int s = N - len; s < N; ++s) {
        const Vec3 pc = truth[s].R_G_C.transpose() * (p_f - truth[s].p_C_in_G);
        tr.obs[s] = pc.head<2>() / pc.z() + cfg.pixel_sigma_norm * Vec2(n(rng), n(rng));
        tr.slot_mask |= std::uint64_t{1} << s;
      }
      tracks.push_back(tr);
    }
    // A covariance with the clone uncertainties and strong cross-correlations.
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
};

template <int N>
void BM_PointUpdate(benchmark::State& state) {
  using Fx = UpdateFixture<N>;
  auto fx = std::make_unique<Fx>(static_cast<int>(state.range(0)), 42);
  auto up = std::make_unique<MsckfUpdate<N, Fx::kDim>>(fx->cfg);
  auto P = std::make_unique<linalg::Buffer<Fx::kDim, Fx::kDim>>();
  linalg::GemmWorkspace ws;
  Vec<Fx::kDim> dx;
  int used = 0, rows = 0, compressed = 0;
  for (auto _ : state) {
    P->m() = fx->P0.m();  // fresh prior each frame (a 0.1 % part of the cost)
    up->begin();
    used = rows = 0;
    for (const auto& tr : fx->tracks) {
      const auto res = up->add_track(ErrorForm::kRightInvariant, tr, fx->clones, P->m(), ws);
      if (res.status == MsckfUpdate<N, Fx::kDim>::TrackStatus::kUsed) {
        ++used;
        rows += res.rows;
      }
    }
    compressed = up->compress();
    benchmark::DoNotOptimize(up->apply(P->m(), ws, dx));
    benchmark::ClobberMemory();
  }
  state.counters["tracks_used"] = used;
  state.counters["rows"] = rows;
  state.counters["rows_compressed"] = compressed;
}

template <int N>
void BM_ImuPropagationStep(benchmark::State& state) {
  // One 200 Hz IMU step of the mean and the IMU covariance block; the clone cross-covariance is
  // brought up to date once per frame (see BM_CloneMarginalize), so a step does not depend on N.
  FilterConfig cfg;
  auto f = std::make_unique<Filter<N>>(cfg);
  ImuState x0;
  f->initialize(x0, Mat<15, 15>::Identity() * 1e-4);
  // Fill the window so cross terms exist.
  for (int i = 1; i <= N; ++i) f->add_frame(s_to_ns(0.001 * i), nullptr, 0);
  TimeNs t = s_to_ns(0.001 * N);
  ImuSample s;
  s.accel_m_s2 = Vec3(0.1, 0.2, 9.81);
  s.gyro_rad_s = Vec3(0.01, 0.02, 0.3);
  for (auto _ : state) {
    t += 5'000'000;
    s.t_ns = t;
    f->add_imu(s);
    f->propagate_to(t);
  }
  benchmark::DoNotOptimize(f->imu());
}

template <int N>
void BM_CloneMarginalize(benchmark::State& state) {
  // A frame with no measurements on a full window: flush the propagated cross terms, marginalise
  // the oldest clone, clone the new pose.
  FilterConfig cfg;
  cfg.error_form = ErrorForm::kStandard;  // the state-dependent clone Jacobian (the costlier one)
  auto f = std::make_unique<Filter<N>>(cfg);
  ImuState x0;
  f->initialize(x0, Mat<15, 15>::Identity() * 1e-4);
  TimeNs t = 0;
  ImuSample s;
  s.accel_m_s2 = Vec3(0.1, 0.2, 9.81);
  for (auto _ : state) {
    t += 5'000'000;
    s.t_ns = t;
    f->add_imu(s);
    f->add_frame(t, nullptr, 0);
  }
  benchmark::DoNotOptimize(f->imu());
}

BENCHMARK_TEMPLATE(BM_ImuPropagationStep, 10);
BENCHMARK_TEMPLATE(BM_ImuPropagationStep, 20);
BENCHMARK_TEMPLATE(BM_ImuPropagationStep, 30);
BENCHMARK_TEMPLATE(BM_CloneMarginalize, 10)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_CloneMarginalize, 20)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_CloneMarginalize, 30)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_PointUpdate, 10)->Arg(50)->Arg(100)->Arg(150)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_PointUpdate, 20)->Arg(50)->Arg(100)->Arg(150)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_PointUpdate, 30)->Arg(50)->Arg(100)->Arg(150)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace plv

BENCHMARK_MAIN();
