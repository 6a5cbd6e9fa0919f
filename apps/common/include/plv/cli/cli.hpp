#pragma once
// Command lines of the programs (CLI11, Debian libcli11-dev): strict number validators and one
// parse-or-exit helper, so every program refuses bad input the same way (docs/command_lines.md).
//
//   CLI::App app{"Renders a synthetic sequence.", "plv_render"};
//   plv::cli::setup(app);
//   app.add_option("--threads", threads, "render threads")->transform(plv::cli::integer(1, 256));
//   if (const auto rc = plv::cli::parse(app, argc, argv)) return *rc;
//
// Why not CLI11's own checks: CLI11 2.1 converts integers with strtoll/strtoull base 0, so "-1" is
// accepted as 2^64 - 1 for an unsigned option, "010" is octal 8 and an overflow clamps silently; and
// CLI::Range / CLI::PositiveNumber let NaN through (every comparison with NaN is false). The
// validators here accept exactly one decimal spelling (no '+', no blanks, no suffix, no leading zero),
// check the range and hand CLI11 a canonical string that its converter reads back exactly.
//
// Attach them with ->transform(), not ->check(): check() runs a validator on a copy, so the canonical
// string would not reach the converter (integers are still right, leading zeros being refused, but a
// real number could be rounded twice, decimal -> long double -> double).
#include <CLI/CLI.hpp>
#include <cstdint>
#include <iostream>
#include <limits>
#include <optional>

namespace plv::cli {

/// Common settings: every option's default is shown in --help, descriptions are wrapped to 110
/// columns; unknown options and stray positionals are refused (CLI11's default, made explicit).
void setup(CLI::App& app);

/// A decimal integer (optionally with a leading '-') in [lo, hi]. Description "lo..hi".
CLI::Validator integer(std::int64_t lo, std::int64_t hi);

/// A non-negative integer in [lo, hi], decimal or, with hex, also 0x-prefixed hexadecimal.
CLI::Validator unsigned_integer(std::uint64_t lo, std::uint64_t hi, bool hex = false);

/// Whether an interval end is part of it.
enum class End { kClosed, kOpen };

/// A finite decimal number in the interval from lo to hi (ends closed or open). Description like
/// "(0, 3600]"; an infinite hi is shown as "> lo" / ">= lo".
CLI::Validator real(double lo, double hi, End lo_end = End::kClosed, End hi_end = End::kClosed);

/// A finite number > 0 (at most hi).
CLI::Validator positive(double hi = std::numeric_limits<double>::infinity());

/// Parse argv with app. std::nullopt: parsed, go on. Otherwise the program's exit status: 0 after
/// --help (the help on out), 2 after a bad command line ("<program>: <what is wrong>" and a pointer to
/// --help on err).
std::optional<int> parse(CLI::App& app, int argc, const char* const* argv, std::ostream& out = std::cout,
                         std::ostream& err = std::cerr);

}  // namespace plv::cli
