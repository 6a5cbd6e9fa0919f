#include "replay_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#ifdef PLV_HAVE_PLOT
#include "plv/plot/plot.hpp"
#endif

namespace plv::replay {
namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string stat_json(const Stat& s) {
  return "{\"mean\": " + num(s.mean) + ", \"p50\": " + num(s.p50) + ", \"p99\": " + num(s.p99) +
         ", \"max\": " + num(s.max) + "}";
}

std::string quoted(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      o += ' ';
    } else {
      o += c;
    }
  }
  return o + "\"";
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
  std::fprintf(f, "t_ns,decode_ms,points_ms,lines_ms,vps_ms,frontend_ms,backend_ms,total_ms\n");
  for (const FrameTiming& x : t) {
    std::fprintf(f, "%lld,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", static_cast<long long>(x.t_ns), x.decode_ms,
                 x.points_ms, x.lines_ms, x.vps_ms, x.frontend_ms, x.backend_ms, x.total_ms);
  }
  return std::fclose(f) == 0;
}

bool write_summary_json(const std::string& path, const RunInfo& info, const ReplayResult& r, const TrajectoryMetrics* m,
                        std::string* error) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) {
    if (error) *error = "cannot write " + path;
    return false;
  }
  const bool have = m && m->ok;
  std::string rpe = "[";
  if (have) {
    for (std::size_t i = 0; i < m->rpe.size(); ++i) {
      const plv::eval::RpeResult& e = m->rpe[i];
      rpe += std::string(i ? ", " : "") + "{\"distance_m\": " + num(e.distance_m) +
             ", \"pairs\": " + std::to_string(e.pairs) +
             ", \"translation_rmse_m\": " + (e.pairs ? num(e.translation_rmse_m) : "null") +
             ", \"rotation_rmse_deg\": " + (e.pairs ? num(e.rotation_rmse_deg) : "null") + "}";
    }
  }
  rpe += "]";
  std::fprintf(f, "{\n");
  std::fprintf(f, "  \"dataset\": %s,\n  \"variant\": %s,\n  \"init\": %s,\n  \"realtime\": %s,\n",
               quoted(info.dataset).c_str(), quoted(info.variant).c_str(), quoted(info.init).c_str(),
               info.realtime ? "true" : "false");
  std::fprintf(f, "  \"ok\": %s,\n  \"message\": %s,\n", r.ok ? "true" : "false", quoted(r.message).c_str());
  std::fprintf(f, "  \"frames\": %zu,\n  \"frames_dropped\": %llu,\n  \"frames_before_init\": %llu,\n", r.est.size(),
               static_cast<unsigned long long>(r.frames_dropped),
               static_cast<unsigned long long>(r.frames_before_init));
  std::fprintf(f, "  \"frames_static_hold\": %llu,\n", static_cast<unsigned long long>(r.frames_static_hold));
  std::fprintf(f, "  \"imu_dropped\": %llu,\n  \"t_init_ns\": %lld,\n", static_cast<unsigned long long>(r.imu_dropped),
               static_cast<long long>(r.t_init_ns));
  std::fprintf(f, "  \"ate_se3_m\": %s,\n  \"ate_posyaw_m\": %s,\n  \"rotation_rmse_deg\": %s,\n",
               have ? num(m->ate_se3.position_rmse_m).c_str() : "null",
               have ? num(m->ate_posyaw.position_rmse_m).c_str() : "null",
               have ? num(m->ate_se3.rotation_rmse_deg).c_str() : "null");
  std::fprintf(f, "  \"drift_max_m\": %s,\n  \"path_length_m\": %s,\n  \"rpe\": %s,\n",
               have ? num(m->drift_max_m).c_str() : "null", have ? num(m->path_length_m).c_str() : "null", rpe.c_str());
  std::fprintf(f, "  \"frame_ms\": %s,\n",
               stat_json(stat_of(column(r.timing, [](const FrameTiming& x) { return x.total_ms; }))).c_str());
  std::fprintf(f, "  \"frontend_ms\": %s,\n",
               stat_json(stat_of(column(r.timing, [](const FrameTiming& x) { return x.frontend_ms; }))).c_str());
  std::fprintf(f, "  \"backend_ms\": %s,\n",
               stat_json(stat_of(column(r.timing, [](const FrameTiming& x) { return x.backend_ms; }))).c_str());
  std::fprintf(f, "  \"tracks_used\": %llu,\n  \"lines_used\": %llu,\n  \"lines_vp_dropped\": %llu,\n",
               static_cast<unsigned long long>(r.tracks_used), static_cast<unsigned long long>(r.lines_used),
               static_cast<unsigned long long>(r.lines_vp_dropped));
  std::fprintf(f, "  \"vp_rows\": %llu,\n  \"updates\": %llu,\n", static_cast<unsigned long long>(r.vp_rows),
               static_cast<unsigned long long>(r.updates));
  std::fprintf(f, "  \"zupt_still_frames\": %llu,\n  \"zupt_applied\": %llu,\n  \"zupt_chi2\": %llu,\n",
               static_cast<unsigned long long>(r.zupt_still_frames), static_cast<unsigned long long>(r.zupt_applied),
               static_cast<unsigned long long>(r.zupt_chi2));
  std::fprintf(f, "  \"zupt_failures\": %llu\n}\n", static_cast<unsigned long long>(r.zupt_failures));
  return std::fclose(f) == 0;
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
              static_cast<unsigned long long>(r.frames_before_init), static_cast<unsigned long long>(r.imu_dropped));
  std::printf(
      "  filter                   %llu point tracks, %llu line tracks (%llu without their VP rows), %llu VP "
      "rows, %llu updates\n",
      static_cast<unsigned long long>(r.tracks_used), static_cast<unsigned long long>(r.lines_used),
      static_cast<unsigned long long>(r.lines_vp_dropped), static_cast<unsigned long long>(r.vp_rows),
      static_cast<unsigned long long>(r.updates));
  std::printf("  zero-velocity updates    %llu applied (%llu frames at rest, %llu refused by the gate, %llu failed)\n",
              static_cast<unsigned long long>(r.zupt_applied), static_cast<unsigned long long>(r.zupt_still_frames),
              static_cast<unsigned long long>(r.zupt_chi2), static_cast<unsigned long long>(r.zupt_failures));
  std::printf(
      "  rejected tracks          points: %llu short, %llu chi2, %llu geometry; lines: %llu chi2, %llu geometry\n",
      static_cast<unsigned long long>(r.tracks_too_short), static_cast<unsigned long long>(r.tracks_chi2),
      static_cast<unsigned long long>(r.tracks_geometry), static_cast<unsigned long long>(r.lines_chi2),
      static_cast<unsigned long long>(r.lines_geometry));
  if (r.frames_static_hold > 0) {
    std::printf("  standstill               %llu window frames output at the static estimate before the filter\n",
                static_cast<unsigned long long>(r.frames_static_hold));
  }
  if (m) {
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
  for (const std::string& w : r.warnings) std::printf("  warning: %s\n", w.c_str());
}

}  // namespace plv::replay
