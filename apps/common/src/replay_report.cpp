#include "plv/app/replay_report.hpp"

#include "plv/app/accuracy_coverage.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "plv/app/health_output.hpp"
#include "plv/app/init_summary.hpp"
#include "plv/app/json_output.hpp"

#ifdef PLV_HAVE_PLOT
#include "plv/plot/plot.hpp"
#endif

namespace plv::replay {
namespace {

using plv::app::Json;
using plv::app::json_number;

Json stat_json(const Stat& s) {
  Json j;
  j["mean"] = json_number(s.mean);
  j["p50"] = json_number(s.p50);
  j["p99"] = json_number(s.p99);
  j["max"] = json_number(s.max);
  return j;
}

template <typename F>
std::vector<double> column(const std::vector<FrameTiming>& t, F f) {
  std::vector<double> v;
  v.reserve(t.size());
  for (const FrameTiming& x : t) v.push_back(f(x));
  return v;
}

}  // namespace

Stat stat_of(std::vector<double> v) {
  Stat s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  auto pct = [&](double p) {
    const std::size_t i = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size()))) - 1;
    return v[std::min(v.size() - 1, i)];
  };
  s.p50 = pct(50);
  s.p99 = pct(99);
  s.max = v.back();
  return s;
}

bool write_timing_csv(const std::string& path, const std::vector<FrameTiming>& t, std::string* error) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) {
    if (error) *error = "cannot write " + path;
    return false;
  }
  std::fprintf(f, "t_ns,decode_ms,points_ms,lines_ms,vps_ms,frontend_ms,backend_ms,total_ms,wait_ms\n");
  for (const FrameTiming& x : t) {
    std::fprintf(f, "%lld,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", static_cast<long long>(x.t_ns), x.decode_ms,
                 x.points_ms, x.lines_ms, x.vps_ms, x.frontend_ms, x.backend_ms, x.total_ms, x.wait_ms);
  }
  return std::fclose(f) == 0;
}

bool write_summary_json(const std::string& path, const RunInfo& info, const ReplayResult& r, const TrajectoryMetrics* m,
                        std::string* error) {
  // The keys are documented in docs/replay.md, "summary.json".
  const bool have = m && m->ok;
  Json rpe = Json::array();
  if (have) {
    for (const plv::eval::RpeResult& e : m->rpe) {
      Json x;
      x["distance_m"] = json_number(e.distance_m);
      x["pairs"] = e.pairs;
      x["translation_rmse_m"] = e.pairs ? json_number(e.translation_rmse_m) : Json(nullptr);
      x["rotation_rmse_deg"] = e.pairs ? json_number(e.rotation_rmse_deg) : Json(nullptr);
      rpe.push_back(x);
    }
  }
  auto metric = [&](double v) { return have ? json_number(v) : Json(nullptr); };
  Json j;
  j["dataset"] = info.dataset;
  j["variant"] = info.variant;
  j["init"] = plv::app::init_summary_json(r.init);
  j["realtime"] = info.realtime;
  j["ok"] = run_ok(r);  // set again (same value) by add_health_json below
  j["message"] = r.message;
  j["frames"] = r.est.size();
  j["frames_dropped"] = r.frames_dropped;
  j["frames_before_init"] = r.counters.frames_before_init;
  j["frames_static_hold"] = r.counters.frames_static_hold;
  j["imu_dropped"] = r.imu_dropped;
  j["t_init_ns"] = r.counters.t_init_ns;
  j["ate_se3_m"] = metric(have ? m->ate_se3.position_rmse_m : 0.0);
  j["ate_posyaw_m"] = metric(have ? m->ate_posyaw.position_rmse_m : 0.0);
  j["rotation_rmse_deg"] = metric(have ? m->ate_se3.rotation_rmse_deg : 0.0);
  j["drift_max_m"] = metric(have ? m->drift_max_m : 0.0);
  j["path_length_m"] = metric(have ? m->path_length_m : 0.0);
  j["rpe"] = rpe;
  j["frame_ms"] = stat_json(stat_of(column(r.timing, [](const FrameTiming& x) { return x.total_ms; })));
  j["frontend_ms"] = stat_json(stat_of(column(r.timing, [](const FrameTiming& x) { return x.frontend_ms; })));
  j["backend_ms"] = stat_json(stat_of(column(r.timing, [](const FrameTiming& x) { return x.backend_ms; })));
  j["tracks_used"] = r.counters.filter.tracks_used;
  j["lines_used"] = r.counters.filter.lines_used;
  j["lines_vp_dropped"] = r.counters.filter.lines_vp_dropped;
  j["vp_rows"] = r.counters.filter.vp_rows;
  j["updates"] = r.counters.filter.updates;
  j["zupt_still_frames"] = r.counters.zupt_still_frames;
  j["zupt_applied"] = r.counters.zupt.applied;
  j["zupt_chi2"] = r.counters.zupt.chi2;
  j["zupt_failures"] = r.counters.zupt.failed();
  j["frames_unusable"] = r.counters.frames_unusable;
  j["frames_frozen"] = r.counters.frames_frozen;
  plv::app::add_health_json(j, r.findings, r.health, r.ok);
  return plv::app::write_json_file(path, j, error);
}

bool write_trajectory_png(const std::string& path, const plv::eval::Trajectory& est, const plv::eval::Trajectory& gt,
                          const TrajectoryMetrics& m, const std::string& title, std::string* error) {
#ifdef PLV_HAVE_PLOT
  plv::plot::Figure fig;
  fig.width = 900;
  fig.height = 800;
  auto& ax = fig.panels.emplace_back();
  ax.title = title;
  ax.xlabel = "x [m]";
  ax.ylabel = "y [m]";
  ax.equal_aspect = true;
  plv::plot::Series g{"ground truth", {}, {}, plv::plot::kBlack};
  const TimeNs t0 = est.empty() ? 0 : est.front().t_ns, t1 = est.empty() ? 0 : est.back().t_ns;
  for (const plv::eval::StampedPose& p : gt) {
    if (p.t_ns < t0 || p.t_ns > t1) continue;
    g.x.push_back(p.p_I_in_W.x());
    g.y.push_back(p.p_I_in_W.y());
  }
  plv::plot::Series e{"estimate (SE3 aligned)", {}, {}, plv::plot::kRed};
  for (const plv::eval::StampedPose& p : est) {
    const Vec3 q = m.ate_se3.alignment.R * p.p_I_in_W + m.ate_se3.alignment.t;
    e.x.push_back(q.x());
    e.y.push_back(q.y());
  }
  ax.series.push_back(g);
  ax.series.push_back(e);
  return plv::plot::save_png(fig, path, error);
#else
  (void)path, (void)est, (void)gt, (void)m, (void)title;
  if (error) *error = "built without the plot library";
  return false;
#endif
}

void print_summary(const RunInfo& info, const ReplayResult& r, const TrajectoryMetrics* m) {
  std::printf("\nplv_replay: %s, variant %s, init %s%s\n", info.dataset.c_str(), info.variant.c_str(),
              info.init.c_str(), info.realtime ? ", real time" : ", as fast as possible");
  std::printf("  frames processed         %zu (dropped %llu, before initialization %llu); IMU samples dropped %llu\n",
              r.est.size(), static_cast<unsigned long long>(r.frames_dropped),
              static_cast<unsigned long long>(r.counters.frames_before_init),
              static_cast<unsigned long long>(r.imu_dropped));
  std::printf(
      "  filter                   %llu point tracks, %llu line tracks (%llu without their VP rows), %llu VP "
      "rows, %llu updates\n",
      static_cast<unsigned long long>(r.counters.filter.tracks_used),
      static_cast<unsigned long long>(r.counters.filter.lines_used),
      static_cast<unsigned long long>(r.counters.filter.lines_vp_dropped),
      static_cast<unsigned long long>(r.counters.filter.vp_rows),
      static_cast<unsigned long long>(r.counters.filter.updates));
  std::printf("  zero-velocity updates    %llu applied (%llu frames at rest, %llu refused by the gate, %llu failed)\n",
              static_cast<unsigned long long>(r.counters.zupt.applied),
              static_cast<unsigned long long>(r.counters.zupt_still_frames),
              static_cast<unsigned long long>(r.counters.zupt.chi2),
              static_cast<unsigned long long>(r.counters.zupt.failed()));
  std::printf(
      "  rejected tracks          points: %llu short, %llu chi2, %llu geometry; lines: %llu chi2, %llu geometry\n",
      static_cast<unsigned long long>(r.counters.filter.tracks_too_short),
      static_cast<unsigned long long>(r.counters.filter.tracks_chi2),
      static_cast<unsigned long long>(r.counters.filter.tracks_geometry_total()),
      static_cast<unsigned long long>(r.counters.filter.lines_chi2),
      static_cast<unsigned long long>(r.counters.filter.lines_geometry_total()));
  if (r.init.mode.empty()) {
    std::printf("  initialization           never (%llu attempts)\n", static_cast<unsigned long long>(r.init.attempts));
  } else {
    std::printf("  initialization           %s at %.2f s after the first frame (%llu attempts)\n", r.init.mode.c_str(),
                r.init.t_s, static_cast<unsigned long long>(r.init.attempts));
  }
  if (r.init.have_errors) {
    std::printf("  at initialization        gravity %.2f deg, velocity %.3f m/s, scale %+.1f %% (vs ground truth)\n",
                r.init.gravity_error_deg, r.init.speed_error_m_s, r.init.scale_error_pct);
  }
  if (r.counters.frames_static_hold > 0) {
    std::printf("  standstill               %llu window frames output at the static estimate before the filter\n",
                static_cast<unsigned long long>(r.counters.frames_static_hold));
  }
  if (m) {
    const std::size_t poses = static_cast<std::size_t>(std::max(m->pairs, 0));
    const std::size_t frames = static_cast<std::size_t>(r.frames_read);
    std::printf("  accuracy below over      %zu poses of %zu frames read (%.0f %%)\n", poses, frames,
                frames > 0 ? 100.0 * static_cast<double>(poses) / static_cast<double>(frames) : 0.0);
    if (!accuracy_meaningful(poses, frames)) {
      std::printf(
          "  warning: the accuracy figures cover fewer than %zu poses or under %.0f %% of the frames: they "
          "do not describe the run\n",
          kMinAccuracyPoses, 100.0 * kMinAccuracyFraction);
    }
    print_metrics(*m);
  } else {
    std::printf("  (no ground truth: no accuracy figures)\n");
  }
  const Stat fr = stat_of(column(r.timing, [](const FrameTiming& x) { return x.total_ms; }));
  const Stat fe = stat_of(column(r.timing, [](const FrameTiming& x) { return x.frontend_ms; }));
  const Stat be = stat_of(column(r.timing, [](const FrameTiming& x) { return x.backend_ms; }));
  std::printf("  per-frame time [ms]      mean     p50      p99      max\n");
  std::printf("    total (decode+fe+be)   %-8.2f %-8.2f %-8.2f %-8.2f\n", fr.mean, fr.p50, fr.p99, fr.max);
  std::printf("    front end              %-8.2f %-8.2f %-8.2f %-8.2f\n", fe.mean, fe.p50, fe.p99, fe.max);
  std::printf("    back end               %-8.2f %-8.2f %-8.2f %-8.2f\n", be.mean, be.p50, be.p99, be.max);
  if (info.realtime) {
    const Stat wt = stat_of(column(r.timing, [](const FrameTiming& x) { return x.wait_ms; }));
    std::printf("    wait for release       %-8.2f %-8.2f %-8.2f %-8.2f (pacing, not in total)\n", wt.mean, wt.p50,
                wt.p99, wt.max);
  }
  for (const std::string& w : r.warnings) std::printf("  warning: %s\n", w.c_str());
  if (r.warnings_left_out > 0) {
    std::printf("  ... and %llu more reader warnings not listed (every dropped row is counted above)\n",
                static_cast<unsigned long long>(r.warnings_left_out));
  }
  plv::app::print_health(stdout, r.findings, r.health);
  if (!run_ok(r)) std::printf("  run not ok%s\n", r.ok ? " (see the health findings above)" : "");
}

}  // namespace plv::replay
