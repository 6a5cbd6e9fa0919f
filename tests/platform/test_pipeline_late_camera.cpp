// An IMU stream that starts long before the camera (issue 13: a camera that starts late, a sequence
// cropped at the front): 30 s and 60 s of 200 Hz samples (6000 / 12000, more than a thread's 4096-sample
// queue plus its 1024-sample ring) before the first frame. run_sequential and the threaded Pipeline (fast
// replay with backpressure, waiting for data and on the fixed-rate loop; paced like a live sensor with
// the drop-newest policy) must deliver every sample the frames need, in order (count and hash equal to
// the expected stream), make the same engine calls as run_sequential to the bit, overflow nothing and
// finish (a watchdog stops a stalled run and fails the test). The ImuQueue's early delivery is checked
// against the plain rule on random streams: equal sequence exactly when no misorder is counted.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <random>
#include <thread>
#include <vector>

#include "pipeline_fakes.hpp"
#include "plv/platform/imu_queue.hpp"
#include "plv/platform/pipeline.hpp"
#include "plv/platform/sequential.hpp"
#include "stress_scale.hpp"

namespace {
using namespace plv::platform;  // NOLINT(google-build-using-namespace)
using plv::kNsPerMs;
using plv::kNsPerS;
using namespace plv::platform::fakes;  // NOLINT(google-build-using-namespace)
using plv::TimeNs;

// ---- ImuQueue: early delivery against the plain rule ----

struct Event {
  bool frame;
  TimeNs t;
  bool operator==(const Event& o) const { return frame == o.frame && t == o.t; }
};

// The plain rule with a queue that never fills: before frame k, read samples until one covers t_k.
std::vector<Event> reference_events(const std::vector<TimeNs>& samples, const std::vector<TimeNs>& frames) {
  auto q = std::make_unique<ImuQueue<512>>();  // < 330 samples before any frame: never full
  std::vector<Event> ev;
  std::size_t i = 0;
  for (const TimeNs t : frames) {
    while (!q->covers(t) && i < samples.size()) {
      ImuSample s;
      s.t_ns = samples[i++];
      EXPECT_TRUE(q->push(s));
    }
    q->deliver_through(t, [&](const ImuSample& s) { ev.push_back({false, s.t_ns}); });
    ev.push_back({true, t});
  }
  return ev;
}

struct EarlyRun {
  std::vector<Event> ev;
  std::uint64_t early = 0, misordered = 0;
};

// A small queue. Before frame k is known the consumer has already read samples up to t_k + ahead[k]
// (a thread whose IMU runs ahead of, or behind, the camera) and frees room with deliver_oldest; once the
// frame is known it reads until covered and frees room with deliver_before(t_k).
EarlyRun early_events(const std::vector<TimeNs>& samples, const std::vector<TimeNs>& frames,
                      const std::vector<TimeNs>& ahead) {
  ImuQueue<8> q;
  EarlyRun r;
  auto rec = [&](const ImuSample& s) { r.ev.push_back({false, s.t_ns}); };
  std::size_t i = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const TimeNs t = frames[k];
    while (i < samples.size() && samples[i] <= t + ahead[k]) {
      if (q.full()) q.deliver_oldest(rec);
      ImuSample s;
      s.t_ns = samples[i++];
      EXPECT_TRUE(q.push(s));
    }
    while (!q.covers(t) && i < samples.size()) {
      if (q.full()) q.deliver_before(t, rec);
      ImuSample s;
      s.t_ns = samples[i++];
      EXPECT_TRUE(q.push(s)) << "a full queue that does not cover the frame must have made room";
    }
    q.deliver_through(t, rec);
    r.ev.push_back({true, t});
  }
  r.early = q.delivered_early();
  r.misordered = q.misordered();
  return r;
}

TEST(ImuQueueEarly, KnownFrameDeliveryIsTheRuleExactly) {
  std::mt19937 rng(7);
  std::uint64_t early = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<TimeNs> samples, frames;
    TimeNs t = 0;
    for (int i = 0; i < 200; ++i) samples.push_back(t += 1 + static_cast<TimeNs>(rng() % 10));
    TimeNs f = static_cast<TimeNs>(rng() % 200);
    while ((f += 1 + static_cast<TimeNs>(rng() % 120)) < t + 30) frames.push_back(f);  // some past the stream
    const std::vector<TimeNs> no_ahead(frames.size(), -(1 << 20));  // nothing read before a frame is known
    const EarlyRun r = early_events(samples, frames, no_ahead);
    ASSERT_EQ(r.ev, reference_events(samples, frames)) << "trial " << trial;
    EXPECT_EQ(r.misordered, 0u);
    early += r.early;
  }
  EXPECT_GT(early, 0u) << "the frame gaps must have overfilled the 8-sample queue";
}

TEST(ImuQueueEarly, UnknownFrameDeliveryIsExactUnlessCountedAsMisordered) {
  std::mt19937 rng(8);
  int exact_with_early = 0, misordered_runs = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<TimeNs> samples, frames, ahead;
    TimeNs t = 0;
    for (int i = 0; i < 200; ++i) samples.push_back(t += 1 + static_cast<TimeNs>(rng() % 10));
    TimeNs f = 0;
    while ((f += 1 + static_cast<TimeNs>(rng() % 100)) < t) {
      frames.push_back(f);
      // Mostly behind (the queue fills with samples older than the frame), sometimes far ahead.
      ahead.push_back(rng() % 4 == 0 ? static_cast<TimeNs>(rng() % 150) : -static_cast<TimeNs>(rng() % 30));
    }
    const EarlyRun r = early_events(samples, frames, ahead);
    const bool same = r.ev == reference_events(samples, frames);
    ASSERT_EQ(same, r.misordered == 0) << "trial " << trial << ": a changed order must be counted, and only then";
    if (same && r.early > 0) ++exact_with_early;
    if (!same) ++misordered_runs;
  }
  EXPECT_GT(exact_with_early, 0);
  EXPECT_GT(misordered_runs, 0) << "the random streams must also exercise the counted case";
}

TEST(ImuQueueEarly, ACoverDeliveredEarlyEndsTheFramesIMU) {
  auto sample = [](TimeNs t) {
    ImuSample s;
    s.t_ns = t;
    return s;
  };
  std::vector<TimeNs> got;
  auto take = [&](const ImuSample& s) { got.push_back(s.t_ns); };
  ImuQueue<2> q;
  ASSERT_TRUE(q.push(sample(10)));
  ASSERT_TRUE(q.push(sample(20)));
  ASSERT_FALSE(q.push(sample(30))) << "full";
  EXPECT_TRUE(q.deliver_oldest(take));
  ASSERT_TRUE(q.push(sample(30)));
  EXPECT_TRUE(q.deliver_oldest(take));  // 20: the cover of a frame at 15
  ASSERT_TRUE(q.push(sample(40)));
  EXPECT_TRUE(q.covers(15));
  EXPECT_EQ(q.deliver_before(15, take), 0u) << "20 may have been the cover: nothing more before 15";
  q.deliver_through(15, take);
  EXPECT_EQ(got, (std::vector<TimeNs>{10, 20}));  // the plain rule's samples for a frame at 15
  EXPECT_EQ(q.misordered(), 0u);
  EXPECT_EQ(q.delivered_early(), 2u);
  // A frame at 35 gets 30 and 40, as without early delivery.
  got.clear();
  EXPECT_EQ(q.deliver_before(35, take), 1u);
  q.deliver_through(35, take);
  EXPECT_EQ(got, (std::vector<TimeNs>{30, 40}));
  // A frame older than an early sample that was not the last: counted.
  ASSERT_TRUE(q.push(sample(50)));
  ASSERT_TRUE(q.push(sample(60)));
  EXPECT_TRUE(q.deliver_oldest(take));
  EXPECT_TRUE(q.deliver_oldest(take));
  q.deliver_through(45, take);  // the rule: 50 only
  EXPECT_EQ(q.misordered(), 1u);
}

// ---- sequential and threaded runs with the IMU starting long before the camera ----

constexpr int kFrames = 40;

struct LateCamera {
  int lead;  ///< IMU samples before the first frame
  TimeNs imu_first() const { return kT0 - lead * kImuPeriod; }
  int imu_count() const { return lead + kFrames * 10 + 3; }  // ends just after the last frame's cover
};

struct Stream {
  std::uint64_t n = 0, hash = 3;
};
// What each half must receive: every sample up to the last frame's cover (the first at or after it).
Stream expected_stream(const LateCamera& c) {
  const TimeNs t_last = kT0 + (kFrames - 1) * kFramePeriod;
  Stream e;
  for (int i = 0; i < c.imu_count(); ++i) {
    const ImuSample s = fake_sample(i, c.imu_first());
    e.hash = imu_hash(e.hash, s);
    ++e.n;
    if (s.t_ns >= t_last) break;
  }
  return e;
}

void expect_stream(const FakeEngine& e, const Stream& want) {
  EXPECT_EQ(e.fe_imu_n_, want.n);
  EXPECT_EQ(e.fe_imu_hash_, want.hash) << "front end: every sample, in order";
  EXPECT_EQ(e.est_imu_n_, want.n);
  EXPECT_EQ(e.est_imu_hash_, want.hash) << "estimator: every sample, in order";
}

FakeEngine sequential_late(const LateCamera& c, SequentialStats* out = nullptr) {
  FakeImu imu(c.imu_count(), 0, 1, c.imu_first());
  FakeCamera cam(kFrames, 0, 2);
  FakeEngine engine;
  std::vector<std::uint8_t> img(cam.max_image_bytes());
  Packet pkt;
  const SequentialStats st = run_sequential(imu, cam, engine, ImageBuffer{img.data(), img.size()}, &pkt,
                                            [](const Packet&, const PoseStamped*) {});
  if (out != nullptr) *out = st;
  return engine;
}

class LateCameraTest : public ::testing::TestWithParam<int> {};

TEST_P(LateCameraTest, SequentialReplayDeliversEverySampleInOrder) {
  const LateCamera c{GetParam()};
  SequentialStats st;
  const FakeEngine e = sequential_late(c, &st);
  EXPECT_EQ(st.frames, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(st.imu_queue_drops, 0u);
  EXPECT_GT(st.imu_early_frontend, 0u) << "the queue must have filled before the first frame";
  EXPECT_EQ(st.imu_early_frontend, st.imu_early_estimator);
  EXPECT_LE(st.imu_early_frontend, static_cast<std::uint64_t>(c.lead));
  expect_stream(e, expected_stream(c));
  EXPECT_EQ(e.frames_.size(), static_cast<std::size_t>(kFrames));
}

/// Runs the pipeline with a watchdog: false if it had to be stopped after limit_s (a stall).
bool run_bounded(Pipeline<Packet>& pipe, int limit_s) {
  std::atomic<bool> done{false}, fired{false};
  std::thread watchdog([&] {
    const TimeNs end = Clock::now() + limit_s * kNsPerS;
    while (!done.load() && Clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (!done.load()) {
      fired = true;
      pipe.request_stop();
    }
  });
  pipe.run();
  done = true;
  watchdog.join();
  return !fired.load();
}

constexpr int kLimitS = 60;  // generous for ThreadSanitizer on a loaded 2-core machine; ~0.1-3 s normally

void expect_threaded_equals_sequential(const LateCamera& c, const PipelineConfig& cfg, int imu_jitter_us, Pace* pace,
                                       unsigned seed) {
  const FakeEngine ref = sequential_late(c);
  FakeImu imu(c.imu_count(), imu_jitter_us, seed, c.imu_first(), pace);
  FakeCamera cam(kFrames, 0, seed + 1, kT0, pace);
  FakeEngine engine;
  auto pipe = std::make_unique<Pipeline<Packet>>(cfg, imu, cam, engine);
  // Anchored as plv_latency anchors its pacer: just before the threads start (the sequential reference and
  // the pipeline's construction take long under sanitizers; a stale anchor would release a burst).
  if (pace != nullptr) pace->wall0 = Clock::now() + 20 * kNsPerMs;
  ASSERT_TRUE(run_bounded(*pipe, kLimitS)) << "stalled";
  const PipelineStats& st = pipe->stats();
  EXPECT_EQ(st.imu_samples, static_cast<std::uint64_t>(c.imu_count()));
  EXPECT_EQ(st.frames_read, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(st.frames_updated, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(st.ring_overflows(), 0u) << "pool " << st.frames_dropped_pool << ", packets " << st.packets_dropped
                                     << ", IMU rings " << st.imu_ring_overflows << ", misordered "
                                     << st.imu_early_misordered;
  EXPECT_GT(st.imu_early_frontend, 0u) << "the front end's queue must have filled before the first frame";
  EXPECT_GT(st.imu_early_estimator, 0u);
  EXPECT_EQ(st.imu_end, SourceStatus::kEnd);
  EXPECT_EQ(st.camera_end, SourceStatus::kEnd);
  expect_stream(engine, expected_stream(c));
  EXPECT_EQ(engine.fe_, ref.fe_);
  EXPECT_EQ(engine.est_, ref.est_);
  EXPECT_EQ(engine.hashes_, ref.hashes_);  // every update, in order, to the bit
  PoseStamped pose;
  EXPECT_TRUE(pipe->latest_pose(&pose));
  EXPECT_EQ(pose.frames, static_cast<std::uint64_t>(kFrames));
}

TEST_P(LateCameraTest, FastReplayWithBackpressureEqualsSequential) {
  PipelineConfig cfg;
  cfg.backpressure = true;
  cfg.fixed_rate = false;
  expect_threaded_equals_sequential(LateCamera{GetParam()}, cfg, 0, nullptr, 11);
}

TEST_P(LateCameraTest, FixedRateLoopWithBackpressureEqualsSequential) {
  PipelineConfig cfg;
  cfg.backpressure = true;
  cfg.fixed_rate = true;
  expect_threaded_equals_sequential(LateCamera{GetParam()}, cfg, 0, nullptr, 21);
}

TEST_P(LateCameraTest, RandomSchedulingWithBackpressureEqualsSequential) {
  PipelineConfig cfg;
  cfg.backpressure = true;
  cfg.fixed_rate = false;
  expect_threaded_equals_sequential(LateCamera{GetParam()}, cfg, 40, nullptr, 31);  // the IMU thread stalls
}

// Live policy (no backpressure, drop-newest, fixed-rate estimator at 200 Hz), sources paced on the
// monotonic clock 25 times faster than real time: a sample every 200 us, a frame every 2 ms, the first
// frame 1.2 s (2.4 s) after the first sample. The front end drains its ring on its 20 ms poll while it
// waits for the camera (100 samples a poll, the ring holds 1024): nothing may overflow.
TEST_P(LateCameraTest, PacedLiveDropNewestEqualsSequential) {
  const LateCamera c{GetParam()};
  PipelineConfig cfg;
  cfg.backpressure = false;
  cfg.fixed_rate = true;
  cfg.rate_hz = 200.0;
  Pace pace;
  pace.data0 = c.imu_first();
  // 25x real time on a plain host build; 5x where every access is instrumented or emulated (a sample
  // every 1 ms, a frame every 10 ms): the drop-newest policy must not drop in either, and the slower pace
  // keeps that a property of the pipeline rather than of the instrumented thread's speed.
  pace.speed = plv::platform::test::kStressScale == 1 ? 5 : 25;
  expect_threaded_equals_sequential(c, cfg, 0, &pace, 41);
}

// The other end: the IMU goes on for 60 s after the last frame (a camera that dies, a sequence cropped
// at the end of its images only). Under backpressure nothing may wait for a consumer that has finished:
// the front end's ring is not fed after its last frame and the estimator, with no frame to follow, hands
// the rest over. (Before, the IMU thread waited forever for room in the front end's ring.)
TEST(LateCamera, ImuGoingOnAfterTheLastFrameDoesNotStall) {
  const int n = kFrames * 10 + 12000;
  FakeEngine ref;
  {
    FakeImu imu(n, 0, 1);
    FakeCamera cam(kFrames, 0, 2);
    std::vector<std::uint8_t> img(cam.max_image_bytes());
    Packet pkt;
    run_sequential(imu, cam, ref, ImageBuffer{img.data(), img.size()}, &pkt, [](const Packet&, const PoseStamped*) {});
  }
  for (const bool fixed_rate : {false, true}) {
    SCOPED_TRACE(fixed_rate ? "fixed-rate loop" : "wait for data");
    PipelineConfig cfg;
    cfg.backpressure = true;
    cfg.fixed_rate = fixed_rate;
    FakeImu imu(n, 0, 51);
    FakeCamera cam(kFrames, 0, 52);
    FakeEngine engine;
    auto pipe = std::make_unique<Pipeline<Packet>>(cfg, imu, cam, engine);
    ASSERT_TRUE(run_bounded(*pipe, kLimitS)) << "stalled";
    const PipelineStats& st = pipe->stats();
    EXPECT_EQ(st.imu_samples, static_cast<std::uint64_t>(n));
    EXPECT_EQ(st.imu_end, SourceStatus::kEnd);
    EXPECT_EQ(st.frames_updated, static_cast<std::uint64_t>(kFrames));
    EXPECT_EQ(st.ring_overflows(), 0u);
    EXPECT_EQ(engine.fe_, ref.fe_);
    EXPECT_EQ(engine.hashes_, ref.hashes_);  // every update to the bit; only samples after the last frame differ
  }
}

INSTANTIATE_TEST_SUITE_P(ImuLead, LateCameraTest, ::testing::Values(6000, 12000),
                         [](const ::testing::TestParamInfo<int>& i) { return std::to_string(i.param / 200) + "s"; });

}  // namespace
