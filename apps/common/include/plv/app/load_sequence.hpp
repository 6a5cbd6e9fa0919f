#pragma once
// The steps the replay programs (plv_replay, plv_latency) share: check --variant and --init, load an ASL
// folder and settle the initialization mode against what it contains. Errors go to stderr, prefixed with
// the program.
#include <string>
#include <vector>

#include "plv/drivers/euroc/dataset.hpp"
#include "plv/health/registry.hpp"
#include "plv/vio/engine.hpp"

namespace plv::replay {

/// The --variant and --init checks (for callers without a validating command line): false (message
/// printed) for a variant run_replay does not know or an --init other than static, gt, dynamic or auto.
bool check_run_options(const char* program, const std::string& variant, const std::string& init);

/// The engine's mode for a checked --init value ("gt", "static", "dynamic" or "auto").
inline plv::vio::InitMethod init_method(const std::string& init) {
  if (init == "gt") return plv::vio::InitMethod::kGroundTruth;
  if (init == "dynamic") return plv::vio::InitMethod::kDynamic;
  if (init == "auto") return plv::vio::InitMethod::kAuto;
  return plv::vio::InitMethod::kStatic;
}

/// The --init values, for the command lines' IsMember checks.
inline std::vector<std::string> init_names() { return {"auto", "static", "dynamic", "gt"}; }

/// --start S: drops the frames in the first S seconds (from the first frame) and the IMU samples before
/// the first frame kept, so the run starts at S as if the recording began there. The ground truth is kept
/// (scoring). False (message printed) when S leaves no frame.
bool apply_start(const char* program, double start_s, plv::drivers::euroc::EurocSequence* seq);

/// Loads `dataset` into *seq. *init is one of init_names(); without an explicit --init (init_given false)
/// a default of "gt" falls back to "auto" on a folder without ground truth (gt is never a silent
/// default). Then the load-time checks (check_sequence: calibration, first image size, dropped rows,
/// streams) record into *findings (a local registry when null); the findings are printed on stderr (at
/// most kLoadConsoleLines, then how many more). False (message printed) on a load failure, on --init gt
/// without a ground truth, or when a check refused: the run must not start (the refusals stay in
/// *findings).
bool load_sequence(const char* program, const std::string& dataset, bool init_given, std::string* init,
                   plv::drivers::euroc::EurocSequence* seq, plv::health::Registry* findings = nullptr);

/// Distinct findings printed at load before "... and N more" (the rest are in summary.json).
inline constexpr int kLoadConsoleLines = 32;

}  // namespace plv::replay
