#pragma once
// Command line of plv_render (apps/render/plv_render.cpp), parsed strictly: every value must be a whole,
// well-formed number in range; unknown options, missing values and repeated options are errors that
// name the option.
//   plv_render --out DIR [--seconds S] [--seed N] [--threads T] [--force]
#include <cstdint>
#include <string>

namespace plv::render {

struct RenderArgs {
  std::string out;         ///< required: the sequence is written to out/mav0
  double seconds = 30.0;   ///< (0, 3600]
  std::uint64_t seed = 1;  ///< 0 .. 2^64 - 1
  int threads = 0;         ///< 0: all hardware threads; else 1..256
  bool force = false;      ///< replace an existing out/mav0
  bool help = false;       ///< --help / -h: print usage, do nothing else
};

/// Usage text (one paragraph, ends with a newline).
std::string render_usage(const char* program);

/// Parse argv[1 .. argc-1]. False with *error ("--seconds: 'abc' is not a number", ...) on bad input.
bool parse_render_args(int argc, const char* const* argv, RenderArgs* out, std::string* error);

}  // namespace plv::render
