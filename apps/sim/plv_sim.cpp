// plv_sim: Monte-Carlo consistency study of PLV's filter on the simulated scenario of paper Sec. VII-A
// (ten loops around a 6 m circle, 200 point landmarks on two cylinder walls, 140 lines on a 14 m
// square wall, 100 Hz IMU, 10 Hz camera). See docs/simulation.md.
//
//   plv_sim [--runs M] [--variants msckf,iekf,plv-msckf,plv-iekf] [--seed S] [--loops L] [--threads T]
//           [--init per-form|common] [--out DIR] [--quiet]          (--help: every option)
//
// Prints a table per variant and writes to DIR: nees_<variant>.csv, rmse_<variant>.csv, summary.json,
// and (when built with OpenCV) nees_rmse.png and trajectory.png.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "plv/cli/cli.hpp"
#include "plv/sim/filter_study.hpp"
#include "sim_summary.hpp"
#ifdef PLV_HAVE_PLOT
#include "plv/plot/plot.hpp"
#endif

namespace {

using plv::sim::MonteCarloConfig;
using plv::sim::StudyResult;
using plv::sim::VariantResult;

struct Options {
  int runs = 30;
  int loops = 10;
  int threads = 2;
  std::uint64_t seed = 1;
  std::string variants = "msckf,iekf,plv-msckf,plv-iekf";
  std::string out = "out/sim";
  std::string init_name = "per-form";
  plv::sim::InitMode init = plv::sim::InitMode::kPerFilterForm;
  bool quiet = false;
};

// The comma-separated --variants list: every name known, none twice.
CLI::Validator variant_list() {
  return CLI::Validator(
      [](std::string& list) -> std::string {
        std::stringstream ss(list);
        std::string name;
        std::set<std::string> seen;
        while (std::getline(ss, name, ',')) {
          plv::sim::Variant v;
          if (!plv::sim::variant_from_name(name, v))
            return "unknown variant '" + name + "' (known: " + plv::sim::known_variant_names() + ")";
          if (!seen.insert(name).second) return "variant '" + name + "' given twice";
        }
        if (seen.empty()) return "no variants";
        return {};
      },
      "");
}

/// std::nullopt: parsed into o. Otherwise the exit status (0 after --help, 2 on a bad command line).
std::optional<int> parse(int argc, char** argv, Options& o) {
  CLI::App app{
      "Monte-Carlo consistency study of PLV's filter on the simulated scenario of paper Sec. VII-A (ten loops "
      "around a 6 m circle, point landmarks on two cylinder walls, lines on a square wall, 100 Hz IMU, 10 Hz "
      "camera). Prints a table per variant and writes nees_<variant>.csv, rmse_<variant>.csv, summary.json and "
      "(with OpenCV) nees_rmse.png, trajectory.png to DIR (docs/simulation.md). Exit status 3: some runs "
      "diverged.",
      "plv_sim"};
  plv::cli::setup(app);
  app.add_option("--runs", o.runs, "Monte-Carlo runs")->transform(plv::cli::integer(1, 100000))->type_name("M");
  app.add_option("--variants", o.variants,
                 "comma-separated filters: msckf (standard error form), iekf (right-invariant), with points; "
                 "pl-msckf, pl-iekf add lines; plv-msckf, plv-iekf add lines and vanishing points (default: the "
                 "paper's four)")
      ->check(variant_list())
      ->type_name("V,...");
  app.add_option("--seed", o.seed, "study seed: run r uses streams seeded from (S, r)")
      ->transform(plv::cli::unsigned_integer(0, std::numeric_limits<std::uint64_t>::max()))
      ->type_name("S");
  app.add_option("--loops", o.loops, "loops around the circle (paper: 10)")
      ->transform(plv::cli::integer(1, 1000))
      ->type_name("L");
  app.add_option("--threads", o.threads, "worker threads over runs; results do not depend on it")
      ->transform(plv::cli::integer(1, 256))
      ->type_name("T");
  app.add_option("--init", o.init_name,
                 "initial estimates. per-form: each filter's estimate is the truth perturbed in its own error "
                 "form, with P0 as given; common: one estimate for all variants (standard-form error), P0 mapped "
                 "into each filter's form")
      ->check(CLI::IsMember({"per-form", "common"}))
      ->type_name("MODE");
  app.add_option("--out", o.out, "output directory (created if missing)")->type_name("DIR");
  app.add_flag("--quiet", o.quiet, "no progress output");
  if (const auto rc = plv::cli::parse(app, argc, argv)) return rc;
  o.init = o.init_name == "common" ? plv::sim::InitMode::kCommonEstimate : plv::sim::InitMode::kPerFilterForm;
  return std::nullopt;
}

bool write_csvs(const std::filesystem::path& dir, const VariantResult& v, std::string& err) {
  const std::string name = v.variant.name;
  std::ofstream nees(dir / ("nees_" + name + ".csv"));
  std::ofstream rmse(dir / ("rmse_" + name + ".csv"));
  if (!nees || !rmse) {
    err = "cannot write CSV files in " + dir.string();
    return false;
  }
  nees << "t,nees_pose,nees_ori,nees_pos\n";
  rmse << "t,rmse_pos_m,rmse_ori_deg\n";
  char buf[160];
  for (const auto& s : v.steps) {
    std::snprintf(buf, sizeof(buf), "%.3f,%.6g,%.6g,%.6g\n", s.t_s, s.anees_pose, s.anees_ori, s.anees_pos);
    nees << buf;
    std::snprintf(buf, sizeof(buf), "%.3f,%.6g,%.6g\n", s.t_s, s.rmse_pos_m, s.rmse_ori_deg);
    rmse << buf;
  }
  return static_cast<bool>(nees) && static_cast<bool>(rmse);
}

#ifdef PLV_HAVE_PLOT
bool write_plots(const std::filesystem::path& dir, const StudyResult& r, std::string& err) {
  namespace pp = plv::plot;
  pp::Figure fig;
  fig.width = 1200;
  fig.height = 1100;
  fig.rows = 3;
  fig.title = "Monte-Carlo study: ANEES and RMSE (paper Fig. 2b/2c)";
  pp::Axes nees, rp, ro;
  nees.title = "Pose ANEES per degree of freedom (ideal 1)";
  nees.ylabel = "ANEES";
  rp.title = "Position RMSE";
  rp.ylabel = "RMSE [m]";
  ro.title = "Orientation RMSE";
  ro.ylabel = "RMSE [deg]";
  ro.xlabel = "time [s]";
  nees.xlabel = rp.xlabel = ro.xlabel;
  double t_end = 0.0;
  for (std::size_t i = 0; i < r.variants.size(); ++i) {
    const VariantResult& v = r.variants[i];
    pp::Series a, b, c;
    a.label = b.label = c.label = v.variant.name;
    a.color = b.color = c.color = pp::cycle_color(static_cast<int>(i));
    for (const auto& s : v.steps) {
      a.x.push_back(s.t_s);
      a.y.push_back(s.anees_pose);
      b.y.push_back(s.rmse_pos_m);
      c.y.push_back(s.rmse_ori_deg);
      t_end = std::max(t_end, s.t_s);
    }
    b.x = c.x = a.x;
    nees.series.push_back(std::move(a));
    rp.series.push_back(std::move(b));
    ro.series.push_back(std::move(c));
  }
  pp::Series one;
  one.label = "ideal";
  one.x = {0.0, t_end};
  one.y = {1.0, 1.0};
  one.color = pp::kGray;
  one.style = pp::Style::kDashed;
  nees.series.push_back(one);
  nees.y_min = 0.0;
  rp.y_min = 0.0;
  ro.y_min = 0.0;
  fig.panels = {nees, rp, ro};
  if (!pp::save_png(fig, (dir / "nees_rmse.png").string(), &err)) return false;

  pp::Figure top;
  top.width = 900;
  top.height = 900;
  pp::Axes ax;
  ax.title = "True trajectory, point and line landmarks (top view, paper Fig. 2a)";
  ax.xlabel = "x [m]";
  ax.ylabel = "y [m]";
  ax.equal_aspect = true;
  pp::Series traj, inner, outer;
  traj.label = "trajectory";
  traj.color = pp::kBlack;
  traj.thickness = 1;
  for (const auto& p : r.true_positions) {
    traj.x.push_back(p.x());
    traj.y.push_back(p.y());
  }
  inner.label = "points, inner wall";
  outer.label = "points, outer wall";
  inner.style = outer.style = pp::Style::kMarkers;
  inner.color = pp::kGreen;
  outer.color = pp::kRed;
  for (const auto& l : r.landmarks) {
    pp::Series& s = l.head<2>().norm() < 6.0 ? inner : outer;
    s.x.push_back(l.x());
    s.y.push_back(l.y());
  }
  ax.series = {traj, inner, outer};
  // Line landmarks, one series per segment (top view: vertical lines are dots).
  for (std::size_t j = 0; j < r.line_landmarks.size(); ++j) {
    const auto& l = r.line_landmarks[j];
    pp::Series s;
    s.label = j == 0 ? "lines (square wall)" : "";
    s.color = pp::kBlue;
    s.x = {l.a_in_G.x(), l.b_in_G.x()};
    s.y = {l.a_in_G.y(), l.b_in_G.y()};
    if (l.manhattan_axis == 2) s.style = pp::Style::kMarkers;
    ax.series.push_back(std::move(s));
  }
  top.panels = {ax};
  return pp::save_png(top, (dir / "trajectory.png").string(), &err);
}
#endif

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  if (const auto rc = parse(argc, argv, opt)) return *rc;

  MonteCarloConfig cfg;
  cfg.runs = opt.runs;
  cfg.seed = opt.seed;
  cfg.threads = opt.threads;
  cfg.sim.trajectory.loops = opt.loops;
  cfg.init_mode = opt.init;
  cfg.variants.clear();
  {
    std::stringstream ss(opt.variants);
    std::string name;
    while (std::getline(ss, name, ',')) {
      plv::sim::Variant v;
      if (!plv::sim::variant_from_name(name, v)) {
        std::fprintf(stderr, "plv_sim: unknown variant '%s' (known: %s)\n", name.c_str(),
                     plv::sim::known_variant_names());
        return 2;
      }
      cfg.variants.push_back(v);
    }
  }
  if (cfg.variants.empty()) {
    std::fprintf(stderr, "plv_sim: no variants\n");
    return 2;
  }
  if (!opt.quiet && isatty(fileno(stderr)) != 0) {
    cfg.progress = [](int done, int total) {
      std::fprintf(stderr, "\rplv_sim: run %d/%d", done, total);
      if (done == total) std::fprintf(stderr, "\n");
      std::fflush(stderr);
    };
  }

  const std::filesystem::path out(opt.out);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) {
    std::fprintf(stderr, "plv_sim: cannot create %s: %s\n", opt.out.c_str(), ec.message().c_str());
    return 1;
  }

  // Scenario summary from run 0's dataset (visibility depends on the truth only: same for every run).
  const plv::sim::SimDataset d0 = plv::sim::simulate_run(cfg.sim, cfg.seed, 0);
  const double n_frames = static_cast<double>(std::max<std::size_t>(1, d0.frames.size()));
  const double mean_obs = static_cast<double>(d0.observations.size()) / n_frames;
  const double mean_lines = static_cast<double>(d0.line_observations.size()) / n_frames;
  std::size_t vp_obs = 0;
  for (const auto& o : d0.line_observations) vp_obs += o.has_vp ? 1 : 0;
  const double mean_vps = static_cast<double>(vp_obs) / n_frames;
  std::printf(
      "plv_sim: %d loops of r = %.1f m at %.2f m/s (%.0f s), %zu landmarks, %.0f Hz IMU, %.0f Hz camera, "
      "%.1f points/frame, window %d\n",
      cfg.sim.trajectory.loops, cfg.sim.trajectory.radius_m, cfg.sim.trajectory.speed_m_s(),
      cfg.sim.trajectory.duration_s(), d0.landmarks.size(), cfg.sim.imu.rate_hz,
      cfg.sim.imu.rate_hz / cfg.sim.imu_per_frame, mean_obs, plv::sim::kSimWindow);
  std::printf(
      "plv_sim: %zu line landmarks, %.1f lines/frame (%.1f with a VP), line endpoint noise %.1f px, VP noise %.2f "
      "deg\n",
      d0.line_landmarks.size(), mean_lines, mean_vps, cfg.sim.camera.pixel_sigma_px,
      cfg.sim.vp_sigma_rad * 180.0 / 3.141592653589793);
  std::printf("plv_sim: %d runs, seed %llu, %d threads, initial estimates: %s\n", cfg.runs,
              static_cast<unsigned long long>(cfg.seed), cfg.threads, plv::sim::to_string(cfg.init_mode));
  std::fflush(stdout);

  const auto t0 = std::chrono::steady_clock::now();
  StudyResult res;
  try {
    res = plv::sim::run_study(cfg);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "plv_sim: study failed: %s\n", e.what());
    return 1;
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::printf("\nANEES per degree of freedom (ideal 1): whole-run mean [min, max over time]; RMSE over all steps\n");
  std::printf("%-8s %5s  %-22s %-22s %-22s %12s %14s\n", "variant", "runs", "pose", "orientation", "position",
              "RMSE pos [m]", "RMSE ori [deg]");
  int failed = 0;
  for (const VariantResult& v : res.variants) {
    char p[32], o[32], q[32];
    std::snprintf(p, sizeof(p), "%.3f [%.2f, %.2f]", v.anees_pose, v.anees_pose_min, v.anees_pose_max);
    std::snprintf(o, sizeof(o), "%.3f [%.2f, %.2f]", v.anees_orientation, v.anees_orientation_min,
                  v.anees_orientation_max);
    std::snprintf(q, sizeof(q), "%.3f [%.2f, %.2f]", v.anees_position, v.anees_position_min, v.anees_position_max);
    std::printf("%-8s %5d  %-22s %-22s %-22s %12.4f %14.4f\n", v.variant.name.c_str(), v.runs, p, o, q,
                v.rmse_position_m, v.rmse_orientation_deg);
    failed += v.failed_runs;
  }
  for (const VariantResult& v : res.variants) {
    std::printf("%-8s tracks used %llu, rejected by chi2 gate %llu, by geometry %llu; updates %llu\n",
                v.variant.name.c_str(), static_cast<unsigned long long>(v.tracks_used),
                static_cast<unsigned long long>(v.tracks_chi2), static_cast<unsigned long long>(v.tracks_geometry),
                static_cast<unsigned long long>(v.updates));
    if (v.variant.use_lines) {
      std::printf("%-8s lines used %llu, rejected by chi2 gate %llu, by geometry %llu; VP rows %llu\n",
                  v.variant.name.c_str(), static_cast<unsigned long long>(v.lines_used),
                  static_cast<unsigned long long>(v.lines_chi2), static_cast<unsigned long long>(v.lines_geometry),
                  static_cast<unsigned long long>(v.vp_rows));
    }
    for (const std::string& f : v.failures) std::printf("%-8s FAILED %s\n", v.variant.name.c_str(), f.c_str());
  }
  std::printf("wall time %.1f s\n", wall_s);

  std::string err;
  for (const VariantResult& v : res.variants) {
    if (!write_csvs(out, v, err)) {
      std::fprintf(stderr, "plv_sim: %s\n", err.c_str());
      return 1;
    }
  }
  plv::sim::SummaryScenario scenario;
  scenario.mean_observations_per_frame = mean_obs;
  scenario.mean_line_observations_per_frame = mean_lines;
  scenario.wall_time_s = wall_s;
  if (!plv::sim::write_summary_json((out / "summary.json").string(), cfg, res, scenario, &err)) {
    std::fprintf(stderr, "plv_sim: %s\n", err.c_str());
    return 1;
  }
#ifdef PLV_HAVE_PLOT
  if (!write_plots(out, res, err)) {
    std::fprintf(stderr, "plv_sim: plots: %s\n", err.c_str());
    return 1;
  }
  std::printf("wrote %s/{nees,rmse}_<variant>.csv, summary.json, nees_rmse.png, trajectory.png\n", opt.out.c_str());
#else
  std::printf("wrote %s/{nees,rmse}_<variant>.csv, summary.json (built without OpenCV: no figures)\n", opt.out.c_str());
#endif
  if (failed > 0) {
    std::fprintf(stderr, "plv_sim: %d run(s) diverged and were excluded\n", failed);
    return 3;
  }
  return 0;
}
