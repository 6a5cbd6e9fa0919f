#include "record_only.hpp"

#include <cstdio>
#include <ctime>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "asl_recorder.hpp"
#include "plv/platform/buffer_pool.hpp"
#include "plv/platform/histogram.hpp"
#include "plv/platform/spsc_ring.hpp"
#include "png_writer.hpp"

namespace plv::live {

namespace {

using platform::Clock;
using platform::SourceStatus;

void print_latency(const char* what, const platform::LatencyHistogram& h) {
  if (h.count() == 0) {
    std::printf("  %s latency: no samples\n", what);
    return;
  }
  std::printf("  %s stamp->hand-over latency: p50 %.3f ms, p99 %.3f ms, max %.3f ms (n=%llu)\n", what,
              static_cast<double>(h.quantile(0.5)) / 1e6, static_cast<double>(h.quantile(0.99)) / 1e6,
              static_cast<double>(h.max()) / 1e6, static_cast<unsigned long long>(h.count()));
}

}  // namespace

int run_record_only(const LiveConfig& cfg, platform::ImuSource& imu, platform::CameraSource& cam,
                    std::atomic<bool>& stop) {
  std::string err;
  std::unique_ptr<AslRecorder> rec;
  if (!cfg.record_path.empty()) {
    rec = AslRecorder::create(cfg.record_path, write_grey_png, cfg.camera_calibration, cfg.imu_calibration, &err);
    if (!rec) {
      std::fprintf(stderr, "error: %s\n", err.c_str());
      return 1;
    }
  }

  auto imu_ring = std::make_unique<platform::SpscRing<platform::ImuSample, 4096>>();
  auto pool = std::make_unique<platform::ImagePool<8>>(cam.max_image_bytes());
  std::vector<std::uint8_t> scratch(cam.max_image_bytes());  // frames read while the pool is empty
  std::atomic<int> imu_state{0};                             // 0 running, 1 ended, 2 error
  std::atomic<int> cam_state{0};
  std::atomic<std::uint64_t> cam_pool_drops{0};
  // The sources' counters as their reading threads last saw them (the main thread must not call stats()
  // while a reader may be inside read()).
  struct Counters {
    std::atomic<std::uint64_t> delivered{0}, dropped{0};
    void take(const platform::SourceStats& s) {
      delivered.store(s.delivered, std::memory_order_relaxed);
      dropped.store(s.dropped, std::memory_order_relaxed);
    }
  } imu_counts, cam_counts;

  std::thread imu_thread([&] {
    platform::ImuSample s;
    while (!stop.load()) {
      const SourceStatus st = imu.read(&s, 100 * plv::kNsPerMs);
      imu_counts.take(imu.stats());
      if (st == SourceStatus::kOk) {
        if (!imu_ring->try_push(s)) continue;  // counted by the ring
      } else if (st == SourceStatus::kEnd || st == SourceStatus::kError) {
        imu_state.store(st == SourceStatus::kEnd ? 1 : 2);
        return;
      }
    }
  });
  std::thread cam_thread([&] {
    platform::ImageMeta m;
    std::int32_t idx = -1;  // a pool buffer held until a frame is written into it
    while (!stop.load()) {
      if (idx < 0) idx = pool->acquire();
      platform::ImageBuffer dst = idx >= 0 ? platform::ImageBuffer{pool->data(idx), pool->buffer_bytes()}
                                           : platform::ImageBuffer{scratch.data(), scratch.size()};
      const SourceStatus st = cam.read(dst, &m, 200 * plv::kNsPerMs);
      cam_counts.take(cam.stats());
      if (st == SourceStatus::kOk) {
        if (idx < 0) {
          cam_pool_drops.fetch_add(1);  // read into scratch to keep the driver draining: no pool buffer free
          continue;
        }
        const platform::FrameInfo info = platform::frame_info(idx, m);
        if (pool->publish(info)) idx = -1;
      } else if (st == SourceStatus::kEnd || st == SourceStatus::kError) {
        cam_state.store(st == SourceStatus::kEnd ? 1 : 2);
        return;
      }
    }
  });

  platform::LatencyHistogram imu_lat;
  platform::LatencyHistogram cam_lat;
  const plv::TimeNs start = Clock::now();
  const auto end = start + static_cast<plv::TimeNs>(cfg.duration_s * 1e9);
  plv::TimeNs next_report = start + plv::kNsPerS;
  bool failed = false;
  // Hands what the readers queued to the recorder. While running at most two images per pass, so a slow
  // disk shows as pool starvation (counted), never as a main loop that stops checking the time; after
  // the readers have stopped, everything (nothing they delivered is lost).
  auto drain = [&](bool all) {
    platform::ImuSample s;
    while (imu_ring->try_pop(s)) {
      imu_lat.record(Clock::now() - s.t_ns);
      if (rec && !failed && !rec->add_imu(s, &err)) failed = true;
    }
    platform::FrameInfo f;
    for (int k = 0; (all || k < 2) && pool->try_take(f); ++k) {
      cam_lat.record(Clock::now() - f.t_ns);
      const platform::ImageMeta m{f.t_ns, f.width, f.height, f.stride, f.sequence};
      if (rec && !failed && !rec->add_image(m, pool->data(f.index), &err)) failed = true;
      pool->release(f.index);
    }
  };
  while (!stop.load() && Clock::now() < end && imu_state.load() == 0 && cam_state.load() == 0) {
    drain(false);
    if (failed) break;
    const plv::TimeNs now = Clock::now();
    if (now >= next_report) {
      next_report += plv::kNsPerS;
      std::printf("t=%5.1f s  imu %llu ok %llu dropped  |  camera %llu ok %llu dropped (%llu no pool buffer)\n",
                  static_cast<double>(now - start) / 1e9, static_cast<unsigned long long>(imu_counts.delivered.load()),
                  static_cast<unsigned long long>(imu_counts.dropped.load()),
                  static_cast<unsigned long long>(cam_counts.delivered.load()),
                  static_cast<unsigned long long>(cam_counts.dropped.load()),
                  static_cast<unsigned long long>(cam_pool_drops.load()));
      std::fflush(stdout);
    }
    timespec ts{0, 1'000'000};
    nanosleep(&ts, nullptr);
  }
  stop.store(true);
  imu_thread.join();
  cam_thread.join();
  drain(true);
  if (failed) std::fprintf(stderr, "error: recording: %s\n", err.c_str());
  std::printf("summary (%s):\n", cfg.record_path.empty() ? "not recorded" : cfg.record_path.c_str());
  std::printf("  imu: %llu delivered, %llu dropped, ring overflows %llu; last message: %s\n",
              static_cast<unsigned long long>(imu.stats().delivered),
              static_cast<unsigned long long>(imu.stats().dropped),
              static_cast<unsigned long long>(imu_ring->overflow_count()), imu.last_error());
  std::printf("  camera: %llu delivered, %llu dropped, %llu without a pool buffer; last message: %s\n",
              static_cast<unsigned long long>(cam.stats().delivered),
              static_cast<unsigned long long>(cam.stats().dropped),
              static_cast<unsigned long long>(cam_pool_drops.load()), cam.last_error());
  print_latency("imu", imu_lat);
  print_latency("camera", cam_lat);
  if (rec) {
    if (!rec->finish(&err)) {
      std::fprintf(stderr, "error: %s\n", err.c_str());
      failed = true;
    }
    std::printf("  recorded %llu IMU rows, %llu images\n", static_cast<unsigned long long>(rec->imu_rows()),
                static_cast<unsigned long long>(rec->images()));
  }
  if (imu_state.load() == 2 || cam_state.load() == 2) {
    std::fprintf(stderr, "error: a source failed (see last messages above)\n");
    return 1;
  }
  return failed ? 1 : 0;
}

}  // namespace plv::live
