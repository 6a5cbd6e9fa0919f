#pragma once
// The threaded runtime (platform::Pipeline with backpressure: deterministic) driving the real VIO engine
// on an ASL sequence, as plv_latency wires it but unpaced; what the replay tests compare with
// run_sequential (plv_replay's path). The estimator thread's allocations after start-up are counted.
#include <memory>

#include "plv/app/alloc_counting_engine.hpp"
#include "plv/app/euroc_replay.hpp"
#include "plv/app/euroc_vio.hpp"
#include "plv/app/replay_runner.hpp"
#include "plv/platform/pipeline.hpp"

namespace plv::test {

struct Threaded {
  plv::replay::ReplayResult result;
  plv::platform::PipelineStats stats;
  long estimator_allocations = -1;
};

/// The first `frames` frames of seq (0: all) through the pipeline, the estimator waiting for data or
/// on the 200 Hz fixed-rate loop.
inline Threaded run_threaded(const plv::drivers::euroc::EurocSequence& seq, int frames, bool fixed_rate,
                             plv::vio::InitMethod init = plv::vio::InitMethod::kGroundTruth) {
  const std::size_t total = plv::replay::replay_frames(seq, frames);
  auto src = std::make_unique<plv::replay::EurocReplay>(seq, total, false, 0);
  plv::replay::LimitedCamera& camera = src->camera;
  plv::replay::ReplayImu& imu = src->imu;
  auto engine = plv::vio::make_vio_engine(plv::replay::calibration_of(seq),
                                          plv::replay::engine_options(seq, "plv-iekf", init, total));
  plv::replay::AllocCountingEngine counting(*engine);
  plv::platform::PipelineConfig cfg;
  cfg.backpressure = true;
  cfg.fixed_rate = fixed_rate;
  auto pipeline = std::make_unique<plv::platform::Pipeline<plv::frontend::FramePacket>>(cfg, imu, camera, counting);
  pipeline->run();
  Threaded t;
  t.result = plv::replay::collect_result(seq, *engine, camera, imu);
  t.stats = pipeline->stats();
  t.estimator_allocations = counting.allocations();
  return t;
}

}  // namespace plv::test
