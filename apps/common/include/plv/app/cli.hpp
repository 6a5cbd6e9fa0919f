#pragma once
// Command-line pieces the programs share (CLI11): validators whose failure messages name the accepted
// values. CLI11 only (header-only target plv_app_cli), so the record-only plv_live builds with it too.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

namespace plv::app {

/// A count: an integer >= 0 (e.g. --max-frames, 0 meaning all).
inline CLI::Range count_range() { return CLI::Range(0, std::numeric_limits<int>::max(), "COUNT >= 0"); }

/// A real number above `min` (strict) or at least `min`; the failure message names the bound (CLI11's own
/// range validators print the unbounded side as 1.8e308 in full).
inline CLI::Validator real_bound(double min, bool strict) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", min);
  const std::string bound = std::string(strict ? "> " : ">= ") + b;
  return CLI::Validator(
      [min, strict, bound](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) {
          return "'" + text + "' is not a number";
        }
        if (strict ? !(v > min) : !(v >= min)) return text + " is not " + bound;
        return {};
      },
      "NUMBER " + bound);
}

}  // namespace plv::app
