#pragma once
// plv_live --record-only: the sensors to an ASL folder (or nowhere) without the estimator. One thread per
// sensor reads its source into an SPSC ring (IMU) or an image pool (camera); the calling thread drains
// both, records, and prints once per second what arrived and what was dropped, and at the end each
// source's counters and the stamp -> hand-over latency (p50 / p99 / max). No OpenCV: this mode also
// builds statically for the QEMU guest (tests/drivers/qemu/e2e_live.sh).
#include <atomic>

#include "live_config.hpp"
#include "plv/platform/sensor_source.hpp"

namespace plv::live {

/// Runs until `stop` is set, cfg.duration_s has passed or a source ends; returns the exit code (0 ok,
/// 1 a source or the recording failed). Writes to cfg.record_path unless it is empty.
int run_record_only(const LiveConfig& cfg, platform::ImuSource& imu, platform::CameraSource& cam,
                    std::atomic<bool>& stop);

}  // namespace plv::live
