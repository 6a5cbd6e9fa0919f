#pragma once
// Feeding simulated windows to the dynamic initializer and expressing the truth in its gauge.
#include <memory>

#include "dynamic_window_sim.hpp"
#include "plv/init/dynamic_init.hpp"

namespace plv::test {

/// Feed frame k of w after the IMU samples up to 10 ms past it; j is the next sample (the caller's, kept
/// across frames).
inline void feed_frame(init::DynamicInitializer& di, const SimWindow& w, std::size_t k, std::size_t& j) {
  while (j < w.imu.size() && w.imu[j].t_ns <= w.frame_t[k] + 10'000'000) di.add_imu(w.imu[j++]);
  di.add_frame(w.frame_t[k], w.obs[k].data(), static_cast<int>(w.obs[k].size()));
}

/// Feed every IMU sample and frame up to (and including) time t_end.
inline void feed(init::DynamicInitializer& di, const SimWindow& w, TimeNs t_end) {
  std::size_t j = 0;
  for (std::size_t k = 0; k < w.frame_t.size() && w.frame_t[k] <= t_end; ++k) feed_frame(di, w, k, j);
}

/// The true state at frame k in the estimate's gauge: G rotated about z so that the first frame's heading
/// (of body axis `axis`, frame k0) is yaw_offset, origin at frame k's position. A frame index outside the
/// simulation (frame_index's miss) throws std::out_of_range, which fails the test.
inline ImuState truth_in_gauge(const SimWindow& w, std::size_t k0, std::size_t k, int axis, double yaw_offset,
                               Vec3* p_first = nullptr) {
  const sim::TrajectoryState& first = w.truth.at(k0);
  const sim::TrajectoryState& s = w.truth.at(k);
  const Vec3 c = first.R_G_I.col(axis);
  const Mat3 Rz = so3::Exp(Vec3(0.0, 0.0, yaw_offset - std::atan2(c.y(), c.x())));
  ImuState x;
  x.t_ns = w.frame_t.at(k);
  x.R_G_I = Rz * s.R_G_I;
  x.v_I_in_G = Rz * s.v_I_in_G;
  x.p_I_in_G = Vec3::Zero();
  x.b_g = w.bias.at(k).b_g;
  x.b_a = w.bias.at(k).b_a;
  if (p_first != nullptr) *p_first = Rz * (first.p_I_in_G - s.p_I_in_G);
  return x;
}

/// Index of the frame with time t (frame_t.size() if there is none).
inline std::size_t frame_index(const SimWindow& w, TimeNs t) {
  for (std::size_t k = 0; k < w.frame_t.size(); ++k) {
    if (w.frame_t[k] == t) return k;
  }
  return w.frame_t.size();
}

}  // namespace plv::test
