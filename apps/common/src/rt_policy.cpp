#include "plv/app/rt_policy.hpp"

namespace plv::app {

void apply_process_rt_setup(std::FILE* out) {
  plv::platform::RtConfig pc;
  pc.lock_memory = true;
  pc.prefault_heap_bytes = kPrefaultHeapBytes;
  std::fprintf(out, "real-time setup (process):\n");
  plv::platform::apply_rt_setup(pc).print(out);
}

void apply_thread_policy(bool rt, bool pin, plv::platform::PipelineConfig* cfg, plv::platform::RtConfig* jitter) {
  if (rt) {
    cfg->imu_thread.fifo_priority = 80;
    cfg->estimator_thread.fifo_priority = 75;
    cfg->camera_thread.fifo_priority = 70;
    cfg->frontend_thread.fifo_priority = 60;
    jitter->fifo_priority = 75;
  }
  if (pin) {
    cfg->imu_thread.cpu = cfg->estimator_thread.cpu = 1;
    cfg->camera_thread.cpu = cfg->frontend_thread.cpu = 0;
    jitter->cpu = 1;
  }
}

}  // namespace plv::app
