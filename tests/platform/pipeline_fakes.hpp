#pragma once
// Fake sources and a fake engine for the pipeline tests (test_pipeline.cpp, test_pipeline_late_camera.cpp).
// The engine hashes every call with its data, so any change of order or content changes its hashes; the
// sources can stall at random (jitter) or be paced against the monotonic clock like a live sensor.
#include <time.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "plv/platform/clock.hpp"
#include "plv/platform/engine.hpp"
#include "plv/platform/sensor_source.hpp"

namespace plv::platform::fakes {

inline constexpr TimeNs kImuPeriod = 5'000'000;     // 200 Hz
inline constexpr TimeNs kFramePeriod = 50'000'000;  // 20 Hz
inline constexpr TimeNs kT0 = 1'403'638'538'577'829'376;
inline constexpr std::uint32_t kW = 64, kH = 48;

inline std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  h ^= v + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
  return h * 0xFF51AFD7ED558CCDULL;
}
inline std::uint64_t bits(double d) {
  std::uint64_t u = 0;
  std::memcpy(&u, &d, sizeof u);
  return u;
}
inline void jitter(std::mt19937* rng, int max_us) {
  if (max_us <= 0) return;
  const int us = static_cast<int>((*rng)() % static_cast<unsigned>(max_us));
  const timespec ts{0, us * 1000L};
  nanosleep(&ts, nullptr);
}

/// Releases a sample stamped t at wall0 + (t - data0) / speed on CLOCK_MONOTONIC (a live sensor, sped up).
struct Pace {
  TimeNs data0 = 0;
  TimeNs wall0 = 0;
  TimeNs speed = 1;
  TimeNs release(TimeNs stamp) const noexcept { return wall0 + (stamp - data0) / speed; }
};
/// Waits for a paced release within timeout_ns; false (kTimeout) if it is further away.
inline bool wait_release(const Pace* pace, TimeNs stamp, TimeNs timeout_ns) {
  if (pace == nullptr) return true;
  const TimeNs release = pace->release(stamp);
  const TimeNs now = Clock::now();
  if (release <= now) return true;
  const bool in_time = release - now <= timeout_ns;
  const timespec ts = to_timespec(in_time ? release : now + timeout_ns);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
  return in_time;
}

/// The i-th sample of the fake IMU stream whose first sample is at `first` (off the frame grid).
inline ImuSample fake_sample(int i, TimeNs first) {
  ImuSample s;
  s.t_ns = first + i * kImuPeriod + (i % 3);
  s.gyro_rad_s = {0.01 * i, -0.002 * i, 0.3};
  s.accel_m_s2 = {0.0, 0.1 * (i % 7), 9.81};
  s.sequence = static_cast<std::uint64_t>(i);
  return s;
}

class FakeImu final : public ImuSource {
 public:
  FakeImu(int n, int jitter_us, unsigned seed, TimeNs first = kT0 - 20'000'000, const Pace* pace = nullptr)
      : n_(n), jitter_us_(jitter_us), first_(first), pace_(pace), rng_(seed) {}
  SourceStatus read(ImuSample* out, TimeNs timeout_ns) override {
    if (i_ >= n_) return SourceStatus::kEnd;
    const ImuSample s = fake_sample(i_, first_);
    if (!wait_release(pace_, s.t_ns, timeout_ns)) return SourceStatus::kTimeout;
    jitter(&rng_, jitter_us_);
    *out = s;
    ++i_;
    ++stats_.delivered;
    return SourceStatus::kOk;
  }
  SourceStats stats() const override { return stats_; }
  const char* last_error() const override { return ""; }

 private:
  int n_, jitter_us_, i_ = 0;
  TimeNs first_;
  const Pace* pace_;
  std::mt19937 rng_;
  SourceStats stats_;
};

class FakeCamera final : public CameraSource {
 public:
  FakeCamera(int n, int jitter_us, unsigned seed, TimeNs first = kT0, const Pace* pace = nullptr)
      : n_(n), jitter_us_(jitter_us), first_(first), pace_(pace), rng_(seed) {}
  std::size_t max_image_bytes() const override { return kW * kH; }
  SourceStatus read(ImageBuffer dst, ImageMeta* meta, TimeNs timeout_ns) override {
    if (k_ >= n_) return SourceStatus::kEnd;
    if (dst.capacity < kW * kH) return SourceStatus::kError;
    const TimeNs stamp = first_ + k_ * kFramePeriod;
    if (!wait_release(pace_, stamp, timeout_ns)) return SourceStatus::kTimeout;
    jitter(&rng_, jitter_us_);
    for (std::uint32_t i = 0; i < kW * kH; ++i) dst.data[i] = static_cast<std::uint8_t>((i * 31u + k_ * 7u) & 0xFF);
    meta->t_ns = stamp;
    meta->width = kW;
    meta->height = kH;
    meta->stride = kW;
    meta->sequence = static_cast<std::uint64_t>(k_);
    ++k_;
    return SourceStatus::kOk;
  }
  SourceStats stats() const override { return {}; }
  const char* last_error() const override { return ""; }

 private:
  int n_, jitter_us_, k_ = 0;
  TimeNs first_;
  const Pace* pace_;
  std::mt19937 rng_;
};

struct Packet {
  TimeNs t_ns = 0;
  std::uint64_t fe_hash = 0;
};

/// Hash of an IMU sample stream as FakeEngine keeps it per half (stamp, sequence and a value).
inline std::uint64_t imu_hash(std::uint64_t h, const ImuSample& s) {
  return mix(mix(mix(h, static_cast<std::uint64_t>(s.t_ns)), s.sequence), bits(s.gyro_rad_s[0]));
}

// Hashes every call with its data; any change of order or content changes the final hashes.
class FakeEngine final : public Engine<Packet> {
 public:
  explicit FakeEngine(int fe_sleep_us = 0) : fe_sleep_us_(fe_sleep_us) {}
  void frontend_imu(const ImuSample& s) override {
    fe_ = mix(mix(fe_, static_cast<std::uint64_t>(s.t_ns)), bits(s.gyro_rad_s[0]));
    fe_imu_hash_ = imu_hash(fe_imu_hash_, s);
    ++fe_imu_n_;
  }
  void frontend_frame(const ImageMeta& meta, const std::uint8_t* px, Packet* out) override {
    std::uint64_t h = mix(fe_, static_cast<std::uint64_t>(meta.t_ns));
    for (std::uint32_t i = 0; i < meta.width * meta.height; i += 17) h = mix(h, px[i]);
    fe_ = h;
    out->t_ns = meta.t_ns;
    out->fe_hash = h;
    if (fe_sleep_us_ > 0) {
      const timespec ts{0, fe_sleep_us_ * 1000L};
      nanosleep(&ts, nullptr);
    }
  }
  void estimator_imu(const ImuSample& s) override {
    est_ = mix(mix(est_, static_cast<std::uint64_t>(s.t_ns)), bits(s.accel_m_s2[1]));
    last_imu_ = s.t_ns;
    est_imu_hash_ = imu_hash(est_imu_hash_, s);
    ++est_imu_n_;
  }
  void estimator_frame(const Packet& p) override {
    est_ = mix(mix(est_, static_cast<std::uint64_t>(p.t_ns)), p.fe_hash);
    frames_.push_back(p.t_ns);
    hashes_.push_back(est_);
  }
  bool predict(const ImuSample* newer, std::size_t n, PoseStamped* out) override {
    if (frames_.empty()) return false;
    out->t_ns = n > 0 ? newer[n - 1].t_ns : last_imu_;
    out->p_I_in_G = {static_cast<double>(est_ % 1000), static_cast<double>(n), 0.0};
    return true;
  }
  std::uint64_t fe_ = 1, est_ = 2;
  std::uint64_t fe_imu_hash_ = 3, est_imu_hash_ = 3;
  std::uint64_t fe_imu_n_ = 0, est_imu_n_ = 0;
  TimeNs last_imu_ = 0;
  std::vector<TimeNs> frames_;
  std::vector<std::uint64_t> hashes_;

 private:
  int fe_sleep_us_;
};

}  // namespace plv::platform::fakes
