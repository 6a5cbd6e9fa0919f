// platform_check: measures this machine's timer wake-up jitter the way cyclictest does (absolute
// clock_nanosleep on CLOCK_MONOTONIC, wake-up minus deadline), first with normal scheduling, then with
// the real-time setup (SCHED_FIFO, affinity, mlockall, prefaulting; each step reported, refusals
// included), and times the platform primitives (ring hand-over, histogram record, clock read).
//
//   platform_check [--loops N] [--interval-us U] [--prio P] [--cpu C] [--no-mlock] [--skip-normal]
//                                                                              (--help: every option)
//
// Worst-case figures on a shared VM are upper bounds dominated by the hypervisor; read the percentiles.
#include <sched.h>

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <thread>

#include "plv/cli/cli.hpp"
#include "plv/platform/clock.hpp"
#include "plv/platform/histogram.hpp"
#include "plv/platform/jitter.hpp"
#include "plv/platform/rt_setup.hpp"
#include "plv/platform/spsc_ring.hpp"

namespace {
using namespace plv::platform;
using plv::kNsPerUs;
using plv::TimeNs;

struct Options {
  unsigned long long loops = 10'000;
  long interval_us = 1000;
  int prio = 80;
  int cpu = -1;
  bool mlock = true;
  bool normal = true;
};

/// std::nullopt: parsed into o. Otherwise the exit status (0 after --help, 2 on a bad command line).
std::optional<int> parse(int argc, char** argv, Options& o) {
  CLI::App app{
      "Measures this machine's timer wake-up jitter the way cyclictest does (absolute clock_nanosleep on "
      "CLOCK_MONOTONIC, wake-up minus deadline), first with normal scheduling, then with the real-time setup "
      "(SCHED_FIFO, affinity, mlockall, prefaulting; each step reported, refusals included), and times the "
      "platform primitives (ring hand-over, histogram record, clock read). docs/platform.md.",
      "platform_check"};
  plv::cli::setup(app);
  app.add_option("--loops", o.loops, "timer wake-ups per run")
      ->transform(plv::cli::unsigned_integer(1, std::numeric_limits<std::uint64_t>::max()))
      ->type_name("N");
  // Up to 10 s per wake-up: 10 000 s of wall time at the default loop count already.
  app.add_option("--interval-us", o.interval_us, "period of the wake-ups [us]")
      ->transform(plv::cli::integer(1, 10'000'000))
      ->type_name("U");
  app.add_option("--prio", o.prio, "SCHED_FIFO priority of the real-time run (Linux: 1..99); 0: no real-time run")
      ->transform(plv::cli::integer(0, 99))
      ->type_name("P");
  app.add_option("--cpu", o.cpu, "pin the real-time run to this CPU; -1: not pinned")
      ->transform(plv::cli::integer(-1, CPU_SETSIZE - 1))
      ->type_name("C");
  app.add_flag(
      "--no-mlock", [&o](std::int64_t) { o.mlock = false; }, "no mlockall in the real-time run");
  app.add_flag(
      "--skip-normal", [&o](std::int64_t) { o.normal = false; }, "no run with normal scheduling");
  if (const auto rc = plv::cli::parse(app, argc, argv)) return rc;
  // The run's deadlines are int64 nanoseconds: loops * interval must fit (2^63 ns is 292 years).
  const auto max_ns = static_cast<unsigned long long>(std::numeric_limits<TimeNs>::max());
  if (o.loops > max_ns / (static_cast<unsigned long long>(o.interval_us) * kNsPerUs)) {
    std::fprintf(stderr, "platform_check: --loops %llu of --interval-us %ld: longer than 292 years\n", o.loops,
                 o.interval_us);
    return 2;
  }
  return std::nullopt;
}

void print_loop(const char* name, const JitterResult& r) {
  std::printf("  %s: %llu wake-ups, %llu later than the following deadline (%llu deadlines skipped)\n", name,
              static_cast<unsigned long long>(r.loop.ticks), static_cast<unsigned long long>(r.loop.overruns),
              static_cast<unsigned long long>(r.loop.missed_deadlines));
}

// One-way hand-over latency through the ring: the producer stamps Clock::now() into the element, a
// spinning consumer subtracts it from its own now() on arrival. The producer sends the next element only
// after the previous one arrived (so no queueing is measured), 2 us later. Both threads spin, so on a
// loaded 2-core VM the figure includes the times one of them was descheduled.
void ring_handover(LatencyHistogram& h, int n) {
  static SpscRing<TimeNs, 1024> ring;
  std::atomic<bool> ready{false};
  std::thread consumer([&] {
    ready.store(true, std::memory_order_release);
    for (int got = 0; got < n;) {
      TimeNs t;
      if (ring.try_pop(t)) {
        h.record(Clock::now() - t);
        ++got;
      } else {
        cpu_relax();
      }
    }
  });
  while (!ready.load(std::memory_order_acquire)) std::this_thread::yield();
  for (int i = 0; i < n; ++i) {
    while (!ring.try_push(Clock::now())) cpu_relax();
    while (ring.size_approx() != 0) cpu_relax();
    const TimeNs until = Clock::now() + 2'000;
    while (Clock::now() < until) cpu_relax();
  }
  consumer.join();
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const auto rc = parse(argc, argv, o)) return *rc;
  const TimeNs interval = static_cast<TimeNs>(o.interval_us) * kNsPerUs;
  std::printf(
      "platform_check: %llu timer wake-ups every %ld us per run (clock_nanosleep CLOCK_MONOTONIC "
      "TIMER_ABSTIME)\n\n",
      o.loops, o.interval_us);

  auto normal = std::make_unique<JitterResult>();
  auto rt = std::make_unique<JitterResult>();
  if (o.normal) {
    JitterConfig c;
    c.interval_ns = interval;
    c.loops = o.loops;
    measure_jitter(c, *normal);
  }
  if (o.prio > 0) {
    JitterConfig c;
    c.interval_ns = interval;
    c.loops = o.loops;
    c.rt.fifo_priority = o.prio;
    c.rt.cpu = o.cpu;
    c.rt.lock_memory = o.mlock;
    c.rt.prefault_heap_bytes = 8u << 20;
    c.rt.prefault_stack_bytes = 512u << 10;
    measure_jitter(c, *rt);
    std::printf("real-time setup of the measuring thread:\n");
    rt->rt.print(stdout);
    std::printf("%s\n\n", rt->rt.all_applied() ? "all requested steps applied"
                                               : "some steps were refused or failed: figures are for what was "
                                                 "granted (see above)");
  }

  // Primitive costs, measured on this thread (normal scheduling unless mlockall above is process-wide).
  auto clk = std::make_unique<LatencyHistogram>();
  auto hand = std::make_unique<LatencyHistogram>();
  {
    constexpr int kN = 2'000'000;
    auto sink = std::make_unique<LatencyHistogram>();
    const TimeNs t0 = Clock::now();
    for (int i = 0; i < kN; ++i) sink->record((std::int64_t{i} * 7919) & 0xFFFFF);
    const TimeNs t1 = Clock::now();
    for (int i = 0; i < kN; ++i) {
      const TimeNs a = Clock::now();
      const TimeNs b = Clock::now();
      clk->record(b - a);
    }
    const TimeNs t2 = Clock::now();
    std::printf("histogram record: %.1f ns per value (mean of %d)\n", static_cast<double>(t1 - t0) / kN, kN);
    std::printf("Clock::now(): %.1f ns per call, histogram record included (mean of %d pairs)\n\n",
                static_cast<double>(t2 - t1) / (2.0 * kN), kN);
  }
  ring_handover(*hand, 20'000);

  print_latency_header(stdout, 44);
  char name[96];
  if (o.normal) {
    std::snprintf(name, sizeof name, "timer wake-up, SCHED_OTHER, %ld us", o.interval_us);
    print_latency_row(stdout, name, normal->wake_latency.summary(), 44);
  }
  if (o.prio > 0) {
    std::snprintf(name, sizeof name, "timer wake-up, %s %d, %ld us",
                  rt->rt.priority.status == StepStatus::kApplied ? "SCHED_FIFO" : "(FIFO refused)", o.prio,
                  o.interval_us);
    print_latency_row(stdout, name, rt->wake_latency.summary(), 44);
  }
  print_latency_row(stdout, "SPSC ring one-way hand-over (spinning)", hand->summary(), 44);
  print_latency_row(stdout, "back-to-back Clock::now() pair", clk->summary(), 44);
  std::printf("\n");
  if (o.normal) print_loop("SCHED_OTHER", *normal);
  if (o.prio > 0) print_loop("real-time", *rt);
  std::printf("\nhistogram resolution: quantiles within %.2f %% of the exact value (p50/p99/p99.9 nearest rank)\n",
              100.0 * LatencyHistogram::kMaxRelativeError);
  return 0;
}
