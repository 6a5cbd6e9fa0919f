// Estimator kernels: one IMU propagation step, clone + marginalise, and the point update with
// 50 / 100 / 150 finished tracks, at window sizes N = 10, 20, 30. Lines, VPs and the whole frame:
// bench_lines.cpp (same program).
//
//   build/host/apps/bench/bench_estimator --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
//
// The point update benchmark is one whole frame's update: triangulation, linearisation, null-space
// projection, chi-square gating, compression and the EKF covariance update, on tracks with lengths
// 5..N drawn from perturbed clone poses (so residuals carry pose error and the full gate runs).
#include <benchmark/benchmark.h>

#include <memory>

#include "window_fixture.hpp"

namespace plv {
namespace {

template <int N>
void BM_PointUpdate(benchmark::State& state) {
  using Fx = bench::WindowFixture<N>;
  auto fx = std::make_unique<Fx>(42);
  const auto tracks = fx->point_tracks(static_cast<int>(state.range(0)));
  auto up = std::make_unique<MsckfUpdate<N, Fx::kDim>>(fx->cfg);
  auto P = std::make_unique<linalg::Buffer<Fx::kDim, Fx::kDim>>();
  linalg::GemmWorkspace ws;
  Vec<Fx::kDim> dx;
  int used = 0, rows = 0, compressed = 0;
  for (auto _ : state) {
    P->m() = fx->P0.m();  // fresh prior each frame (a 0.1 % part of the cost)
    up->begin();
    used = rows = 0;
    for (const auto& tr : tracks) {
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
