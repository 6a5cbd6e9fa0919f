#pragma once
// The replay-source wiring every program and test that replays an ASL folder shares (plv_replay's
// run_replay, plv_latency, tests/replay, tests/live): one pacer, the EuRoC IMU and camera sources
// (drivers/euroc) and the replay adapters (replay_sources.hpp) that end the stream after the first
// `frames` frames and the IMU after the first sample past the last of them.
#include <cstddef>

#include "plv/app/replay_sources.hpp"
#include "plv/drivers/euroc/dataset.hpp"
#include "plv/drivers/euroc/replay_source.hpp"

namespace plv::replay {

/// Frames a replay processes: all, or the --max-frames limit (max_frames > 0).
std::size_t replay_frames(const plv::drivers::euroc::EurocSequence& seq, int max_frames);

/// Stamp of the last frame a replay of `frames` frames uses (max() for the whole sequence): the IMU
/// source can end after the first sample past it.
plv::TimeNs last_frame_stamp(const plv::drivers::euroc::EurocSequence& seq, std::size_t frames);

/// The sources of one replay of seq (which must outlive them). paced: released at the stamps' pace in
/// real time (ReplayPacer); min_timeout_ns: the adapters' minimum read timeout (see replay_sources.hpp;
/// 0 where a thread blocks in each read anyway, as in platform::Pipeline). Not copyable or movable: the
/// members point at each other.
struct EurocReplay {
  EurocReplay(const plv::drivers::euroc::EurocSequence& seq, std::size_t frames, bool paced,
              plv::TimeNs min_timeout_ns);
  EurocReplay(const EurocReplay&) = delete;
  EurocReplay& operator=(const EurocReplay&) = delete;

  /// Paced: waits until the first stamp of seq is due and returns the offset that maps a sensor stamp to
  /// CLOCK_MONOTONIC (a sample stamped t is released at t + offset: PipelineConfig::stamp_to_mono_ns).
  /// Call once, before any read; 0 (and no wait) when not paced.
  plv::TimeNs anchor_pacer();

  const plv::drivers::euroc::EurocSequence& seq;
  const bool paced;
  plv::drivers::euroc::ReplayPacer pacer;
  plv::drivers::euroc::EurocImuSource imu_src;
  plv::drivers::euroc::EurocCameraSource cam_src;
  LimitedCamera camera;  ///< what a runtime reads
  ReplayImu imu;         ///< what a runtime reads
};

}  // namespace plv::replay
