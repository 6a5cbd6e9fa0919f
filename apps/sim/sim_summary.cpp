#include "sim_summary.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "plv/sim/filter_study.hpp"

namespace plv::sim {
namespace {

using Json = nlohmann::ordered_json;  // keys in the order written here

// JSON has no NaN or infinity: a figure that is not finite (e.g. no successful run) is null.
Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json variant_json(const VariantResult& v) {
  Json j;
  j["error_form"] = plv::to_string(v.variant.form);
  j["runs"] = v.runs;
  j["failed_runs"] = v.failed_runs;
  j["anees_pose"] = number(v.anees_pose);
  j["anees_pose_min"] = number(v.anees_pose_min);
  j["anees_pose_max"] = number(v.anees_pose_max);
  j["anees_orientation"] = number(v.anees_orientation);
  j["anees_orientation_min"] = number(v.anees_orientation_min);
  j["anees_orientation_max"] = number(v.anees_orientation_max);
  j["anees_position"] = number(v.anees_position);
  j["anees_position_min"] = number(v.anees_position_min);
  j["anees_position_max"] = number(v.anees_position_max);
  j["rmse_position_m"] = number(v.rmse_position_m);
  j["rmse_orientation_deg"] = number(v.rmse_orientation_deg);
  j["tracks_used"] = v.tracks_used;
  j["tracks_rejected_chi2"] = v.tracks_chi2;
  j["tracks_rejected_geometry"] = v.tracks_geometry;
  j["updates"] = v.updates;
  j["uses_lines"] = v.variant.use_lines;
  j["uses_vps"] = v.variant.use_vps;
  j["lines_used"] = v.lines_used;
  j["lines_rejected_chi2"] = v.lines_chi2;
  j["lines_rejected_geometry"] = v.lines_geometry;
  j["vp_rows"] = v.vp_rows;
  return j;
}

}  // namespace

std::string summary_json(const MonteCarloConfig& cfg, const StudyResult& r, const SummaryScenario& s) {
  const SimConfig& sim = cfg.sim;
  Json scenario;
  scenario["loops"] = sim.trajectory.loops;
  scenario["radius_m"] = number(sim.trajectory.radius_m);
  scenario["duration_s"] = number(sim.trajectory.duration_s());
  scenario["speed_m_s"] = number(sim.trajectory.speed_m_s());
  scenario["imu_rate_hz"] = number(sim.imu.rate_hz);
  scenario["camera_rate_hz"] = number(sim.imu.rate_hz / sim.imu_per_frame);
  scenario["landmarks"] = r.landmarks.size();
  scenario["mean_observations_per_frame"] = number(s.mean_observations_per_frame);
  scenario["line_landmarks"] = r.line_landmarks.size();
  scenario["mean_line_observations_per_frame"] = number(s.mean_line_observations_per_frame);
  scenario["vp_sigma_rad"] = number(sim.vp_sigma_rad);
  scenario["window"] = kSimWindow;

  Json doc;
  doc["scenario"] = scenario;
  doc["runs"] = cfg.runs;
  doc["seed"] = cfg.seed;
  doc["init_mode"] = plv::sim::to_string(cfg.init_mode);
  doc["wall_time_s"] = number(s.wall_time_s);
  Json variants = Json::object();
  for (const VariantResult& v : r.variants) variants[v.variant.name] = variant_json(v);
  doc["variants"] = variants;
  return doc.dump(2) + "\n";
}

bool write_summary_json(const std::string& path, const MonteCarloConfig& cfg, const StudyResult& r,
                        const SummaryScenario& s, std::string* error) {
  std::string text;
  try {
    text = summary_json(cfg, r, s);
  } catch (const nlohmann::json::exception& e) {  // e.g. a name that is not UTF-8
    *error = "cannot write " + path + ": " + e.what();
    return false;
  }
  std::ofstream f(path, std::ios::binary);
  if (!f) {
    *error = "cannot create " + path + ": " + std::strerror(errno);
    return false;
  }
  f << text;
  f.close();
  if (!f) {
    *error = "cannot write " + path;
    return false;
  }
  return true;
}

}  // namespace plv::sim
