#pragma once
// What plv_render (apps/render/plv_render.cpp) is asked to do, and the checks on it. The command line
// itself is parsed on the program's side (CLI11, apps/render/render_cli.hpp); this library stays free
// of it. The limits are the ones write_sequence() accepts (SequenceConfig).
#include <cstdint>
#include <string>

#include "plv/render/room_trajectory.hpp"

namespace plv::render {

/// Longest sequence: one hour (72 000 frames, 720 000 IMU rows, ~26 GB of PNGs).
inline constexpr double kMaxRenderSeconds = 3600.0;
/// Shortest smooth start, other than none: one camera frame period at 20 Hz, so the ramp spans at least
/// one frame interval (10 IMU samples). Its peak extra acceleration, 1.875 |v| / ramp (the smoothstep's
/// largest slope), is then at most 1.875 * 1.7 m/s / 0.05 s = 64 m/s^2 for the shapes' fastest 1.7 m/s:
/// within the ADIS16448's +-18 g range, which the IMU model (no clipping) must not exceed.
inline constexpr double kMinRampSeconds = 0.05;
/// Most render threads (a bound on what a caller may ask for, far above any machine this runs on).
inline constexpr int kMaxRenderThreads = 256;

struct RenderArgs {
  std::string out;         ///< required: the sequence is written to out/mav0
  double seconds = 30.0;   ///< (0, kMaxRenderSeconds]
  std::uint64_t seed = 1;  ///< 0 .. 2^64 - 1
  int threads = 0;         ///< 0: all hardware threads; else 1..kMaxRenderThreads
  bool force = false;      ///< replace an existing out/mav0
  /// --shape, --rest (rest_s in [0, kMaxRenderSeconds]), --ramp (ramp_s 0, only with rest_s 0: in full
  /// motion at the first frame; else in [kMinRampSeconds, kMaxRenderSeconds]).
  RoomTrajectoryConfig trajectory;
};

/// True if a is something write_sequence() can do; else false with *error naming the option
/// ("--seconds: 4000 is outside (0, 3600]", "--out DIR is required", "--ramp 0 needs --rest 0", ...).
bool validate_render_args(const RenderArgs& a, std::string* error);

}  // namespace plv::render
