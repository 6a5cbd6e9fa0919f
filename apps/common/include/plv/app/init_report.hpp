#pragma once
// The "init" summary of an engine's run (plv/app/init_summary.hpp), with the dynamic start's errors at the
// initialization instant against the sequence's ground truth when it has one.
#include "plv/app/init_summary.hpp"
#include "plv/drivers/euroc/dataset.hpp"
#include "plv/vio/engine.hpp"

namespace plv::replay {

plv::app::InitSummary summarize_init(const plv::vio::EngineCounters& c, const plv::drivers::euroc::EurocSequence& seq);

/// The same without a ground truth (live runs): no errors at the instant.
plv::app::InitSummary summarize_init(const plv::vio::EngineCounters& c);

}  // namespace plv::replay
