#include "plv/app/euroc_replay.hpp"

#include <algorithm>
#include <limits>

#include "plv/platform/clock.hpp"

namespace plv::replay {

using plv::drivers::euroc::EurocSequence;

std::size_t replay_frames(const EurocSequence& seq, int max_frames) {
  return max_frames > 0 ? std::min(seq.images.size(), static_cast<std::size_t>(max_frames)) : seq.images.size();
}

plv::TimeNs last_frame_stamp(const EurocSequence& seq, std::size_t frames) {
  if (frames == 0 || frames >= seq.images.size()) return std::numeric_limits<plv::TimeNs>::max();
  return seq.images[frames - 1].t_ns;
}

EurocReplay::EurocReplay(const EurocSequence& s, std::size_t frames, bool paced_, plv::TimeNs min_timeout_ns)
    : seq(s),
      paced(paced_),
      pacer(paced_),
      imu_src(s, &pacer, s.log.dropped_in(s.mav0_dir + "/imu0/data.csv")),
      cam_src(s, &pacer, s.log.dropped_in(s.mav0_dir + "/cam0/data.csv")),
      camera(cam_src, frames, min_timeout_ns),
      imu(imu_src, min_timeout_ns, last_frame_stamp(s, frames)) {
  camera.set_wait_counter(cam_src.pacing_wait_ns());
}

plv::TimeNs EurocReplay::anchor_pacer() {
  if (!paced || seq.imu.empty() || seq.images.empty()) return 0;
  const plv::TimeNs t_first = std::min(seq.imu.front().t_ns, seq.images.front().t_ns);
  const plv::TimeNs before = plv::platform::now_ns();
  pacer.wait_until_due(t_first, 0);
  const plv::TimeNs after = plv::platform::now_ns();
  return before + (after - before) / 2 - t_first;
}

}  // namespace plv::replay
