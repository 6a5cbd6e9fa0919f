#pragma once
// Load-time checks of an ASL folder (docs/health.md "Where each check runs", docs/replay.md "Refusals"),
// shared by plv_replay and plv_latency: the calibration (check_loaded_calibration), the first image's
// size against it (PNG header), the reader's dropped rows per file and reason, and the batch stream
// checks (plv::health::check_streams) over the IMU rows and frame stamps with imu0's rate_hz. Findings go
// to the caller's registry; a refusal means the run must not start.
#include <string>

#include "plv/drivers/euroc/dataset.hpp"
#include "plv/health/registry.hpp"

namespace plv::replay {

/// Width and height from a PNG file's IHDR chunk. False (with *error naming the file) when the file
/// cannot be read or is not a PNG.
bool png_size(const std::string& path, int* width, int* height, std::string* error);

/// Every load-time check of seq; findings into reg. True if no refusal was added.
bool check_sequence(const plv::drivers::euroc::EurocSequence& seq, plv::health::Registry& reg);

}  // namespace plv::replay
