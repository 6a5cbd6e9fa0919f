// The threaded pipeline against the single-threaded replay, with fake sources and a fake engine whose
// outputs hash every call in order: the estimate (hash chain) must be identical whatever the thread
// scheduling (random delays in the sources), in fast mode with backpressure and on the fixed-rate loop;
// without backpressure a slow front end drops frames, and every drop is counted.
#include "plv/platform/pipeline.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "pipeline_fakes.hpp"
#include "plv/platform/sequential.hpp"

namespace {
using namespace plv::platform;         // NOLINT(google-build-using-namespace)
using namespace plv::platform::fakes;  // NOLINT(google-build-using-namespace)
using plv::TimeNs;

constexpr int kFrames = 60;
constexpr int kImu = kFrames * 10 + 10;

FakeEngine sequential_reference() {
  FakeImu imu(kImu, 0, 1);
  FakeCamera cam(kFrames, 0, 2);
  FakeEngine engine;
  std::vector<std::uint8_t> img(cam.max_image_bytes());
  Packet pkt;
  const SequentialStats st = run_sequential(imu, cam, engine, ImageBuffer{img.data(), img.size()}, &pkt,
                                            [](const Packet&, const PoseStamped*) {});
  EXPECT_EQ(st.frames, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(st.camera_end, SourceStatus::kEnd);
  EXPECT_EQ(st.imu_queue_drops, 0u);
  return engine;
}

TEST(ImuQueue, DeliversThroughTheFirstSampleAtOrAfterTheFrame) {
  auto q = std::make_unique<ImuQueue<16>>();
  for (TimeNs t : {0, 5, 10, 15, 20}) {
    ImuSample s;
    s.t_ns = t;
    ASSERT_TRUE(q->push(s));
  }
  std::vector<TimeNs> got;
  auto take = [&](const ImuSample& s) { got.push_back(s.t_ns); };
  // A sample exactly at the frame: it is the last one delivered, nothing after it is needed.
  EXPECT_TRUE(q->covers(10));
  q->deliver_through(10, take);
  EXPECT_EQ(got, (std::vector<TimeNs>{0, 5, 10}));
  // Between samples: the first one after the frame is delivered (for interpolation), no more.
  got.clear();
  EXPECT_TRUE(q->covers(12));
  q->deliver_through(12, take);
  EXPECT_EQ(got, (std::vector<TimeNs>{15}));
  EXPECT_FALSE(q->covers(21));  // only 20 is left
  EXPECT_TRUE(q->covers(20));
  EXPECT_EQ(q->size(), 1u);
}

TEST(Pipeline, SequentialReplayIsDeterministic) {
  const FakeEngine a = sequential_reference();
  const FakeEngine b = sequential_reference();
  EXPECT_EQ(a.est_, b.est_);
  EXPECT_EQ(a.hashes_, b.hashes_);
  EXPECT_EQ(a.frames_.size(), static_cast<std::size_t>(kFrames));
}

void expect_same_as_sequential(const PipelineConfig& cfg, int imu_jitter_us, int cam_jitter_us, unsigned seed) {
  const FakeEngine ref = sequential_reference();
  FakeImu imu(kImu, imu_jitter_us, seed);
  FakeCamera cam(kFrames, cam_jitter_us, seed + 1);
  FakeEngine engine;
  auto pipe = std::make_unique<Pipeline<Packet>>(cfg, imu, cam, engine);
  pipe->run();
  const PipelineStats& st = pipe->stats();
  EXPECT_EQ(st.frames_read, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(st.frames_updated, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(st.ring_overflows(), 0u);
  EXPECT_EQ(st.imu_end, SourceStatus::kEnd);
  EXPECT_EQ(st.camera_end, SourceStatus::kEnd);
  EXPECT_EQ(engine.fe_, ref.fe_);
  EXPECT_EQ(engine.hashes_, ref.hashes_);  // every update, in order, to the bit
  EXPECT_EQ(pipe->num_timings(), static_cast<std::size_t>(kFrames));
  EXPECT_GT(st.poses_published, 0u);
  PoseStamped pose;
  EXPECT_TRUE(pipe->latest_pose(&pose));
  EXPECT_EQ(pose.frames, static_cast<std::uint64_t>(kFrames));
}

TEST(Pipeline, FastReplayWithBackpressureEqualsSequential) {
  PipelineConfig cfg;
  cfg.backpressure = true;
  cfg.fixed_rate = false;
  expect_same_as_sequential(cfg, 0, 0, 11);
}

TEST(Pipeline, RandomSchedulingDoesNotChangeTheEstimate) {
  PipelineConfig cfg;
  cfg.backpressure = true;
  cfg.fixed_rate = false;
  for (unsigned seed = 20; seed < 23; ++seed) {
    SCOPED_TRACE(seed);
    expect_same_as_sequential(cfg, 300, 3000, seed);  // IMU and camera threads stall at random
  }
}

TEST(Pipeline, FixedRateLoopEqualsSequential) {
  PipelineConfig cfg;
  cfg.backpressure = true;
  cfg.fixed_rate = true;
  cfg.rate_hz = 1000.0;
  expect_same_as_sequential(cfg, 50, 500, 31);
}

// The fixed-rate loop at 2 Hz: without waking for packets, 60 frames would need 60 ticks (30 s); with it
// they are applied as they arrive, between ticks, and the estimate is still the sequential one.
TEST(Pipeline, FixedRateLoopAppliesPacketsBetweenTicks) {
  PipelineConfig cfg;
  cfg.backpressure = true;
  cfg.fixed_rate = true;
  cfg.rate_hz = 2.0;
  const FakeEngine ref = sequential_reference();
  FakeImu imu(kImu, 0, 41);
  FakeCamera cam(kFrames, 0, 42);
  FakeEngine engine;
  auto pipe = std::make_unique<Pipeline<Packet>>(cfg, imu, cam, engine);
  pipe->run();
  const PipelineStats& st = pipe->stats();
  EXPECT_EQ(st.frames_updated, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(engine.hashes_, ref.hashes_);
  EXPECT_GT(st.frames_updated_between_ticks, 0u);
  EXPECT_GT(st.loop.early_wakes, 0u);
  EXPECT_LT(st.loop.ticks, static_cast<std::uint64_t>(kFrames)) << "frames waited for ticks";
}

// IMU samples alone never wake the fixed-rate loop between deadlines: no frames, 200 IMU samples spread
// over ~0.2 s and more, a 20 Hz loop. Only the two end-of-stream notifications may wake it early.
TEST(Pipeline, FixedRateLoopIsNotWokenByImuSamples) {
  PipelineConfig cfg;
  cfg.backpressure = false;
  cfg.fixed_rate = true;
  cfg.rate_hz = 20.0;
  FakeImu imu(200, 2000, 43);  // 0..2 ms between samples
  FakeCamera cam(0, 0, 44);
  FakeEngine engine;
  auto pipe = std::make_unique<Pipeline<Packet>>(cfg, imu, cam, engine);
  pipe->run();
  const PipelineStats& st = pipe->stats();
  EXPECT_EQ(st.imu_samples, 200u);
  EXPECT_EQ(st.frames_updated, 0u);
  EXPECT_LE(st.loop.early_wakes, 2u);
}

TEST(Pipeline, SlowFrontEndWithoutBackpressureDropsAndCountsFrames) {
  PipelineConfig cfg;
  cfg.backpressure = false;
  cfg.fixed_rate = false;
  FakeImu imu(kImu, 0, 5);
  FakeCamera cam(kFrames, 0, 6);
  FakeEngine engine(20'000);  // 20 ms per frame, sources unpaced: the pool (8 buffers) runs full
  auto pipe = std::make_unique<Pipeline<Packet>>(cfg, imu, cam, engine);
  pipe->run();
  const PipelineStats& st = pipe->stats();
  EXPECT_EQ(st.frames_read, static_cast<std::uint64_t>(kFrames));
  EXPECT_GT(st.frames_dropped_pool, 0u);
  // Nothing lost silently: every frame read was either updated or counted as dropped.
  EXPECT_EQ(st.frames_updated + st.frames_dropped_pool + st.packets_dropped, st.frames_read);
  EXPECT_EQ(engine.frames_.size(), st.frames_updated);
  for (std::size_t i = 1; i < engine.frames_.size(); ++i) EXPECT_LT(engine.frames_[i - 1], engine.frames_[i]);
}
}  // namespace
