#pragma once
// The threaded runtime (docs/platform.md): drivers -> rings -> update loop -> estimator -> pose output.
//
//   IMU thread      ImuSource  -> imu rings (one to the front end, one to the estimator)
//   camera thread   CameraSource -> ImagePool buffer (written once) -> front-end thread
//   front-end thread  frame + its IMU -> Engine::frontend_frame -> packet ring
//   estimator thread  fixed-rate loop (or wait-for-data in fast replay): drains the IMU ring, publishes
//                   the predicted pose every tick, and applies each packet once the IMU covers its stamp,
//                   waking between ticks when a packet arrives (not for IMU samples)
//
// Order is by timestamp, never by arrival (imu_queue.hpp), so the estimate equals run_sequential's. The
// threads keep draining their IMU rings while no frame or packet is there, and a full local queue hands
// its oldest samples to the engine early (the same calls in the same order; imu_queue.hpp), so an IMU
// that starts long before the camera neither fills a ring nor stalls the pipeline.
// Overflow policy: `backpressure` (fast, deterministic replay) makes producers wait for room; otherwise
// (live, paced) a full ring or pool drops the newest data, counted. All memory is allocated in the
// constructor; the threads allocate nothing (as far as the engine does not).
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <time.h>

#include "plv/platform/buffer_pool.hpp"
#include "plv/platform/clock.hpp"
#include "plv/platform/engine.hpp"
#include "plv/platform/fixed_rate_loop.hpp"
#include "plv/platform/histogram.hpp"
#include "plv/platform/imu_queue.hpp"
#include "plv/platform/latest_value.hpp"
#include "plv/platform/sensor_source.hpp"
#include "plv/platform/spsc_ring.hpp"
#include "plv/platform/thread.hpp"
#include "plv/platform/wakeup.hpp"

namespace plv::platform {

struct PipelineConfig {
  bool backpressure = false;  ///< true: producers wait for room (deterministic fast replay)
  bool fixed_rate = true;     ///< estimator on a FixedRateLoop; false: it sleeps until data arrives
  double rate_hz = 200.0;     ///< estimator loop rate
  /// Added to sensor stamps to get plv time (CLOCK_MONOTONIC) for latencies: 0 for live drivers; the
  /// replay's (monotonic start - dataset start) when paced.
  TimeNs stamp_to_mono_ns = 0;
  ThreadConfig imu_thread{"plv-imu", 256 * 1024, 0, -1};
  ThreadConfig camera_thread{"plv-camera", 256 * 1024, 0, -1};
  ThreadConfig frontend_thread{"plv-frontend", 1024 * 1024, 0, -1};
  ThreadConfig estimator_thread{"plv-estimator", 512 * 1024, 0, -1};
  std::size_t max_frames = 200'000;  ///< per-frame timing records kept (preallocated)
};

/// Per-frame timings (ns, plv time). Stages: camera (exposure stamp -> frame in the pool), queue (pool ->
/// front end starts), frontend, wait (packet ready -> estimator has IMU past the frame and starts),
/// backend (the update), e2e (exposure stamp -> pose with this frame published).
struct FrameTiming {
  TimeNs t_ns = 0;
  TimeNs camera_ns = 0;
  TimeNs queue_ns = 0;
  TimeNs frontend_ns = 0;
  TimeNs wait_ns = 0;
  TimeNs backend_ns = 0;
  TimeNs e2e_ns = 0;
};

struct PipelineStats {
  std::uint64_t imu_samples = 0;
  std::uint64_t frames_read = 0;
  std::uint64_t frames_dropped_pool = 0;  ///< no free image buffer (front end too slow)
  std::uint64_t packets_dropped = 0;      ///< packet ring full (estimator too slow)
  std::uint64_t imu_ring_overflows = 0;   ///< both IMU rings together
  /// Threads' local IMU queues: 0 by construction (a full queue delivers early, or with backpressure
  /// leaves the samples in the ring); kept for the reports that print it.
  std::uint64_t imu_queue_overflows = 0;
  /// Samples handed to the front end / estimator ahead of their frame because the thread's queue was full
  /// (an IMU stream starting long before the camera: "N IMU samples before the first frame").
  std::uint64_t imu_early_frontend = 0;
  std::uint64_t imu_early_estimator = 0;
  /// Frames stamped before samples that a full queue had already released with no frame in sight
  /// (ImuQueue::misordered, both halves): the engine saw such a frame's IMU out of the rule's order.
  std::uint64_t imu_early_misordered = 0;
  std::uint64_t frames_updated = 0;
  std::uint64_t frames_updated_between_ticks = 0;  ///< fixed-rate loop: applied on an early wake
  std::uint64_t poses_published = 0;
  std::uint64_t producer_waits = 0;  ///< backpressure waits (fast replay only)
  LoopStats loop{};
  SourceStatus imu_end = SourceStatus::kOk;
  SourceStatus camera_end = SourceStatus::kOk;
  std::uint64_t ring_overflows() const {
    return frames_dropped_pool + packets_dropped + imu_ring_overflows + imu_queue_overflows + imu_early_misordered;
  }
};

struct PipelineHistograms {
  LatencyHistogram camera, queue, frontend, wait, backend, e2e, imu_to_pose, loop_wake;
};

template <typename Packet, std::size_t kPoolFrames = 8, std::size_t kImuRing = 1024, std::size_t kPacketRing = 4,
          std::size_t kImuQueue = 4096>
class Pipeline {
 public:
  Pipeline(const PipelineConfig& cfg, ImuSource& imu, CameraSource& camera, Engine<Packet>& engine)
      : cfg_(cfg),
        imu_(imu),
        camera_(camera),
        engine_(engine),
        pool_(std::max<std::size_t>(camera.max_image_bytes(), 1)),
        scratch_(std::max<std::size_t>(camera.max_image_bytes(), 1)),
        fe_imu_(std::make_unique<ImuRing>()),
        est_imu_(std::make_unique<ImuRing>()),
        packets_(std::make_unique<PacketRing>()),
        fe_q_(std::make_unique<ImuQueue<kImuQueue>>()),
        est_q_(std::make_unique<ImuQueue<kImuQueue>>()),
        pending_(std::make_unique<Packet>()),
        newer_(kImuQueue),
        hist_(std::make_unique<PipelineHistograms>()),
        timings_(cfg.max_frames),
        fe_times_(cfg.max_frames) {}

  /// Starts the four threads and returns when all sources have ended and everything is processed (or
  /// request_stop() was called). The threads' creation reports are in reports().
  void run() {
    stop_ = false;
    RtThread est, fe, cam, imu;
    auto est_body = [this] { estimator_loop(); };
    auto fe_body = [this] { frontend_loop(); };
    auto cam_body = [this] { camera_loop(); };
    auto imu_body = [this] { imu_loop(); };
    reports_[0] = est.start(cfg_.estimator_thread, est_body);
    reports_[1] = fe.start(cfg_.frontend_thread, fe_body);
    reports_[2] = cam.start(cfg_.camera_thread, cam_body);
    reports_[3] = imu.start(cfg_.imu_thread, imu_body);
    imu.join();
    cam.join();
    fe.join();
    est.join();
    stats_.imu_ring_overflows = fe_imu_->stats().overflows + est_imu_->stats().overflows;
    stats_.imu_early_frontend = fe_q_->delivered_early();
    stats_.imu_early_estimator = est_q_->delivered_early();
    stats_.imu_early_misordered = fe_q_->misordered() + est_q_->misordered();
    stats_.producer_waits = producer_waits_.load();
  }
  void request_stop() noexcept { stop_ = true; }

  const PipelineStats& stats() const noexcept { return stats_; }
  const PipelineHistograms& histograms() const noexcept { return *hist_; }
  const ThreadReport* reports() const noexcept { return reports_; }
  /// Timing records of the updated frames, in order (valid after run()).
  const FrameTiming* timings() const noexcept { return timings_.data(); }
  std::size_t num_timings() const noexcept { return num_timings_; }
  /// The latest published pose (any thread, any time).
  bool latest_pose(PoseStamped* out) const noexcept { return pose_.load(*out); }

 private:
  using ImuRing = SpscRing<ImuSample, kImuRing>;
  using PacketRing = SpscRing<Packet, kPacketRing>;
  static constexpr TimeNs kPoll = 20 * kNsPerMs;                          // a blocked thread re-checks stop this often
  static constexpr TimeNs kNoBound = std::numeric_limits<TimeNs>::min();  // next frame's stamp unknown

  TimeNs mono(TimeNs stamp) const noexcept { return stamp + cfg_.stamp_to_mono_ns; }

  void wait_for_room() noexcept {
    producer_waits_.fetch_add(1, std::memory_order_relaxed);
    const timespec ts{0, 100'000};
    nanosleep(&ts, nullptr);
  }

  // ---- IMU thread ----
  void imu_loop() {
    while (!stop_) {
      ImuSample s;
      const SourceStatus st = imu_.read(&s, kPoll);
      if (st == SourceStatus::kTimeout) continue;
      if (st != SourceStatus::kOk) {
        stats_.imu_end = st;
        break;
      }
      ++stats_.imu_samples;
      // After the front end's last frame nothing reads its ring (nor would run_sequential deliver these).
      if (!frontend_done_.load(std::memory_order_acquire)) push_imu(*fe_imu_, fe_imu_wake_, s, &frontend_done_);
      push_imu(*est_imu_, est_wake_, s, nullptr);
    }
    imu_done_.store(true, std::memory_order_release);
    fe_imu_wake_.notify();
    est_wake_.notify();
    packet_wake_.notify();
  }
  void push_imu(ImuRing& ring, Wakeup& wake, const ImuSample& s, const std::atomic<bool>* consumer_done) {
    if (cfg_.backpressure) {
      while (ring.size_approx() >= ring.capacity() && !stop_) {
        if (consumer_done != nullptr && consumer_done->load(std::memory_order_acquire)) return;
        wait_for_room();
      }
    }
    if (ring.try_push(s)) wake.notify();  // a rejected push is counted by the ring
  }

  // ---- camera thread ----
  void camera_loop() {
    std::int32_t idx = -1;  // a buffer held across a timeout is reused, never leaked
    while (!stop_) {
      if (idx < 0) idx = pool_.acquire();
      while (idx < 0 && cfg_.backpressure && !stop_) {
        wait_for_room();
        idx = pool_.acquire();
      }
      ImageBuffer buf{idx >= 0 ? pool_.data(idx) : scratch_.data(), idx >= 0 ? pool_.buffer_bytes() : scratch_.size()};
      ImageMeta meta;
      const SourceStatus st = camera_.read(buf, &meta, kPoll);
      if (st == SourceStatus::kTimeout) continue;
      if (st != SourceStatus::kOk) {
        stats_.camera_end = st;
        break;
      }
      ++stats_.frames_read;
      if (idx < 0) {  // read into scratch so the source stays in step; the frame is dropped, counted
        ++stats_.frames_dropped_pool;
        continue;
      }
      const FrameInfo info = frame_info(idx, meta);
      camera_ns_at(idx) = Clock::now();  // before publish: the pool's ring orders it
      pool_.publish(info);
      idx = -1;
      frame_wake_.notify();
    }
    camera_done_.store(true, std::memory_order_release);
    frame_wake_.notify();
  }

  // ---- front-end thread ----
  void frontend_loop() {
    for (;;) {
      FrameInfo info;
      if (!take_frame(&info)) break;
      const TimeNs taken = Clock::now();
      // The estimator's bound on its next packet (drain_estimator): every earlier packet is pushed by now.
      fe_frame_stamp_.store(info.t_ns, std::memory_order_release);
      // Its IMU: everything up to the first sample at or after the frame, or the end of the stream.
      while (!fe_q_->covers(info.t_ns) && !stop_) {
        if (!pull_frontend_imu(info.t_ns)) break;  // IMU ended
      }
      fe_q_->deliver_through(info.t_ns, [&](const ImuSample& s) { engine_.frontend_imu(s); });
      ImageMeta meta;
      meta.t_ns = info.t_ns;
      meta.width = info.width;
      meta.height = info.height;
      meta.stride = info.stride;
      meta.sequence = info.sequence;
      const std::uint8_t* px = pool_.data(info.index);
      if (cfg_.backpressure) {
        while (packets_->size_approx() >= packets_->capacity() && !stop_) wait_for_room();
      }
      TimeNs fe_ns = 0;
      const bool pushed = packets_->try_push_with([&](Packet& slot) {
        const TimeNs t0 = Clock::now();
        engine_.frontend_frame(meta, px, &slot);
        fe_ns = Clock::now() - t0;
      });
      if (!pushed) {
        ++stats_.packets_dropped;
      } else {
        record_fe(info.t_ns, camera_ns_at(info.index) - mono(info.t_ns), taken - camera_ns_at(info.index), fe_ns);
        est_wake_.notify();
        packet_wake_.notify();
      }
      pool_.release(info.index);
    }
    frontend_done_.store(true, std::memory_order_release);
    est_wake_.notify();
    packet_wake_.notify();
  }
  bool take_frame(FrameInfo* info) {
    for (;;) {
      const std::uint32_t t = frame_wake_.ticket();
      if (pool_.try_take(*info)) return true;
      drain_frontend(kNoBound);  // no frame yet (a camera starting late): keep the IMU ring from filling
      if (camera_done_.load(std::memory_order_acquire)) return pool_.try_take(*info);
      if (stop_) return false;
      frame_wake_.wait(t, kPoll);
    }
  }
  /// Moves samples from the front end's ring to its queue for the frame at t, sleeping until at least
  /// one arrived; false once the IMU ended.
  bool pull_frontend_imu(TimeNs t) {
    for (;;) {
      const std::uint32_t ticket = fe_imu_wake_.ticket();
      if (drain_frontend(t) > 0) return true;
      if (imu_done_.load(std::memory_order_acquire)) return drain_frontend(t) > 0;
      if (stop_) return false;
      fe_imu_wake_.wait(ticket, kPoll);
    }
  }
  std::size_t drain_frontend(TimeNs bound) {
    return drain(*fe_imu_, *fe_q_, bound, false, [this](const ImuSample& s) { engine_.frontend_imu(s); });
  }
  /// Moves every sample it can from ring to q; returns how many. A full queue makes room by delivering
  /// early (imu_queue.hpp): the samples older than `bound` (at most the next frame's stamp; kNoBound if
  /// unknown); with no bound the oldest sample, except under backpressure, where the samples stay in the
  /// ring and the producer waits (a fast replay's IMU runs ahead of the frames, so the next frame's stamp
  /// may lie anywhere in the queue); and any sample once `no_more_frames`.
  template <typename Q, typename Deliver>
  std::size_t drain(ImuRing& ring, Q& q, TimeNs bound, bool no_more_frames, const Deliver& deliver) {
    std::size_t n = 0;
    for (;;) {
      if (q.full()) {
        if (bound != kNoBound) q.deliver_before(bound, deliver);
        if (q.full() && (no_more_frames || (bound == kNoBound && !cfg_.backpressure))) q.deliver_oldest(deliver);
        if (q.full()) break;  // it covers the frame held (or backpressure): the rest waits in the ring
      }
      ImuSample s;
      if (!ring.try_pop(s)) break;
      q.push(s);
      ++n;
    }
    return n;
  }

  // ---- estimator thread ----
  void estimator_loop() {
    if (cfg_.fixed_rate) {
      fixed_rate_loop();
      return;
    }
    while (!stop_) {  // wait for data: sleep until an IMU sample or a packet arrives
      const std::uint32_t ticket = est_wake_.ticket();
      const std::size_t got = drain_estimator();
      bool progressed = got > 0;
      progressed |= apply_ready_packets();
      if (got > 0) publish(est_q_->size() > 0 ? mono(est_q_->back().t_ns) : 0);
      if (finished()) break;
      if (!progressed) est_wake_.wait(ticket, kPoll);
    }
  }
  // The 200 Hz grid drains the IMU and publishes the pose; between deadlines the thread sleeps on
  // packet_wake_ (packets and end of stream only, so IMU samples do not wake it), and applies a packet
  // as soon as it arrives. Only while a packet waits for its IMU cover does it sleep on est_wake_ (any
  // data), so the covering sample wakes it; that is at most one wake per IMU sample, never a spin.
  void fixed_rate_loop() {
    FixedRateLoop loop(LoopConfig{cfg_.rate_hz, 0}, system_time_source(), &hist_->loop_wake);
    while (!stop_) {
      Tick tick;
      bool due = false;
      while (!due) {
        const bool need_imu = have_pending_;
        Wakeup& wake = need_imu ? est_wake_ : packet_wake_;
        const std::uint32_t ticket = wake.ticket();  // before looking at the rings: no lost wake-up
        const std::uint64_t before = stats_.frames_updated;
        apply_ready_packets();
        stats_.frames_updated_between_ticks += stats_.frames_updated - before;
        if (finished() || stop_) break;
        if (have_pending_ != need_imu) continue;  // now waiting for something else: take that ticket
        due = loop.wait_next_or(wake, ticket, &tick);
      }
      if (!due) break;
      const std::size_t got = drain_estimator();
      apply_ready_packets();
      if (got > 0) publish(est_q_->size() > 0 ? mono(est_q_->back().t_ns) : 0);
      loop.end_tick();
      if (finished()) break;
    }
    stats_.loop = loop.stats();
  }
  bool finished() const {
    return frontend_done_.load(std::memory_order_acquire) && imu_done_.load(std::memory_order_acquire) &&
           !have_pending_ && packets_->size_approx() == 0;
  }
  bool take_packet() {
    if (have_pending_) return true;
    if (!packets_->try_pop(*pending_)) return false;
    have_pending_ = true;
    pending_ready_ = Clock::now();
    return true;
  }
  /// What the estimator knows of its next frame's stamp: the packet it holds (or takes now); else the
  /// frame the front end holds, read before the packet ring was found empty, so every earlier packet had
  /// been pushed and applied (a stale value is an older frame's stamp, still a lower bound); else none.
  /// no_more_frames: the front end has finished and its last packet is applied.
  std::size_t drain_estimator() {
    const bool fe_done = frontend_done_.load(std::memory_order_acquire);
    const TimeNs fe_frame = fe_frame_stamp_.load(std::memory_order_acquire);
    const bool held = take_packet();
    const TimeNs bound = held ? pending_->t_ns : (fe_done ? kNoBound : fe_frame);
    return drain(*est_imu_, *est_q_, bound, fe_done && !held, [this](const ImuSample& s) { engine_.estimator_imu(s); });
  }
  bool apply_ready_packets() {
    bool any = false;
    for (;;) {
      if (!take_packet()) return any;
      const TimeNs t_k = pending_->t_ns;
      while (!est_q_->covers(t_k)) {  // the IMU past the frame may already be in the ring
        if (drain_estimator() == 0) break;
      }
      const bool imu_over = imu_done_.load(std::memory_order_acquire) && est_imu_->size_approx() == 0;
      if (!est_q_->covers(t_k) && !imu_over) return any;
      const TimeNs t0 = Clock::now();
      est_q_->deliver_through(t_k, [&](const ImuSample& s) { engine_.estimator_imu(s); });
      engine_.estimator_frame(*pending_);
      const TimeNs t1 = Clock::now();
      have_pending_ = false;
      ++stats_.frames_updated;
      publish(0);
      const TimeNs t2 = Clock::now();
      record_be(t_k, t0 - pending_ready_, t1 - t0, t2 - mono(t_k));
      any = true;
    }
  }
  void publish(TimeNs newest_sample_mono) {
    const std::size_t n = est_q_->copy_to(newer_.data(), newer_.size());
    PoseStamped pose;
    if (!engine_.predict(newer_.data(), n, &pose)) return;
    pose.frames = stats_.frames_updated;
    pose_.store(pose);
    ++stats_.poses_published;
    if (newest_sample_mono != 0) hist_->imu_to_pose.record(Clock::now() - newest_sample_mono);
  }

  // ---- timing records (front end writes fe_times_, estimator writes timings_; both by frame order) ----
  struct FeTime {
    TimeNs t_ns, camera_ns, queue_ns, frontend_ns;
  };
  void record_fe(TimeNs stamp, TimeNs camera, TimeNs queue, TimeNs fe) {
    hist_->camera.record(camera);
    hist_->queue.record(queue);
    hist_->frontend.record(fe);
    const std::size_t i = fe_count_.load(std::memory_order_relaxed);
    if (i < fe_times_.size()) {
      fe_times_[i] = FeTime{stamp, camera, queue, fe};
      fe_count_.store(i + 1, std::memory_order_release);
    }
  }
  void record_be(TimeNs stamp, TimeNs wait, TimeNs backend, TimeNs e2e) {
    hist_->wait.record(wait);
    hist_->backend.record(backend);
    hist_->e2e.record(e2e);
    if (num_timings_ >= timings_.size()) return;
    FrameTiming& ft = timings_[num_timings_++];
    ft.t_ns = stamp;
    ft.wait_ns = wait;
    ft.backend_ns = backend;
    ft.e2e_ns = e2e;
    // The front end's record of the same frame (it was pushed before the packet, so it is visible).
    const std::size_t n = fe_count_.load(std::memory_order_acquire);
    while (fe_scan_ < n && fe_times_[fe_scan_].t_ns < stamp) ++fe_scan_;
    if (fe_scan_ < n && fe_times_[fe_scan_].t_ns == stamp) {
      ft.camera_ns = fe_times_[fe_scan_].camera_ns;
      ft.queue_ns = fe_times_[fe_scan_].queue_ns;
      ft.frontend_ns = fe_times_[fe_scan_].frontend_ns;
    }
  }
  TimeNs& camera_ns_at(std::int32_t idx) noexcept { return camera_at_[static_cast<std::size_t>(idx)]; }

  PipelineConfig cfg_;
  ImuSource& imu_;
  CameraSource& camera_;
  Engine<Packet>& engine_;
  ImagePool<kPoolFrames> pool_;
  std::vector<std::uint8_t> scratch_;
  std::unique_ptr<ImuRing> fe_imu_, est_imu_;
  std::unique_ptr<PacketRing> packets_;
  std::unique_ptr<ImuQueue<kImuQueue>> fe_q_, est_q_;
  std::unique_ptr<Packet> pending_;
  bool have_pending_ = false;
  TimeNs pending_ready_ = 0;
  std::vector<ImuSample> newer_;
  std::unique_ptr<PipelineHistograms> hist_;
  std::vector<FrameTiming> timings_;
  std::size_t num_timings_ = 0;
  std::vector<FeTime> fe_times_;
  std::atomic<std::size_t> fe_count_{0};
  std::size_t fe_scan_ = 0;
  // Written by the camera thread before publish(), read by the front end after try_take(): ordered by
  // the pool's ring (release / acquire).
  TimeNs camera_at_[kPoolFrames] = {};
  SeqLockValue<PoseStamped> pose_;
  // est_wake_: any estimator input (IMU samples, packets, end of stream); packet_wake_: packets and
  // end of stream only (what may wake the fixed-rate loop between deadlines).
  Wakeup fe_imu_wake_, est_wake_, packet_wake_, frame_wake_;
  std::atomic<bool> imu_done_{false}, camera_done_{false}, frontend_done_{false}, stop_{false};
  std::atomic<TimeNs> fe_frame_stamp_{kNoBound};  ///< the frame the front end holds (or held last)
  std::atomic<std::uint64_t> producer_waits_{0};
  PipelineStats stats_;
  ThreadReport reports_[4];
};

}  // namespace plv::platform
