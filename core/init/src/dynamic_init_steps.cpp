// The window's IMU integration through cached steps (docs/init.md, "Refinement"): the rotation increments
// Exp, J_l and Gamma2 of each step depend only on the readings and b_g, so the Jacobians' perturbations of
// R_G_I0, v0 and b_a (and the IMU noise's accelerometer offsets) reuse them. Bit for bit
// integrate_window_full (in a separate function and translation unit: with -march=native, GCC's FMA
// contraction makes a function's bits depend on its compiled body, so the full integration keeps its code).
#include <algorithm>

#include "dynamic_init_workspace.hpp"

namespace plv::init::detail {

bool prepare_window_steps(DynamicInitWorkspace& ws, const Vec3& b_g) {
  WindowSteps& st = ws.steps;
  if (st.valid && (st.b_g.array() == b_g.array()).all()) return true;
  st.valid = false;
  st.n = 0;
  // The walk of integrate_window_full, recording each step.
  const int nf = ws.nf, n = ws.nimu;
  if (nf < 1 || n < 2) return false;
  const TimeNs t0 = ws.t_ns[0];
  if (ws.imu[0].t_ns > t0 || ws.imu[n - 1].t_ns < ws.t_ns[nf - 1]) return false;
  int i = 0;
  while (i + 2 < n && ws.imu[i + 1].t_ns <= t0) ++i;
  ImuSample cur = interpolate(ws.imu[i], ws.imu[i + 1], t0);
  TimeNs t = t0;
  int k = 1;
  while (k < nf) {
    if (i + 1 >= n || st.n >= kMaxWindowSteps) return false;
    const TimeNs t_sample = ws.imu[i + 1].t_ns;
    const TimeNs t_frame = ws.t_ns[k];
    const TimeNs te = std::min(t_sample, t_frame);
    const ImuSample nxt = te == t_sample ? ws.imu[i + 1] : interpolate(ws.imu[i], ws.imu[i + 1], te);
    WindowStep& s = st.step[st.n++];
    s.t_end_ns = te;
    s.dt = ns_to_s(te - t);
    s.interval = k - 1;
    s.frame = te == t_frame ? k : -1;
    s.gyro_start = cur.gyro_rad_s;
    s.gyro_end = nxt.gyro_rad_s;
    s.accel_start = cur.accel_m_s2;
    s.accel_end = nxt.accel_m_s2;
    if (s.dt > 0.0) {
      const Vec3 w = 0.5 * (s.gyro_start + s.gyro_end) - b_g;
      s.inc = imu_increment(w, s.dt);
    } else {
      s.inc = ImuIncrement{};
    }
    t = te;
    cur = nxt;
    if (te == t_sample) ++i;
    if (te == t_frame) ++k;
  }
  st.b_g = b_g;
  st.valid = true;
  return true;
}

bool integrate_window(const DynamicInitWorkspace& ws, const ImuState& x_first, const Vec3& gravity_in_G, ImuState* out,
                      const ReadingOffset& offset) {
  const WindowSteps& st = ws.steps;
  if (!st.valid || !(st.b_g.array() == x_first.b_g.array()).all()) {
    return integrate_window_full(ws, x_first, gravity_in_G, out, offset);
  }
  const bool gyro_offset = !(offset.d_gyro.array() == 0.0).all();
  ImuState x = x_first;
  x.t_ns = ws.t_ns[0];
  out[0] = x;
  for (int j = 0; j < st.n; ++j) {
    const WindowStep& s = st.step[j];
    if (s.dt > 0.0) {
      // The same expressions as integrate_window_full's.
      Vec3 w = 0.5 * (s.gyro_start + s.gyro_end) - x.b_g;
      Vec3 a = 0.5 * (s.accel_start + s.accel_end) - x.b_a;
      const bool moved = s.interval == offset.interval;
      if (moved) {
        w += offset.d_gyro;
        a += offset.d_accel;
      }
      Mat3 R;
      Vec3 v, p;
      if (moved && gyro_offset) {
        apply_imu_increment(x, imu_increment(w, s.dt), a, gravity_in_G, s.dt, R, v, p);
      } else {
        apply_imu_increment(x, s.inc, a, gravity_in_G, s.dt, R, v, p);
      }
      x.R_G_I = R;
      x.v_I_in_G = v;
      x.p_I_in_G = p;
    }
    x.t_ns = s.t_end_ns;
    if (s.frame >= 0) out[s.frame] = x;
  }
  return true;
}

}  // namespace plv::init::detail
