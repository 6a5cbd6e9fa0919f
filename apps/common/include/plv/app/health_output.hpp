#pragma once
// The run's health in every program's outputs (docs/health.md "summary.json"): one mechanism for
// plv_replay, plv_latency and plv_live. A run's findings are one plv::health::Registry (the load-time
// checks and the engine's, merged) and its health the engine's plv::health::HealthSummary:
// - summary.json: "warnings": [{code, severity, source, message, count, first_t_s, last_t_s}...] (every
//   finding once, refusals first), "health": {final, degraded_s, lost_s, first_lost_t_s} and "ok";
// - the console: a health line and plv::health::format_console's finding lines;
// - health.csv next to the pose file: t_ns, state, reason per output pose.
#include <cstdio>
#include <string>
#include <vector>

#include "plv/app/json_output.hpp"
#include "plv/health/health_monitor.hpp"
#include "plv/health/pose_health.hpp"
#include "plv/health/registry.hpp"

namespace plv::app {

/// The run's verdict: other_ok (the program's own: it produced an estimate, its inputs could be read)
/// and plv::health::run_ok (no refusal recorded, the run never lost).
bool run_verdict(const plv::health::Registry& findings, const plv::health::HealthSummary& health, bool other_ok);

/// The "warnings" array (refusals first; first_t_s / last_t_s null for findings without a time).
Json warnings_json(const plv::health::Registry& findings);
/// The "health" object (first_lost_t_s null unless the run was ever lost).
Json health_json(const plv::health::HealthSummary& health);
/// Sets j["ok"] = run_verdict(findings, health, other_ok), j["warnings"], j["health"].
void add_health_json(Json& j, const plv::health::Registry& findings, const plv::health::HealthSummary& health,
                     bool other_ok);

/// "  health: final ok, degraded 0.00 s, lost 0.00 s[, first lost at t = .. s]; N warnings, M refusals"
/// then every distinct finding (format_console, at most max_lines).
void print_health(std::FILE* out, const plv::health::Registry& findings, const plv::health::HealthSummary& health,
                  int max_lines = 32);

/// A pose's reasons as health.csv writes them: the worst state's first reason leading, then the others,
/// joined by '|' (empty when ok).
std::string reasons_text(const plv::health::PoseHealth& p);

/// health.csv: "t_ns,state,reason" then one row per pose (reason empty when ok; several reasons joined
/// by '|', the worst state's first). False with *error naming the file.
bool write_health_csv(const std::string& path, const std::vector<plv::health::PoseHealth>& poses, std::string* error);

}  // namespace plv::app
