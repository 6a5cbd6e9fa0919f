// plv_live: runs the live sensors -- a V4L2 camera and an IMU over CAN or SPI (ADIS16448) -- from a
// YAML file, optionally recording an ASL folder that replays exactly (docs/drivers.md, "plv_live").
//
//   plv_live CONFIG.yaml [--record DIR] [--duration S]
//
// One thread per sensor reads its source into an SPSC ring (IMU) or the image pool (camera); the main
// thread drains them, records, and prints once per second what arrived and what was dropped, with the
// latency from each sample's stamp to its hand-over (p50 / p99 / max). The estimator is not driven
// from here yet (see docs/drivers.md, "Remaining").
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "asl_recorder.hpp"
#include "live_config.hpp"
#include "plv/platform/buffer_pool.hpp"
#include "plv/platform/histogram.hpp"
#include "plv/platform/spsc_ring.hpp"
#include "png_writer.hpp"

namespace {

using plv::platform::Clock;
using plv::platform::SourceStatus;

std::atomic<bool> g_stop{false};
void on_signal(int /*sig*/) { g_stop.store(true); }

void print_latency(const char* what, const plv::platform::LatencyHistogram& h) {
  if (h.count() == 0) {
    std::printf("  %s latency: no samples\n", what);
    return;
  }
  std::printf("  %s stamp->hand-over latency: p50 %.3f ms, p99 %.3f ms, max %.3f ms (n=%llu)\n", what,
              static_cast<double>(h.quantile(0.5)) / 1e6, static_cast<double>(h.quantile(0.99)) / 1e6,
              static_cast<double>(h.max()) / 1e6, static_cast<unsigned long long>(h.count()));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: plv_live CONFIG.yaml [--record DIR] [--duration S]\n");
    return 2;
  }
  std::string err;
  plv::live::LiveConfig cfg;
  if (!plv::live::load_live_config(argv[1], &cfg, &err)) {
    std::fprintf(stderr, "error: %s\n", err.c_str());
    return 1;
  }
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--record" && i + 1 < argc) {
      cfg.record_path = argv[++i];
    } else if (a == "--duration" && i + 1 < argc) {
      cfg.duration_s = std::atof(argv[++i]);
    } else {
      std::fprintf(stderr, "error: unknown or incomplete option %s\n", a.c_str());
      return 2;
    }
  }

  // Sources. Any failure names the device and the step.
  auto cam = plv::drivers::V4l2Camera::open(cfg.camera, &err);
  if (!cam) {
    std::fprintf(stderr, "error: %s\n", err.c_str());
    return 1;
  }
  std::unique_ptr<plv::drivers::SpidevTransport> spi;
  std::unique_ptr<plv::platform::ImuSource> imu;
  if (cfg.imu == plv::live::ImuKind::kCan) {
    imu = plv::drivers::CanImuSource::open(cfg.can, &err);
  } else {
    spi = plv::drivers::SpidevTransport::open(cfg.spi, &err);
    if (spi) imu = plv::drivers::Adis16448::open(*spi, plv::platform::system_time_source(), cfg.adis, &err);
  }
  if (!imu) {
    std::fprintf(stderr, "error: %s\n", err.c_str());
    return 1;
  }
  std::unique_ptr<plv::live::AslRecorder> rec;
  if (!cfg.record_path.empty()) {
    rec = plv::live::AslRecorder::create(cfg.record_path, plv::live::write_grey_png, cfg.camera_calibration,
                                         cfg.imu_calibration, &err);
    if (!rec) {
      std::fprintf(stderr, "error: %s\n", err.c_str());
      return 1;
    }
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  auto imu_ring = std::make_unique<plv::platform::SpscRing<plv::platform::ImuSample, 4096>>();
  auto pool = std::make_unique<plv::platform::ImagePool<8>>(cam->max_image_bytes());
  std::vector<std::uint8_t> scratch(cam->max_image_bytes());  // frames read while the pool is empty
  std::atomic<int> imu_state{0};                              // 0 running, 1 ended, 2 error
  std::atomic<int> cam_state{0};
  std::atomic<std::uint64_t> cam_pool_drops{0};

  std::thread imu_thread([&] {
    plv::platform::ImuSample s;
    while (!g_stop.load()) {
      const SourceStatus st = imu->read(&s, 100 * plv::platform::kNsPerMs);
      if (st == SourceStatus::kOk) {
        if (!imu_ring->try_push(s)) continue;  // counted by the ring
      } else if (st == SourceStatus::kEnd || st == SourceStatus::kError) {
        imu_state.store(st == SourceStatus::kEnd ? 1 : 2);
        return;
      }
    }
  });
  std::thread cam_thread([&] {
    plv::platform::ImageMeta m;
    std::int32_t idx = -1;  // a pool buffer held until a frame is written into it
    while (!g_stop.load()) {
      if (idx < 0) idx = pool->acquire();
      plv::platform::ImageBuffer dst = idx >= 0 ? plv::platform::ImageBuffer{pool->data(idx), pool->buffer_bytes()}
                                                : plv::platform::ImageBuffer{scratch.data(), scratch.size()};
      const SourceStatus st = cam->read(dst, &m, 200 * plv::platform::kNsPerMs);
      if (st == SourceStatus::kOk) {
        if (idx < 0) {
          cam_pool_drops.fetch_add(1);  // read into scratch to keep the driver draining: no pool buffer free
          continue;
        }
        plv::platform::FrameInfo info;
        info.index = idx;
        info.width = m.width;
        info.height = m.height;
        info.stride = m.stride;
        info.bytes = m.stride * m.height;
        info.sequence = m.sequence;
        info.stamp_ns = m.stamp_ns;
        if (pool->publish(info)) idx = -1;
      } else if (st == SourceStatus::kEnd || st == SourceStatus::kError) {
        cam_state.store(st == SourceStatus::kEnd ? 1 : 2);
        return;
      }
    }
  });

  plv::platform::LatencyHistogram imu_lat;
  plv::platform::LatencyHistogram cam_lat;
  const plv::TimeNs start = Clock::now();
  const auto end = start + static_cast<plv::TimeNs>(cfg.duration_s * 1e9);
  plv::TimeNs next_report = start + plv::platform::kNsPerS;
  bool failed = false;
  while (!g_stop.load() && Clock::now() < end && imu_state.load() == 0 && cam_state.load() == 0) {
    plv::platform::ImuSample s;
    while (imu_ring->try_pop(s)) {
      imu_lat.record(Clock::now() - s.stamp_ns);
      if (rec && !rec->add_imu(s, &err)) failed = true;
    }
    plv::platform::FrameInfo f;
    // At most two images per pass, so a slow disk shows as pool starvation (counted), never as a
    // main loop that stops checking the time.
    for (int k = 0; k < 2 && pool->try_take(f); ++k) {
      cam_lat.record(Clock::now() - f.stamp_ns);
      plv::platform::ImageMeta m{f.stamp_ns, f.width, f.height, f.stride, f.sequence};
      if (rec && !rec->add_image(m, pool->data(f.index), &err)) failed = true;
      pool->release(f.index);
    }
    if (failed) {
      std::fprintf(stderr, "error: recording: %s\n", err.c_str());
      break;
    }
    const plv::TimeNs now = Clock::now();
    if (now >= next_report) {
      next_report += plv::platform::kNsPerS;
      const auto is = imu->stats();
      const auto cs = cam->stats();
      std::printf("t=%5.1f s  imu %llu ok %llu dropped  |  camera %llu ok %llu dropped (%llu no pool buffer)\n",
                  static_cast<double>(now - start) / 1e9, static_cast<unsigned long long>(is.delivered),
                  static_cast<unsigned long long>(is.dropped), static_cast<unsigned long long>(cs.delivered),
                  static_cast<unsigned long long>(cs.dropped), static_cast<unsigned long long>(cam_pool_drops.load()));
      std::fflush(stdout);
    }
    timespec ts{0, 1'000'000};
    nanosleep(&ts, nullptr);
  }
  g_stop.store(true);
  imu_thread.join();
  cam_thread.join();
  std::printf("summary (%s):\n", cfg.record_path.empty() ? "not recorded" : cfg.record_path.c_str());
  std::printf("  imu: %llu delivered, %llu dropped, ring overflows %llu; last message: %s\n",
              static_cast<unsigned long long>(imu->stats().delivered),
              static_cast<unsigned long long>(imu->stats().dropped),
              static_cast<unsigned long long>(imu_ring->overflow_count()), imu->last_error());
  std::printf("  camera: %llu delivered, %llu dropped, %llu without a pool buffer; last message: %s\n",
              static_cast<unsigned long long>(cam->stats().delivered),
              static_cast<unsigned long long>(cam->stats().dropped),
              static_cast<unsigned long long>(cam_pool_drops.load()), cam->last_error());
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
