#pragma once
// plv_latency's outputs: the latency table with the worst frames attributed to a stage, latency.csv
// (one FrameTiming per frame), summary.json and latency.png.
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "plv/app/init_summary.hpp"
#include "plv/health/health_monitor.hpp"
#include "plv/health/registry.hpp"
#include "plv/platform/histogram.hpp"
#include "plv/platform/pipeline.hpp"
#include "plv/platform/rt_setup.hpp"

namespace plv::latency {

/// Everything one run measured, handed to the writers.
struct LatencyRun {
  std::string program = "plv_latency";  ///< names the table
  std::string dataset, variant, init;
  plv::app::InitSummary init_summary;  ///< summary.json "init" (requested defaults to init)
  bool paced = true;
  /// Paced replay camera: true decodes each PNG ahead of its release time (the camera stage is the
  /// release + hand-over, as with a live camera); false (--decode-at-release) decodes after it.
  bool decode_ahead = true;
  bool live_camera = false;  ///< plv_live on a live camera: no decode at all (decode_ahead not used)
  int stress_threads = 0;
  bool rt = false;
  double rate_hz = 200.0;
  double load_before[3] = {0, 0, 0}, load_after[3] = {0, 0, 0};  ///< /proc/loadavg (1, 5, 15 min)
  const plv::platform::PipelineStats* stats = nullptr;
  const plv::platform::PipelineHistograms* hist = nullptr;
  std::vector<plv::platform::FrameTiming> frames;
  const plv::platform::LatencyHistogram* jitter = nullptr;  ///< timer wake-up latency, same run
  std::uint64_t jitter_overruns = 0;
  std::int64_t jitter_interval_ns = 0;
  long estimator_allocations = -1;         ///< -1: start-up never ended
  const char* allocations_note = nullptr;  ///< set: allocations were not counted, and why
  bool allocations_hook_malloc = false;
  double ate_se3_m = -1.0;      ///< -1: not evaluated
  std::uint64_t ate_poses = 0;  ///< poses ate_se3_m covers (docs/replay.md "Accuracy figures")
  std::uint64_t frames_total = 0;
  /// The run's findings (load-time checks and the engine's, merged) and the engine's health summary:
  /// both set, summary.json gets "ok", "warnings" and "health" (apps/common health_output.hpp).
  const plv::health::Registry* findings = nullptr;
  const plv::health::HealthSummary* health = nullptr;
  bool other_ok = true;  ///< the program's own verdict (an estimate exists, the sources did not fail)
};

/// Stage a frame's latency is mostly spent in ("camera", "queue", "frontend", "wait", "backend",
/// "tick" = e2e minus the other stages: the front end waiting for the IMU sample at or after the frame,
/// the estimator's wake-up for the packet, and the pose publication).
const char* dominant_stage(const plv::platform::FrameTiming& t);

/// /proc/loadavg (1, 5, 15 min) into out; -1 each where it cannot be read.
void load_average(double out[3]);

void print_table(std::FILE* out, const LatencyRun& r);
bool write_latency_csv(const std::string& path, const LatencyRun& r, std::string* error);
bool write_summary_json(const std::string& path, const LatencyRun& r, std::string* error);
/// Histogram of the per-frame e2e and front-end latency, and percentile curves of e2e and timer jitter.
bool write_latency_png(const std::string& path, const LatencyRun& r, std::string* error);

}  // namespace plv::latency
