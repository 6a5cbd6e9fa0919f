#include "plv/render/render_args.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <set>
#include <string_view>

namespace plv::render {
namespace {

bool parse_double(std::string_view s, double* v) {
  if (s.empty() || s.front() == '+' || std::isspace(static_cast<unsigned char>(s.front())) != 0) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(*v);
}

template <typename T>
bool parse_integer(std::string_view s, T* v) {
  if (s.empty() || s.front() == '+') return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

std::string render_usage(const char* program) {
  return std::string("usage: ") + program +
         " --out DIR [--seconds S] [--seed N] [--threads T] [--force]\n"
         "  Renders a synthetic EuRoC/ASL sequence (a textured room, EuRoC cam0 at 20 Hz, ADIS16448 IMU at\n"
         "  200 Hz, exact ground truth) into DIR/mav0. The first second is at rest.\n"
         "  --seconds S  length, 0 < S <= 3600 (default 30)\n"
         "  --seed N     unsigned 64-bit seed of the trajectory, textures and noise (default 1)\n"
         "  --threads T  render threads, 1..256 (default: all hardware threads); output is identical\n"
         "  --force      replace an existing DIR/mav0\n";
}

bool parse_render_args(int argc, const char* const* argv, RenderArgs* out, std::string* error) {
  RenderArgs a;
  std::set<std::string> seen;
  for (int i = 1; i < argc; ++i) {
    const std::string opt = argv[i] != nullptr ? argv[i] : "";
    if (opt == "--help" || opt == "-h") {
      a.help = true;
      continue;
    }
    if (opt == "--force") {
      a.force = true;
      continue;
    }
    if (opt != "--out" && opt != "--seconds" && opt != "--seed" && opt != "--threads") {
      *error = "unknown option '" + opt + "'";
      return false;
    }
    if (!seen.insert(opt).second) {
      *error = opt + " given twice";
      return false;
    }
    if (i + 1 >= argc || argv[i + 1] == nullptr) {
      *error = opt + " needs a value";
      return false;
    }
    const std::string val = argv[++i];
    if (opt == "--out") {
      if (val.empty() || val.rfind("--", 0) == 0) {
        *error = "--out needs a directory, got '" + val + "'";
        return false;
      }
      a.out = val;
    } else if (opt == "--seconds") {
      if (!parse_double(val, &a.seconds)) {
        *error = "--seconds: '" + val + "' is not a number";
        return false;
      }
      if (!(a.seconds > 0.0) || a.seconds > 3600.0) {
        *error = "--seconds: " + val + " is outside (0, 3600]";
        return false;
      }
    } else if (opt == "--seed") {
      if (!parse_integer(val, &a.seed)) {
        *error = "--seed: '" + val + "' is not an unsigned 64-bit integer";
        return false;
      }
    } else {
      if (!parse_integer(val, &a.threads) || a.threads < 1 || a.threads > 256) {
        *error = "--threads: '" + val + "' is not an integer in 1..256";
        return false;
      }
    }
  }
  if (!a.help && a.out.empty()) {
    *error = "--out DIR is required";
    return false;
  }
  *out = a;
  return true;
}

}  // namespace plv::render
