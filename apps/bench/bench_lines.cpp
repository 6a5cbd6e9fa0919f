// Line and vanishing-point kernels at window size N = 20 (issue 3):
//   BM_LineTriangulation/vps   one line track: linear triangulation, LM refinement (with VP residuals
//                              when vps = 1) and the final checks
//   BM_LineUpdate/lines/vps    one frame's update with 30 or 50 finished line tracks, without or
//                              with their VPs: triangulation, linearisation, null-space projection,
//                              gating, compression and the EKF covariance update
//   BM_FrameUpdate             the whole frame: 100 point tracks + 30 line tracks with VPs
//                              (target: at most 1.5 ms median on the development machine)
//
//   build/host/apps/bench/bench_estimator --benchmark_filter='Line|Frame' --benchmark_repetitions=10
//       --benchmark_report_aggregates_only=true   (one command line)
#include <benchmark/benchmark.h>

#include <memory>

#include "window_fixture.hpp"

namespace plv {
namespace {

constexpr int kN = 20;
using Fx = bench::WindowFixture<kN>;
using Update = MsckfUpdate<kN, Fx::kDim>;

void BM_LineTriangulation(benchmark::State& state) {
  auto fx = std::make_unique<Fx>(7);
  const bool vps = state.range(0) != 0;
  const auto tracks = fx->line_tracks(50, vps);
  std::vector<std::vector<LineView>> views;
  for (const auto& tr : tracks) {
    auto& v = views.emplace_back();
    for (int s = 0; s < kN; ++s) {
      if (!((tr.slot_mask >> s) & 1U)) continue;
      const LineMeasurement& m = tr.obs[s];
      const double ratio = m.has_vp ? fx->cfg.line_sigma_norm / m.vp_sigma : 1.0;
      v.push_back(LineView{&fx->clones[s], m.uv_s, m.uv_e, m.has_vp, m.vp_uv, ratio * ratio});
    }
  }
  LineTriangulationOptions opt;
  opt.max_rms_residual = fx->cfg.max_reprojection_norm * fx->cfg.line_sigma_norm;
  std::size_t i = 0;
  int ok = 0, total = 0;
  for (auto _ : state) {
    const auto& v = views[i];
    OrthonormalLine o;
    const LineTriangulationStatus st = triangulate_line(v.data(), static_cast<int>(v.size()), opt, o);
    benchmark::DoNotOptimize(o);
    ok += st == LineTriangulationStatus::kOk ? 1 : 0;
    ++total;
    i = (i + 1) % views.size();
  }
  state.counters["ok_fraction"] = total > 0 ? static_cast<double>(ok) / total : 0.0;
}

struct FrameInput {
  std::vector<PointTrack<kN>> points;
  std::vector<LineTrack<kN>> lines;
};

void run_frame(benchmark::State& state, const Fx& fx, const FrameInput& in, bool vps) {
  auto up = std::make_unique<Update>(fx.cfg);
  auto P = std::make_unique<linalg::Buffer<Fx::kDim, Fx::kDim>>();
  linalg::GemmWorkspace ws;
  Vec<Fx::kDim> dx;
  int points = 0, lines = 0, rows = 0, vp_rows = 0, compressed = 0;
  for (auto _ : state) {
    P->m() = fx.P0.m();  // fresh prior each frame
    up->begin();
    points = lines = rows = vp_rows = 0;
    for (const auto& tr : in.points) {
      const auto res = up->add_track(ErrorForm::kRightInvariant, tr, fx.clones, P->m(), ws);
      if (res.status == Update::TrackStatus::kUsed) {
        ++points;
        rows += res.rows;
      }
    }
    for (const auto& tr : in.lines) {
      const auto res =
          up->add_line_track(ErrorForm::kRightInvariant, LineErrorForm::kGlobal, tr, fx.clones, P->m(), vps);
      if (res.status == Update::TrackStatus::kUsed) {
        ++lines;
        rows += res.rows;
        vp_rows += res.vp_rows;
      }
    }
    compressed = up->compress();
    benchmark::DoNotOptimize(up->apply(P->m(), ws, dx));
    benchmark::ClobberMemory();
  }
  state.counters["points_used"] = points;
  state.counters["lines_used"] = lines;
  state.counters["vp_rows"] = vp_rows;
  state.counters["rows"] = rows;
  state.counters["rows_compressed"] = compressed;
}

void BM_LineUpdate(benchmark::State& state) {
  auto fx = std::make_unique<Fx>(42);
  const bool vps = state.range(1) != 0;
  FrameInput in;
  in.lines = fx->line_tracks(static_cast<int>(state.range(0)), vps);
  run_frame(state, *fx, in, vps);
}

void BM_FrameUpdate(benchmark::State& state) {
  auto fx = std::make_unique<Fx>(42);
  FrameInput in;
  in.points = fx->point_tracks(100);
  in.lines = fx->line_tracks(30, true);
  run_frame(state, *fx, in, true);
}

BENCHMARK(BM_LineTriangulation)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LineUpdate)->Args({30, 0})->Args({30, 1})->Args({50, 0})->Args({50, 1})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FrameUpdate)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace plv
