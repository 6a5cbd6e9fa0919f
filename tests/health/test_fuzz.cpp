// Fuzz-style: random, truncated and garbage streams, calibrations, images and health inputs. No crash, no
// UB (run under the host-debug preset's sanitizers), every finding well formed.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "plv/health/calibration_checks.hpp"
#include "plv/health/health_monitor.hpp"
#include "plv/health/image_monitor.hpp"
#include "plv/health/report.hpp"
#include "plv/health/stream_checks.hpp"
#include "plv/health/time_math.hpp"
#include "synthetic_streams.hpp"

namespace plv::health {
namespace {

double garbage(std::mt19937& rng) {
  static const double special[] = {0.0,
                                   -0.0,
                                   1e-300,
                                   -1e300,
                                   std::numeric_limits<double>::infinity(),
                                   -std::numeric_limits<double>::infinity(),
                                   std::numeric_limits<double>::quiet_NaN(),
                                   std::numeric_limits<double>::denorm_min(),
                                   9.81,
                                   1.0};
  std::uniform_int_distribution<int> pick(0, 12);
  const int k = pick(rng);
  if (k < 10) return special[k];
  std::normal_distribution<double> n(0.0, k == 10 ? 1.0 : 1e6);
  return n(rng);
}

TimeNs garbage_time(std::mt19937& rng, TimeNs prev) {
  std::uniform_int_distribution<int> pick(0, 9);
  switch (pick(rng)) {
    case 0: return std::numeric_limits<TimeNs>::min();
    case 1: return std::numeric_limits<TimeNs>::max();
    case 2: return prev;
    case 3: return prev == std::numeric_limits<TimeNs>::min() ? 0 : -prev;
    case 4: return 0;
    default: {
      std::uniform_int_distribution<TimeNs> step(-1'000'000, 20'000'000);
      return sat_add(prev, step(rng));
    }
  }
}

void expect_well_formed(const Registry& reg) {
  for (const Finding& f : reg) {
    EXPECT_LT(static_cast<int>(f.code), static_cast<int>(Code::kCount));
    EXPECT_GE(f.count, 1u);
    EXPECT_LT(std::strlen(f.message), static_cast<std::size_t>(Finding::kMessageSize));
  }
  (void)format_console(reg);
  (void)records(reg);
}

TEST(Fuzz, RandomStreams) {
  std::mt19937 rng(2024);
  for (int round = 0; round < 300; ++round) {
    std::uniform_int_distribution<int> len(0, 3000);
    std::vector<ImuSample> imu(static_cast<std::size_t>(len(rng)));
    TimeNs t = 0;
    for (auto& s : imu) {
      t = garbage_time(rng, t);
      s.t_ns = t;
      s.gyro_rad_s = Vec3(garbage(rng), garbage(rng), garbage(rng));
      s.accel_m_s2 = Vec3(garbage(rng), garbage(rng), garbage(rng));
    }
    std::vector<TimeNs> frames(static_cast<std::size_t>(len(rng) / 10));
    t = 0;
    for (auto& f : frames) f = t = garbage_time(rng, t);
    StreamCheckConfig cfg;
    cfg.imu = imu_check_config(garbage(rng));
    cfg.camera = camera_stamp_config(garbage(rng));
    StreamInput in{imu.data(), imu.size(), frames.data(), frames.size(), "imu", "cam"};
    auto reg = std::make_unique<Registry>();
    check_streams(in, cfg, *reg);
    expect_well_formed(*reg);
  }
}

TEST(Fuzz, TruncatedAndPerturbedRealisticStreams) {
  std::mt19937 rng(99);
  const test::SyntheticSpec spec;
  const auto imu_full = test::synthetic_imu(spec);
  const auto frames_full = test::synthetic_frames(spec);
  for (int round = 0; round < 100; ++round) {
    std::uniform_int_distribution<std::size_t> cut(0, imu_full.size());
    std::vector<ImuSample> imu(imu_full.begin(), imu_full.begin() + static_cast<std::ptrdiff_t>(cut(rng)));
    std::uniform_int_distribution<std::size_t> fcut(0, frames_full.size());
    std::vector<TimeNs> frames(frames_full.begin() + static_cast<std::ptrdiff_t>(fcut(rng) / 2), frames_full.end());
    std::uniform_int_distribution<std::size_t> at(0, imu.empty() ? 0 : imu.size() - 1);
    for (int k = 0; k < 5 && !imu.empty(); ++k) {
      ImuSample& s = imu[at(rng)];
      s.accel_m_s2(k % 3) = garbage(rng);
      s.t_ns = garbage_time(rng, s.t_ns);
    }
    StreamCheckConfig cfg;
    cfg.imu = imu_check_config(200.0);
    cfg.camera = camera_stamp_config(20.0);
    StreamInput in{imu.data(), imu.size(), frames.data(), frames.size(), "imu", "cam"};
    auto reg = std::make_unique<Registry>();
    check_streams(in, cfg, *reg);
    expect_well_formed(*reg);
  }
}

TEST(Fuzz, RandomCalibrations) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> size(-10, 5000);
  for (int round = 0; round < 3000; ++round) {
    CalibrationInput c;
    c.width = size(rng);
    c.height = size(rng);
    c.fx = garbage(rng) * 500.0;
    c.fy = garbage(rng) * 500.0;
    c.cx = garbage(rng) * 300.0;
    c.cy = garbage(rng) * 300.0;
    c.distortion = static_cast<DistortionModel>(round % 3);
    for (double& k : c.coeffs) k = garbage(rng) * 0.1;
    for (int i = 0; i < 9; ++i) c.R_I_C(i / 3, i % 3) = round % 2 ? garbage(rng) : (i % 4 == 0 ? 1.0 : 0.0);
    c.p_C_in_I = Vec3(garbage(rng), garbage(rng), garbage(rng)) * 0.01;
    c.has_imu_T_BS = round % 5 == 0;
    for (int i = 0; i < 16; ++i) c.imu_T_BS(i / 4, i % 4) = garbage(rng);
    auto reg = std::make_unique<Registry>();
    check_calibration(c, CalibrationCheckConfig{}, *reg);
    expect_well_formed(*reg);
  }
}

TEST(Fuzz, RandomImages) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> dim(-3, 300);
  std::uniform_int_distribution<int> bpp(-1, 5);
  std::uniform_int_distribution<int> byte(0, 255);
  auto reg = std::make_unique<Registry>();
  ImageCheckConfig cfg;
  cfg.expected_width = 200;
  cfg.expected_height = 100;
  ImageMonitor m(cfg, reg.get(), "cam");
  for (int round = 0; round < 500; ++round) {
    ImageView v;
    v.width = dim(rng);
    v.height = dim(rng);
    v.bytes_per_pixel = bpp(rng);
    v.stride_bytes = static_cast<std::ptrdiff_t>(std::max(0, v.width)) * std::max(0, v.bytes_per_pixel) + dim(rng) % 8;
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, v.stride_bytes)) *
                                  static_cast<std::size_t>(std::max(0, v.height)));
    for (auto& b : buf) b = static_cast<std::uint8_t>(byte(rng) % (round % 3 == 0 ? 2 : 256));
    v.data = buf.empty() || round % 17 == 0 ? nullptr : buf.data();
    m.feed(v, round, round);
  }
  expect_well_formed(*reg);
}

TEST(Fuzz, RandomHealthInputs) {
  std::mt19937 rng(3);
  auto reg = std::make_unique<Registry>();
  HealthMonitor m(HealthConfig{}, reg.get());
  std::uniform_int_distribution<int> count(-5, 500);
  TimeNs t = 0;
  for (int round = 0; round < 5000; ++round) {
    FrameHealthInput in;
    t = garbage_time(rng, t);
    in.t_ns = t;
    in.vision_update = round % 3 == 0;
    in.zupt_update = round % 7 == 0;
    in.tracks_tested = count(rng);
    in.tracks_rejected = count(rng);
    in.nis_accepted = garbage(rng);
    in.dof_accepted = count(rng) * 1000;
    in.v_I_in_G = Vec3(garbage(rng), garbage(rng), garbage(rng));
    in.has_accel = round % 2 == 0;
    in.a_I_in_G = Vec3(garbage(rng), garbage(rng), garbage(rng));
    for (int i = 0; i < 15; ++i) in.imu_cov_diag(i) = garbage(rng);
    in.imu_cov_min_eig = garbage(rng);
    in.imu_only = round % 11 == 0;
    const HealthStatus st = m.update(in);
    EXPECT_LE(static_cast<int>(st.state), 2);
    if (round % 1000 == 999) m.reset();
  }
  expect_well_formed(*reg);
  EXPECT_GE(m.summary().degraded_s, 0.0);
  EXPECT_GE(m.summary().lost_s, 0.0);
}

}  // namespace
}  // namespace plv::health
