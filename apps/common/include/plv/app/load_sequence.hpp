#pragma once
// The steps the replay programs (plv_replay, plv_latency) share: check --variant and --init, load an ASL
// folder and settle the initialization mode against what it contains. Errors go to stderr, prefixed with
// the program.
#include <string>

#include "plv/drivers/euroc/dataset.hpp"
#include "plv/health/registry.hpp"
#include "plv/vio/engine.hpp"

namespace plv::replay {

/// The --variant and --init checks (for callers without a validating command line): false (message
/// printed) for a variant run_replay does not know or an --init other than static or gt.
bool check_run_options(const char* program, const std::string& variant, const std::string& init);

/// The engine's mode for a checked --init value ("gt" or "static").
inline plv::vio::InitMethod init_method(const std::string& init) {
  return init == "gt" ? plv::vio::InitMethod::kGroundTruth : plv::vio::InitMethod::kStatic;
}

/// Loads `dataset` into *seq. *init is "gt" or "static"; without an explicit --init (init_given false)
/// a folder without ground truth falls back to "static". Then the load-time checks (check_sequence:
/// calibration, first image size, dropped rows, streams) record into *findings (a local registry when
/// null); the findings are printed on stderr (at most kLoadConsoleLines, then how many more). False
/// (message printed) on a load failure, on --init gt without a ground truth, or when a check refused:
/// the run must not start (the refusals stay in *findings).
bool load_sequence(const char* program, const std::string& dataset, bool init_given, std::string* init,
                   plv::drivers::euroc::EurocSequence* seq, plv::health::Registry* findings = nullptr);

/// Distinct findings printed at load before "... and N more" (the rest are in summary.json).
inline constexpr int kLoadConsoleLines = 32;

}  // namespace plv::replay
