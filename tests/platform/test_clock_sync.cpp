// Clock synchronisation against simulated device clocks with a known true mapping: 100 ppm skew,
// exponential delay jitter, delay spikes, bogus early stamps, a wrapping 32-bit microsecond counter
// and a device clock reset. Error bounds are checked on every sample after convergence.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>

#include "plv/platform/clock_sync.hpp"

namespace {
using plv::kNsPerMs;
using plv::kNsPerS;
using plv::kNsPerUs;
using plv::TimeNs;
using plv::platform::ClockSync;
using plv::platform::ClockSyncConfig;
using plv::platform::CounterUnwrapper;

TEST(CounterUnwrapper, ForwardAcrossWraps) {
  CounterUnwrapper u(16);
  std::int64_t expected = 65000;
  EXPECT_EQ(u.unwrap(65000), expected);
  for (int i = 0; i < 1000; ++i) {
    expected += 250;
    EXPECT_EQ(u.unwrap(static_cast<std::uint64_t>(expected) & 0xFFFFU), expected);
  }
  EXPECT_EQ(u.backward_steps(), 0U);
}

TEST(CounterUnwrapper, BackwardStepIsCountedNotWrapped) {
  CounterUnwrapper u(16);
  u.unwrap(1000);
  EXPECT_EQ(u.unwrap(900), 900);  // a small step back, not a wrap of +65436
  EXPECT_EQ(u.backward_steps(), 1U);
  EXPECT_EQ(u.unwrap(0x1'0000 + 5), 5 + 0);  // only the low 16 bits count: 5 is a step back from 900
}

TEST(CounterUnwrapper, HintResolvesGapsLongerThanOneWrap) {
  CounterUnwrapper u(12);  // modulus 4096
  EXPECT_EQ(u.unwrap(100), 100);
  const std::int64_t truth = 100 + 3 * 4096 + 700;  // three whole wraps plus 700 ticks later
  EXPECT_EQ(u.unwrap(static_cast<std::uint64_t>(truth) & 0xFFFU, 3 * 4096 + 650), truth);
  EXPECT_EQ(u.backward_steps(), 0U);
  // Without the hint the same gap would be taken as 700 ticks.
  CounterUnwrapper v(12);
  v.unwrap(100);
  EXPECT_EQ(v.unwrap(static_cast<std::uint64_t>(truth) & 0xFFFU), 800);
}

// A device whose clock runs (1 + skew) times as fast as the host's, stamping samples at `rate_hz`
// in a wrapping 32-bit microsecond counter; arrivals carry min_delay + Exp(jitter) and some spikes.
struct SimDevice {
  double skew = 100e-6;
  double rate_hz = 200.0;
  TimeNs host_start = 5 * kNsPerS;
  std::uint64_t counter_start = (std::uint64_t{1} << 32) - 7'000'000;  // wraps 7 s in
  TimeNs min_delay = 300 * kNsPerUs;
  double jitter_mean_ns = 50'000.0;
  double spike_prob = 0.05;  // 1..20 ms extra
  double early_prob = 0.0;   // bogus stamp 5 ms before the event
  std::mt19937_64 rng{12345};

  // Host time of the event with unwrapped device time d_us (counter start = 0 device offset).
  TimeNs true_host(std::int64_t d_us) const {
    const double dev_ns = static_cast<double>(d_us - static_cast<std::int64_t>(counter_start)) * 1e3;
    return host_start + static_cast<TimeNs>(std::llround(dev_ns / (1.0 + skew)));
  }
  TimeNs arrival(TimeNs event_host) {
    std::exponential_distribution<double> jit(1.0 / jitter_mean_ns);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    double delay = static_cast<double>(min_delay) + jit(rng);
    if (u01(rng) < spike_prob) delay += 1e6 + 19e6 * u01(rng);
    if (u01(rng) < early_prob) delay = -5e6;
    return event_host + static_cast<TimeNs>(delay);
  }
};

struct RunResult {
  double max_err_ns = 0.0;  // over samples after the convergence time
  double skew_err = 0.0;    // |fitted - true| at the end, host-per-device convention
};

// Feeds n_seconds of samples; returns the largest |to_host - truth| after `converge_s`.
RunResult run(SimDevice& dev, ClockSync& sync, double n_seconds, double converge_s) {
  CounterUnwrapper unwrap(32);
  RunResult r;
  const auto n = static_cast<int>(n_seconds * dev.rate_hz);
  const double period_us = 1e6 / dev.rate_hz;
  for (int i = 0; i < n; ++i) {
    const auto d_us = static_cast<std::int64_t>(dev.counter_start) + static_cast<std::int64_t>(i * period_us);
    const auto raw = static_cast<std::uint64_t>(d_us) & 0xFFFF'FFFFULL;
    const std::int64_t d_unwrapped_us = unwrap.unwrap(raw);
    const TimeNs event = dev.true_host(d_us);
    sync.add(d_unwrapped_us * kNsPerUs, dev.arrival(event));
    if (i >= static_cast<int>(converge_s * dev.rate_hz)) {
      const double err = static_cast<double>(sync.to_host(d_unwrapped_us * kNsPerUs) - event);
      r.max_err_ns = std::max(r.max_err_ns, std::fabs(err));
    }
  }
  // Host per device time is 1/(1+skew) - 1 ~ -skew.
  r.skew_err = std::fabs(sync.skew() - (1.0 / (1.0 + dev.skew) - 1.0));
  EXPECT_EQ(unwrap.backward_steps(), 0U);
  std::printf("  max |to_host - truth| after %.0f s: %.1f us; |skew error| %.2f ppm\n", converge_s, r.max_err_ns / 1e3,
              r.skew_err * 1e6);
  return r;
}

ClockSyncConfig config_for(const SimDevice& dev) {
  ClockSyncConfig c;
  c.known_min_delay_ns = dev.min_delay;
  return c;
}

TEST(ClockSync, HundredPpmFastDeviceWithJitterAndSpikes) {
  SimDevice dev;
  ClockSync sync(config_for(dev));
  const RunResult r = run(dev, sync, 30.0, 5.0);
  EXPECT_TRUE(sync.skew_estimated());
  EXPECT_LT(r.max_err_ns, 5000.0) << "mapping error after 5 s";
  EXPECT_LT(r.skew_err, 0.5e-6) << "skew " << sync.skew();
  EXPECT_EQ(sync.stats().outliers, 0U);
  EXPECT_EQ(sync.stats().non_monotonic, 0U);
}

TEST(ClockSync, HundredPpmSlowDevice) {
  SimDevice dev;
  dev.skew = -100e-6;
  dev.rng.seed(777);
  ClockSync sync(config_for(dev));
  const RunResult r = run(dev, sync, 30.0, 5.0);
  EXPECT_LT(r.max_err_ns, 5000.0);
  EXPECT_LT(r.skew_err, 0.5e-6) << "skew " << sync.skew();
}

TEST(ClockSync, NaiveArrivalStampsAreFarWorse) {
  // The bound above must mean something: stamping with the arrival time alone is off by the jitter
  // and spikes (here > 1 ms at the worst sample), and the raw device clock drifts 100 us per second.
  SimDevice dev;
  double worst = 0.0;
  for (int i = 0; i < 6000; ++i) {
    const TimeNs event = dev.host_start + i * 5 * kNsPerMs;
    worst = std::max(worst, static_cast<double>(dev.arrival(event) - dev.min_delay - event));
  }
  EXPECT_GT(worst, 1e6);
}

TEST(ClockSync, BogusEarlyStampsAreRejectedAndCounted) {
  SimDevice dev;
  dev.early_prob = 0.01;
  dev.rng.seed(99);
  ClockSync sync(config_for(dev));
  const RunResult r = run(dev, sync, 30.0, 5.0);
  EXPECT_GT(sync.stats().outliers, 20U);
  EXPECT_EQ(sync.stats().resets, 0U);
  EXPECT_LT(r.max_err_ns, 5000.0);
}

TEST(ClockSync, HeavyJitterStillBounded) {
  // Mean jitter 500 us, 20 % spikes: the error grows with the lower tail of the delay, not its mean.
  SimDevice dev;
  dev.jitter_mean_ns = 500'000.0;
  dev.spike_prob = 0.2;
  dev.rng.seed(4242);
  ClockSync sync(config_for(dev));
  const RunResult r = run(dev, sync, 30.0, 10.0);
  EXPECT_LT(r.max_err_ns, 20000.0);
  EXPECT_LT(r.skew_err, 2e-6);
}

TEST(ClockSync, DeviceClockStepRestartsTheEstimate) {
  ClockSyncConfig c;
  c.bucket_ns = 0;
  c.min_span_ns = kNsPerS;
  ClockSync sync(c);
  // 10 s of clean points with offset +1 s, then the device clock resets to 0 (steps back).
  TimeNs t = 0;
  for (; t < 10 * kNsPerS; t += 10 * kNsPerMs) ASSERT_TRUE(sync.add(t + kNsPerS, t + 2 * kNsPerS));
  EXPECT_EQ(sync.to_host(5 * kNsPerS), 6 * kNsPerS);
  int rejected = 0;
  TimeNs d = 0;
  for (int i = 0; i < 100; ++i, t += 10 * kNsPerMs, d += 10 * kNsPerMs) {
    if (!sync.add(d, t + 2 * kNsPerS)) ++rejected;
  }
  EXPECT_EQ(rejected, static_cast<int>(c.reset_after_outliers) - 1);
  EXPECT_EQ(sync.stats().resets, 1U);
  // New mapping: host = d + 12 s (the device restarted at host time 12 s).
  EXPECT_EQ(sync.to_host(d), d + 12 * kNsPerS);
}

TEST(ClockSync, OverflowingInputIsRejected) {
  ClockSync sync;
  EXPECT_FALSE(sync.add(std::numeric_limits<TimeNs>::min(), std::numeric_limits<TimeNs>::max()));
  EXPECT_FALSE(sync.has_offset());
  EXPECT_EQ(sync.stats().outliers, 1U);
}

TEST(ClockSync, ImplausibleSkewIsRejected) {
  ClockSyncConfig c;
  c.bucket_ns = 0;
  c.min_span_ns = kNsPerS;
  c.outlier_below_ns = 1000 * kNsPerMs;
  ClockSync sync(c);
  // 1 % skew (10000 ppm): far outside max_abs_skew, so the fit keeps an offset-only line.
  for (TimeNs d = 0; d < 3 * kNsPerS; d += 10 * kNsPerMs) sync.add(d, d + d / 100);
  EXPECT_GT(sync.stats().skew_rejected, 0U);
  EXPECT_FALSE(sync.skew_estimated());
  EXPECT_EQ(sync.skew(), 0.0);
}

}  // namespace

namespace {
TEST(ClockSync, ADelayedFirstPointDoesNotRejectTheNext) {
  // The first arrival came 5 ms late; the next ones are on time. A line resting on one point is not
  // a reference to reject others against.
  plv::platform::ClockSync sync;
  EXPECT_TRUE(sync.add(0, 5 * plv::kNsPerMs));
  for (plv::TimeNs d = plv::kNsPerMs; d < 40 * plv::kNsPerMs; d += plv::kNsPerMs) {
    EXPECT_TRUE(sync.add(d, d));
  }
  EXPECT_EQ(sync.stats().outliers, 0U);
  EXPECT_EQ(sync.to_host(100 * plv::kNsPerMs), 100 * plv::kNsPerMs);
}
}  // namespace

namespace {
TEST(ClockSync, ARunOfEarlyArrivalsLowersTheLineInsteadOfBeingDropped) {
  // The first 40 points arrive 10 ms late (start-up load), then on time: after confirm_below_after
  // points the lower floor is taken, without a reset, and the mapping follows it.
  plv::platform::ClockSyncConfig c;
  c.bucket_ns = 0;
  plv::platform::ClockSync sync(c);
  const plv::TimeNs ms = plv::kNsPerMs;
  plv::TimeNs d = 0;
  for (int i = 0; i < 40; ++i, d += 5 * ms) ASSERT_TRUE(sync.add(d, d + 10 * ms));
  int rejected = 0;
  for (int i = 0; i < 40; ++i, d += 5 * ms) {
    if (!sync.add(d, d)) {
      ++rejected;
      EXPECT_EQ(sync.last_rejection(), plv::platform::ClockSync::Rejection::kOutlier);
    }
  }
  EXPECT_EQ(rejected, static_cast<int>(c.confirm_below_after) - 1);
  EXPECT_EQ(sync.stats().floor_shifts, 1U);
  EXPECT_EQ(sync.stats().resets, 0U);
  EXPECT_EQ(sync.to_host(d), d);
}
}  // namespace
