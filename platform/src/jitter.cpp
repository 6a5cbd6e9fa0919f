#include "plv/platform/jitter.hpp"

#include <thread>

namespace plv::platform {

void measure_jitter(const JitterConfig& config, JitterResult& out) {
  out.wake_latency.reset();
  out.loop = LoopStats{};
  out.rt = RtReport{};
  std::thread worker([&] {
    out.rt = apply_rt_setup(config.rt);
    LoopConfig lc;
    lc.period_ns = config.interval_ns;
    FixedRateLoop loop(lc, system_time_source(), &out.wake_latency);
    const std::atomic<bool> stop{false};
    loop.run([](const Tick&) {}, stop, config.loops);
    out.loop = loop.stats();
  });
  worker.join();
}

}  // namespace plv::platform
