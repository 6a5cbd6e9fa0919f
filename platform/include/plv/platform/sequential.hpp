#pragma once
// The single-threaded replay: reads the two sources in timestamp order and calls the engine in the
// order the threaded pipeline does (imu_queue.hpp), so both give the same estimate to the bit. The frame
// is read first, so its stamp is known while its IMU is read: a full queue hands the samples older than
// the frame to the engine at once (ImuQueue::deliver_before, the same calls in the same order), and an
// IMU stream that starts long before the camera costs no sample.
#include <cstddef>
#include <cstdint>
#include <memory>

#include "plv/platform/engine.hpp"
#include "plv/platform/imu_queue.hpp"
#include "plv/platform/sensor_source.hpp"

namespace plv::platform {

struct SequentialStats {
  std::uint64_t imu = 0;
  std::uint64_t frames = 0;
  std::uint64_t imu_queue_drops = 0;  ///< samples lost because the queue was full (0 by construction)
  /// Samples handed to the front end / estimator ahead of their frame because the queue was full (e.g.
  /// an IMU stream starting long before the first frame); both halves see the same samples, so equal.
  std::uint64_t imu_early_frontend = 0;
  std::uint64_t imu_early_estimator = 0;
  SourceStatus imu_end = SourceStatus::kOk;
  SourceStatus camera_end = SourceStatus::kOk;
};

/// Runs until the camera source ends (or errors). `image` must hold camera.max_image_bytes(). The
/// optional `on_frame(const Packet&, const PoseStamped*)` is called after each estimator update.
template <typename Packet, std::size_t kImuQueue = 4096, typename OnFrame>
SequentialStats run_sequential(ImuSource& imu, CameraSource& camera, Engine<Packet>& engine, ImageBuffer image,
                               Packet* packet, OnFrame&& on_frame) {
  SequentialStats st;
  // The same samples feed both halves; one queue per half keeps the rule per half. Heap (once): a queue
  // is 64 bytes per sample, too large for a small thread stack.
  auto fe_holder = std::make_unique<ImuQueue<kImuQueue>>();
  auto est_holder = std::make_unique<ImuQueue<kImuQueue>>();
  ImuQueue<kImuQueue>& fe_q = *fe_holder;
  ImuQueue<kImuQueue>& est_q = *est_holder;
  bool imu_open = true;
  for (;;) {
    ImageMeta meta;
    const SourceStatus cs = camera.read(image, &meta, 0);
    if (cs == SourceStatus::kTimeout) continue;
    if (cs != SourceStatus::kOk) {
      st.camera_end = cs;
      break;
    }
    // IMU up to the first sample at or after this frame (or the end of the IMU stream).
    while (imu_open && !(fe_q.covers(meta.t_ns) && est_q.covers(meta.t_ns))) {
      ImuSample s;
      const SourceStatus is = imu.read(&s, 0);
      if (is == SourceStatus::kTimeout) continue;
      if (is != SourceStatus::kOk) {
        st.imu_end = is;
        imu_open = false;
        break;
      }
      ++st.imu;
      if (fe_q.full()) fe_q.deliver_before(meta.t_ns, [&](const ImuSample& e) { engine.frontend_imu(e); });
      if (est_q.full()) est_q.deliver_before(meta.t_ns, [&](const ImuSample& e) { engine.estimator_imu(e); });
      if (!fe_q.push(s))
        ++st.imu_queue_drops;  // never: a full queue that does not cover the frame holds only older samples
      if (!est_q.push(s)) ++st.imu_queue_drops;
    }
    fe_q.deliver_through(meta.t_ns, [&](const ImuSample& s) { engine.frontend_imu(s); });
    engine.frontend_frame(meta, image.data, packet);
    est_q.deliver_through(meta.t_ns, [&](const ImuSample& s) { engine.estimator_imu(s); });
    engine.estimator_frame(*packet);
    ++st.frames;
    PoseStamped pose;
    const bool have = engine.predict(nullptr, 0, &pose);
    on_frame(*packet, have ? &pose : nullptr);
  }
  st.imu_early_frontend = fe_q.delivered_early();
  st.imu_early_estimator = est_q.delivered_early();
  return st;
}

}  // namespace plv::platform
