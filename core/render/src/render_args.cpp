#include "plv/render/render_args.hpp"

#include <cmath>
#include <cstdio>

namespace plv::render {

namespace {
std::string show(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}
}  // namespace

bool validate_render_args(const RenderArgs& a, std::string* error) {
  if (a.out.empty()) {
    *error = "--out DIR is required";
    return false;
  }
  if (!std::isfinite(a.seconds) || !(a.seconds > 0.0) || a.seconds > kMaxRenderSeconds) {
    *error = "--seconds: " + show(a.seconds) + " is outside (0, " + show(kMaxRenderSeconds) + "]";
    return false;
  }
  if (a.threads < 0 || a.threads > kMaxRenderThreads) {
    *error = "--threads: " + std::to_string(a.threads) + " is outside 1.." + std::to_string(kMaxRenderThreads) +
             " (0: all hardware threads)";
    return false;
  }
  return true;
}

}  // namespace plv::render
