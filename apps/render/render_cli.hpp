#pragma once
// plv_render's command line (CLI11 through plv::cli), kept apart from main() so tests/apps runs the
// real parser in-process.
//   plv_render --out DIR [--seconds S] [--seed N] [--shape sines|orbit] [--rest S] [--ramp S] [--threads T] [--force]
#include <iostream>
#include <optional>

#include "plv/render/render_args.hpp"

namespace plv::render {

/// Parse argv into *args. std::nullopt: go on and render. Otherwise the exit status: 0 after --help
/// (help on out), 2 after a bad command line (message naming the option on err); *args is then
/// unspecified.
std::optional<int> parse_render_command_line(int argc, const char* const* argv, RenderArgs* args,
                                             std::ostream& out = std::cout, std::ostream& err = std::cerr);

}  // namespace plv::render
