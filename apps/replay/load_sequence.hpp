#pragma once
// The dataset step the replay programs (plv_replay, plv_latency) share: load an ASL folder and settle
// the initialization mode against what it contains. Errors go to stderr, prefixed with the program.
#include <string>

#include "plv/drivers/euroc/dataset.hpp"

namespace plv::replay {

/// Loads `dataset` into *seq. *init is "gt" or "static"; without an explicit --init (init_given false)
/// a folder without ground truth falls back to "static". False (message printed) on a load failure or
/// on --init gt without a ground truth.
bool load_sequence(const char* program, const std::string& dataset, bool init_given, std::string* init,
                   plv::drivers::euroc::EurocSequence* seq);

}  // namespace plv::replay
