#include "plv/app/latency_report.hpp"

#include "plv/app/accuracy_coverage.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "plv/app/health_output.hpp"
#include "plv/app/json_output.hpp"

#ifdef PLV_HAVE_PLOT
#include "plv/plot/plot.hpp"
#endif

namespace plv::latency {
namespace {

using plv::platform::FrameTiming;
using plv::platform::LatencyHistogram;
using plv::platform::LatencySummary;

double ms(std::int64_t ns) { return static_cast<double>(ns) / 1e6; }
double us(std::int64_t ns) { return static_cast<double>(ns) / 1e3; }

using plv::app::Json;
using plv::app::json_number;

/// {"count", "min", "p50", "p99", "p999", "max", "mean"} in ms or us.
Json summary_json(const LatencySummary& s, double (*unit)(std::int64_t)) {
  Json j;
  j["count"] = s.count;
  j["min"] = json_number(unit(s.min));
  j["p50"] = json_number(unit(s.p50));
  j["p99"] = json_number(unit(s.p99));
  j["p999"] = json_number(unit(s.p999));
  j["max"] = json_number(unit(s.max));
  j["mean"] = json_number(s.mean / (unit == ms ? 1e6 : 1e3));
  return j;
}

struct Stage {
  const char* name;    ///< table / json name
  const char* detail;  ///< what it measures
  const LatencyHistogram* h;
};

std::array<Stage, 8> stages(const LatencyRun& r) {
  const auto& H = *r.hist;
  return {{{"camera", "exposure stamp -> frame in the pool (PNG decode)", &H.camera},
           {"queue", "pool -> front end starts", &H.queue},
           {"frontend", "front end (points, lines, VPs)", &H.frontend},
           {"wait", "packet ready -> IMU past the frame", &H.wait},
           {"backend", "filter update", &H.backend},
           {"e2e", "exposure stamp -> pose with the frame published", &H.e2e},
           {"imu_to_pose", "IMU sample -> pose published", &H.imu_to_pose},
           {"loop_wake", "estimator loop wake-up latency", &H.loop_wake}}};
}

/// Stages measured from a sensor stamp: defined only when the replay is paced.
bool stamp_based(const char* name) {
  const std::string n = name;
  return n == "camera" || n == "e2e" || n == "imu_to_pose";
}

void row(std::FILE* out, const char* name, const LatencySummary& s, double (*unit)(std::int64_t)) {
  std::fprintf(out, "  %-14s %8llu %9.3f %9.3f %9.3f %9.3f %9.3f\n", name, static_cast<unsigned long long>(s.count),
               unit(s.min), unit(s.p50), unit(s.p99), unit(s.p999), unit(s.max));
}

}  // namespace

const char* dominant_stage(const FrameTiming& t) {
  const std::int64_t tick = t.e2e_ns - (t.camera_ns + t.queue_ns + t.frontend_ns + t.wait_ns + t.backend_ns);
  const std::array<std::pair<const char*, std::int64_t>, 6> s{{{"camera", t.camera_ns},
                                                               {"queue", t.queue_ns},
                                                               {"frontend", t.frontend_ns},
                                                               {"wait", t.wait_ns},
                                                               {"backend", t.backend_ns},
                                                               {"tick", tick}}};
  return std::max_element(s.begin(), s.end(), [](const auto& a, const auto& b) { return a.second < b.second; })->first;
}

void load_average(double out[3]) {
  out[0] = out[1] = out[2] = -1.0;
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf %lf %lf", &out[0], &out[1], &out[2]) != 3) out[0] = out[1] = out[2] = -1.0;
    std::fclose(f);
  }
}

void print_table(std::FILE* out, const LatencyRun& r) {
  std::fprintf(out, "\n%s: %s, variant %s, init %s, %s, %d stress threads, rt %s, loop %.0f Hz, %s\n",
               r.program.c_str(), r.dataset.c_str(), r.variant.c_str(), r.init.c_str(),
               r.paced ? "paced in real time" : "fast", r.stress_threads, r.rt ? "requested" : "off", r.rate_hz,
               r.live_camera    ? "live camera (driver conversion, no decode)"
               : !r.paced       ? "camera decodes in read"
               : r.decode_ahead ? "camera decodes ahead of release"
                                : "camera decodes at release (PNG decode in the camera stage)");
  std::fprintf(out, "  load average before %.2f %.2f %.2f, after %.2f %.2f %.2f\n", r.load_before[0], r.load_before[1],
               r.load_before[2], r.load_after[0], r.load_after[1], r.load_after[2]);
  std::fprintf(out, "  %-14s %8s %9s %9s %9s %9s %9s   [ms]\n", "stage", "count", "min", "p50", "p99", "p99.9", "max");
  for (const Stage& s : stages(r)) {
    if (!r.paced && stamp_based(s.name)) continue;
    row(out, s.name, s.h->summary(), ms);
  }
  if (!r.paced) {
    std::fprintf(out,
                 "  (fast mode: sensor stamps are not tied to the clock, so camera, e2e and imu_to_pose are "
                 "not defined)\n");
  }
  std::fprintf(out, "  %-14s %8s %9s %9s %9s %9s %9s   [us]\n", "", "", "min", "p50", "p99", "p99.9", "max");
  row(out, "timer_jitter", r.jitter->summary(), us);
  const plv::platform::PipelineStats& st = *r.stats;
  std::fprintf(
      out,
      "  frames read %llu, updated %llu; ring overflows %llu (pool %llu, packets %llu, IMU rings %llu, "
      "IMU queues %llu); loop overruns %llu\n",
      static_cast<unsigned long long>(st.frames_read), static_cast<unsigned long long>(st.frames_updated),
      static_cast<unsigned long long>(st.ring_overflows()), static_cast<unsigned long long>(st.frames_dropped_pool),
      static_cast<unsigned long long>(st.packets_dropped), static_cast<unsigned long long>(st.imu_ring_overflows),
      static_cast<unsigned long long>(st.imu_queue_overflows), static_cast<unsigned long long>(st.loop.overruns));
  std::fprintf(out,
               "  loop: %llu ticks, %llu early wakes (packets), %llu late starts; %llu frames updated between "
               "ticks\n",
               static_cast<unsigned long long>(st.loop.ticks), static_cast<unsigned long long>(st.loop.early_wakes),
               static_cast<unsigned long long>(st.loop.late_starts),
               static_cast<unsigned long long>(st.frames_updated_between_ticks));
  std::fprintf(out, "  timer jitter: %llu wake-ups at %.0f us, %llu overruns (cyclictest-style, concurrent)\n",
               static_cast<unsigned long long>(r.jitter->count()), us(r.jitter_interval_ns),
               static_cast<unsigned long long>(r.jitter_overruns));
  if (r.allocations_note != nullptr) {
    std::fprintf(out, "  estimator-thread allocations: %s\n", r.allocations_note);
  } else if (r.estimator_allocations < 0) {
    std::fprintf(out, "  estimator-thread allocations: not counted (the filter never started)\n");
  } else {
    std::fprintf(out, "  estimator-thread allocations after start-up: %ld (%s)\n", r.estimator_allocations,
                 r.allocations_hook_malloc ? "operator new and malloc" : "operator new only");
  }
  if (r.ate_se3_m >= 0) {
    const std::size_t poses = static_cast<std::size_t>(r.ate_poses), frames = static_cast<std::size_t>(r.frames_total);
    std::fprintf(out, "  ATE RMSE (SE3 aligned) over %zu poses of %zu frames: %.4f m\n", poses, frames, r.ate_se3_m);
    if (!plv::replay::accuracy_meaningful(poses, frames)) {
      std::fprintf(out,
                   "  warning: the ATE covers fewer than %zu poses or under %.0f %% of the frames: it does not "
                   "describe the run\n",
                   plv::replay::kMinAccuracyPoses, 100.0 * plv::replay::kMinAccuracyFraction);
    }
  }
  if (!r.paced) return;
  // Worst frames, attributed to the stage they spent most time in.
  std::vector<FrameTiming> w = r.frames;
  std::sort(w.begin(), w.end(), [](const FrameTiming& a, const FrameTiming& b) { return a.e2e_ns > b.e2e_ns; });
  const std::size_t n = std::min<std::size_t>(5, w.size());
  if (n > 0) {
    std::fprintf(out, "  worst frames [ms]: %-19s %7s %7s %7s %7s %7s %7s  %s\n", "stamp_ns", "e2e", "camera", "queue",
                 "fe", "wait", "backend", "mostly in");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const FrameTiming& t = w[i];
    std::fprintf(out, "                     %-19lld %7.2f %7.2f %7.2f %7.2f %7.2f %7.2f  %s\n",
                 static_cast<long long>(t.t_ns), ms(t.e2e_ns), ms(t.camera_ns), ms(t.queue_ns), ms(t.frontend_ns),
                 ms(t.wait_ns), ms(t.backend_ns), dominant_stage(t));
  }
  // Which stage the slowest 1 % are mostly in.
  const std::size_t tail = std::max<std::size_t>(1, w.size() / 100);
  if (!w.empty()) {
    std::fprintf(out, "  slowest %zu frames (1 %%) mostly in:", tail);
    for (const char* s : {"camera", "queue", "frontend", "wait", "backend", "tick"}) {
      std::size_t c = 0;
      for (std::size_t i = 0; i < tail && i < w.size(); ++i) c += std::string(dominant_stage(w[i])) == s ? 1 : 0;
      if (c > 0) std::fprintf(out, " %s %zu", s, c);
    }
    std::fprintf(out, "\n");
  }
}

bool write_latency_csv(const std::string& path, const LatencyRun& r, std::string* error) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) {
    if (error) *error = "cannot write " + path;
    return false;
  }
  std::fprintf(f, "stamp_ns,camera_ms,queue_ms,frontend_ms,wait_ms,backend_ms,e2e_ms,dominant\n");
  for (const FrameTiming& t : r.frames) {
    if (r.paced) {
      std::fprintf(f, "%lld,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%s\n", static_cast<long long>(t.t_ns), ms(t.camera_ns),
                   ms(t.queue_ns), ms(t.frontend_ns), ms(t.wait_ns), ms(t.backend_ns), ms(t.e2e_ns), dominant_stage(t));
    } else {  // fast: no stamp-based stages
      std::fprintf(f, "%lld,,%.6f,%.6f,%.6f,%.6f,,\n", static_cast<long long>(t.t_ns), ms(t.queue_ns),
                   ms(t.frontend_ns), ms(t.wait_ns), ms(t.backend_ns));
    }
  }
  return std::fclose(f) == 0;
}

bool write_summary_json(const std::string& path, const LatencyRun& r, std::string* error) {
  // The keys are documented in docs/platform.md ("plv_latency", summary.json); plv_live writes the same.
  const plv::platform::PipelineStats& st = *r.stats;
  Json j;
  j["dataset"] = r.dataset;
  j["variant"] = r.variant;
  plv::app::InitSummary init = r.init_summary;
  if (init.requested.empty()) init.requested = r.init;
  j["init"] = plv::app::init_summary_json(init);
  j["camera_decode"] = r.live_camera ? "live"
                       : !r.paced    ? "in read (fast)"
                                     : (r.decode_ahead ? "ahead of release" : "at release");
  j["paced"] = r.paced;
  j["stress_threads"] = r.stress_threads;
  j["rt_requested"] = r.rt;
  j["rate_hz"] = json_number(r.rate_hz);
  j["load_average_before"] = {json_number(r.load_before[0]), json_number(r.load_before[1]),
                              json_number(r.load_before[2])};
  j["load_average_after"] = {json_number(r.load_after[0]), json_number(r.load_after[1]), json_number(r.load_after[2])};
  for (const Stage& s : stages(r)) {
    const bool defined = r.paced || !stamp_based(s.name);
    j[std::string(s.name) + "_ms"] = defined ? summary_json(s.h->summary(), ms) : Json(nullptr);
  }
  j["timer_jitter_us"] = summary_json(r.jitter->summary(), us);
  j["timer_jitter_interval_us"] = json_number(us(r.jitter_interval_ns));
  j["timer_jitter_overruns"] = r.jitter_overruns;
  j["ring_overflows"] = st.ring_overflows();
  j["overflows"] = {{"pool", st.frames_dropped_pool},
                    {"packets", st.packets_dropped},
                    {"imu_rings", st.imu_ring_overflows},
                    {"imu_queues", st.imu_queue_overflows}};
  j["loop_overruns"] = st.loop.overruns;
  j["loop_missed_deadlines"] = st.loop.missed_deadlines;
  j["loop_ticks"] = st.loop.ticks;
  j["loop_early_wakes"] = st.loop.early_wakes;
  j["loop_late_starts"] = st.loop.late_starts;
  j["frames_updated_between_ticks"] = st.frames_updated_between_ticks;
  j["frames_read"] = st.frames_read;
  j["frames_updated"] = st.frames_updated;
  j["imu_samples"] = st.imu_samples;
  j["poses_published"] = st.poses_published;
  j["estimator_allocations"] = r.estimator_allocations < 0 ? Json(nullptr) : Json(r.estimator_allocations);
  j["allocation_counter"] = r.allocations_hook_malloc ? "operator new + malloc, estimator thread, after start-up"
                                                      : "operator new, estimator thread, after start-up";
  j["ate_se3_m"] = r.ate_se3_m >= 0 ? json_number(r.ate_se3_m) : Json(nullptr);
  j["ate_poses"] = r.ate_poses;
  j["ate_meaningful"] = r.ate_se3_m >= 0 && plv::replay::accuracy_meaningful(static_cast<std::size_t>(r.ate_poses),
                                                                             static_cast<std::size_t>(r.frames_total));
  if (r.findings != nullptr && r.health != nullptr) plv::app::add_health_json(j, *r.findings, *r.health, r.other_ok);
  return plv::app::write_json_file(path, j, error);
}

bool write_latency_png(const std::string& path, const LatencyRun& r, std::string* error) {
#ifdef PLV_HAVE_PLOT
  plv::plot::Figure fig;
  fig.width = 1400;
  fig.height = 600;
  fig.cols = 2;
  fig.title = r.dataset + " (" + (r.paced ? "paced" : "fast") + ", " + std::to_string(r.stress_threads) + " stress)";
  // Panel 1: per-frame histograms, 1 ms bins.
  auto& h = fig.panels.emplace_back();
  h.title = "per-frame latency";
  h.xlabel = "latency [ms]";
  h.ylabel = "frames per 1 ms bin";
  double top = 1.0;
  for (const FrameTiming& t : r.frames) top = std::max({top, ms(t.e2e_ns), ms(t.frontend_ns), ms(t.queue_ns)});
  const int bins = static_cast<int>(std::ceil(top)) + 1;
  auto hist_series = [&](const char* label, std::int64_t FrameTiming::*field, plv::plot::Color c) {
    std::vector<double> cnt(static_cast<std::size_t>(bins), 0.0);
    for (const FrameTiming& t : r.frames) {
      const int b = std::clamp(static_cast<int>(ms(t.*field)), 0, bins - 1);
      cnt[static_cast<std::size_t>(b)] += 1.0;
    }
    plv::plot::Series s{label, {}, {}, c};
    for (int b = 0; b < bins; ++b) {
      s.x.push_back(b + 0.5);
      s.y.push_back(cnt[static_cast<std::size_t>(b)]);
    }
    return s;
  };
  if (r.paced) h.series.push_back(hist_series("e2e", &FrameTiming::e2e_ns, plv::plot::kRed));
  h.series.push_back(hist_series("front end", &FrameTiming::frontend_ns, plv::plot::kBlue));
  if (r.paced) h.series.push_back(hist_series("camera (decode)", &FrameTiming::camera_ns, plv::plot::kGreen));
  h.series.push_back(hist_series("backend", &FrameTiming::backend_ns, plv::plot::kPurple));
  h.y_min = 0.0;
  h.x_min = 0.0;
  const LatencyHistogram& widest = r.paced ? r.hist->e2e : r.hist->frontend;
  h.x_max = std::min(top + 1.0, 2.0 * ms(widest.quantile(0.99)) + 5.0);  // rare VM stalls off the right
  // Panel 2: latency against percentile ("nines": 1 = p90, 2 = p99, 3 = p99.9), log scale.
  auto& p = fig.panels.emplace_back();
  p.title = "percentiles (x = nines: 1 = p90, 2 = p99, 3 = p99.9)";
  p.xlabel = "-log10(1 - q)";
  p.ylabel = "latency [ms]";
  p.log_y = true;
  auto curve = [](const char* label, const LatencyHistogram& hh, double scale, plv::plot::Color c) {
    plv::plot::Series s{label, {}, {}, c};
    for (double x = 0.0; x <= 4.0 + 1e-9; x += 0.05) {
      const double q = 1.0 - std::pow(10.0, -x);
      s.x.push_back(x);
      s.y.push_back(static_cast<double>(hh.quantile(q)) * scale);
    }
    return s;
  };
  if (r.paced) p.series.push_back(curve("e2e (frames)", r.hist->e2e, 1e-6, plv::plot::kRed));
  p.series.push_back(curve("front end", r.hist->frontend, 1e-6, plv::plot::kBlue));
  if (r.paced) p.series.push_back(curve("imu -> pose", r.hist->imu_to_pose, 1e-6, plv::plot::kOrange));
  p.series.push_back(curve("timer jitter (VM)", *r.jitter, 1e-6, plv::plot::kBlack));
  return plv::plot::save_png(fig, path, error);
#else
  (void)path, (void)r;
  if (error) *error = "built without the plot library";
  return false;
#endif
}

}  // namespace plv::latency
