#pragma once
// Command-line pieces the programs share (CLI11): the variant choices and the validators whose failure
// messages name the accepted values.
#include <CLI/CLI.hpp>
#include <limits>
#include <string>
#include <vector>

#include "plv/vio/variant.hpp"

namespace plv::app {

/// The --variant choices: every name plv::vio::variant_from_name() knows.
inline std::vector<std::string> variant_choices() {
  return {plv::vio::variant_names(), plv::vio::variant_names() + plv::vio::kNumVariants};
}

/// A count: an integer >= 0 (e.g. --max-frames, 0 meaning all).
inline CLI::Range count_range() { return CLI::Range(0, std::numeric_limits<int>::max(), "COUNT >= 0"); }

}  // namespace plv::app
