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
  const RoomTrajectoryConfig& tr = a.trajectory;
  const std::string range = "[0, " + show(kMaxRenderSeconds) + "]";
  if (!std::isfinite(tr.rest_s) || !(tr.rest_s >= 0.0) || tr.rest_s > kMaxRenderSeconds) {
    *error = "--rest: " + show(tr.rest_s) + " is outside " + range;
    return false;
  }
  if (!std::isfinite(tr.ramp_s) || !(tr.ramp_s >= 0.0) || tr.ramp_s > kMaxRenderSeconds) {
    *error = "--ramp: " + show(tr.ramp_s) + " is outside " + range;
    return false;
  }
  if (tr.ramp_s > 0.0 && tr.ramp_s < kMinRampSeconds) {
    *error = "--ramp: " + show(tr.ramp_s) + " is below " + show(kMinRampSeconds) +
             " s (one frame period; 0 for a start in full motion)";
    return false;
  }
  if (tr.ramp_s == 0.0 && tr.rest_s != 0.0) {
    *error = "--ramp 0 (a start in full motion) needs --rest 0, got --rest " + show(tr.rest_s) +
             ": the velocity cannot jump from rest to full motion";
    return false;
  }
  if (tr.shape != TrajectoryShape::kSines && tr.shape != TrajectoryShape::kOrbit) {
    *error = "--shape: not one of sines, orbit";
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
