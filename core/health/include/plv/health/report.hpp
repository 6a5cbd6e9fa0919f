#pragma once
// Listing a registry for the console and for summary.json (docs/health.md). These run once at the end
// of a run (or on a console thread), not in the estimator thread: they allocate.
#include <cstdint>
#include <string>
#include <vector>

#include "plv/health/registry.hpp"

namespace plv::health {

/// One finding as plain strings and numbers: what a JSON writer needs (the apps map it to
/// nlohmann::json; core/health does not depend on a JSON library).
struct FindingRecord {
  std::string code;      ///< to_string(Code), e.g. "imu_gap"
  std::string severity;  ///< "refusal" | "warning"
  std::string source;
  std::string message;
  std::uint64_t count = 0;
  bool has_time = false;
  double first_t_s = 0.0;  ///< valid if has_time
  double last_t_s = 0.0;
};

/// Refusals first, then warnings, each in recording order.
std::vector<FindingRecord> records(const Registry& reg);

/// Console text: each distinct finding once with its count ("refusal [imu_gap] imu0/data.csv: ... (x12,
/// t 1.2 .. 9.8 s)"), at most max_lines of them (refusals first), then "... and N more distinct findings
/// (M occurrences)" when some were left out, and a line for registry overflow (Registry::dropped()).
/// Empty when there is nothing to say.
std::string format_console(const Registry& reg, int max_lines = 32);

}  // namespace plv::health
