#pragma once
// plv_sim's summary.json: the study's scenario, settings and per-variant figures. The one place its
// schema lives (keys: docs/simulation.md, "summary.json"); written with nlohmann-json, so strings are
// escaped and a non-finite figure is null.
#include <string>

#include "plv/sim/monte_carlo.hpp"

namespace plv::sim {

/// What the summary says about the scenario besides cfg and the result.
struct SummaryScenario {
  double mean_observations_per_frame = 0.0;       ///< point observations per frame (run 0)
  double mean_line_observations_per_frame = 0.0;  ///< line observations per frame (run 0)
  double wall_time_s = 0.0;                       ///< wall time of the study
};

/// The summary document as text (pretty-printed, two-space indent, ends with a newline).
std::string summary_json(const MonteCarloConfig& cfg, const StudyResult& r, const SummaryScenario& s);

/// Write summary_json() to path. False with *error naming the file.
bool write_summary_json(const std::string& path, const MonteCarloConfig& cfg, const StudyResult& r,
                        const SummaryScenario& s, std::string* error);

}  // namespace plv::sim
