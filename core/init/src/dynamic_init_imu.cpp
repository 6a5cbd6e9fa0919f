// The dynamic initializer's IMU steps: window integration, gyro rotations, the excitation test and the
// yaw gauge (docs/init.md, "IMU over the window" and "Excitation").
#include <algorithm>
#include <cmath>
#include <limits>

#include "dynamic_init_workspace.hpp"
#include "plv/estimator/chi2.hpp"
#include "plv/estimator/imu_propagator.hpp"
#include "plv/estimator/so3.hpp"

namespace plv::init::detail {

ImuSample interpolate(const ImuSample& a, const ImuSample& b, TimeNs t) {
  if (b.t_ns <= a.t_ns) return a;
  const double u = static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  ImuSample s;
  s.t_ns = t;
  s.gyro_rad_s = (1.0 - u) * a.gyro_rad_s + u * b.gyro_rad_s;
  s.accel_m_s2 = (1.0 - u) * a.accel_m_s2 + u * b.accel_m_s2;
  return s;
}

bool integrate_window_full(const DynamicInitWorkspace& ws, const ImuState& x_first, const Vec3& gravity_in_G,
                           ImuState* out, const ReadingOffset& offset) {
  const int nf = ws.nf, n = ws.nimu;
  if (nf < 1 || n < 2) return false;
  const TimeNs t0 = ws.t_ns[0];
  if (ws.imu[0].t_ns > t0 || ws.imu[n - 1].t_ns < ws.t_ns[nf - 1]) return false;
  int i = 0;
  while (i + 2 < n && ws.imu[i + 1].t_ns <= t0) ++i;
  ImuSample cur = interpolate(ws.imu[i], ws.imu[i + 1], t0);
  ImuState x = x_first;
  x.t_ns = t0;
  out[0] = x;
  int k = 1;
  while (k < nf) {
    if (i + 1 >= n) return false;
    const TimeNs t_sample = ws.imu[i + 1].t_ns;
    const TimeNs t_frame = ws.t_ns[k];
    const TimeNs te = std::min(t_sample, t_frame);
    const ImuSample nxt = te == t_sample ? ws.imu[i + 1] : interpolate(ws.imu[i], ws.imu[i + 1], te);
    const double dt = ns_to_s(te - x.t_ns);
    if (dt > 0.0) {
      Vec3 w = 0.5 * (cur.gyro_rad_s + nxt.gyro_rad_s) - x.b_g;
      Vec3 a = 0.5 * (cur.accel_m_s2 + nxt.accel_m_s2) - x.b_a;
      if (k - 1 == offset.interval) {
        w += offset.d_gyro;
        a += offset.d_accel;
      }
      Mat3 R;
      Vec3 v, p;
      integrate_mean(x, w, a, gravity_in_G, dt, R, v, p);
      x.R_G_I = R;
      x.v_I_in_G = v;
      x.p_I_in_G = p;
    }
    x.t_ns = te;
    cur = nxt;
    if (te == t_sample) ++i;
    if (te == t_frame) out[k++] = x;
  }
  return true;
}

bool gyro_rotations(const DynamicInitWorkspace& ws, const Vec3& b_g, Mat3* R_out) {
  // Rotation only: the same integration with zero specific force and gravity is cheap enough (window
  // samples x 1 closed-form step) and keeps one definition of the interpolation.
  const int nf = ws.nf, n = ws.nimu;
  if (nf < 1 || n < 2) return false;
  const TimeNs t0 = ws.t_ns[0];
  if (ws.imu[0].t_ns > t0 || ws.imu[n - 1].t_ns < ws.t_ns[nf - 1]) return false;
  int i = 0;
  while (i + 2 < n && ws.imu[i + 1].t_ns <= t0) ++i;
  ImuSample cur = interpolate(ws.imu[i], ws.imu[i + 1], t0);
  Mat3 R = Mat3::Identity();
  TimeNs t = t0;
  R_out[0] = R;
  int k = 1;
  while (k < nf) {
    if (i + 1 >= n) return false;
    const TimeNs t_sample = ws.imu[i + 1].t_ns;
    const TimeNs te = std::min(t_sample, ws.t_ns[k]);
    const ImuSample nxt = te == t_sample ? ws.imu[i + 1] : interpolate(ws.imu[i], ws.imu[i + 1], te);
    const double dt = ns_to_s(te - t);
    if (dt > 0.0) R = R * so3::Exp((0.5 * (cur.gyro_rad_s + nxt.gyro_rad_s) - b_g) * dt);
    t = te;
    cur = nxt;
    if (te == t_sample) ++i;
    if (te == ws.t_ns[k]) R_out[k++] = so3::normalized(R);
  }
  return true;
}

ExcitationResult measure_excitation(const DynamicInitWorkspace& ws, const Vec3& b_g, const ImuNoise& noise,
                                    double gravity_m_s2, double probability) {
  ExcitationResult res;
  const int nf = ws.nf;
  if (nf < 5 || ws.nimu < 2) return res;
  // Bins = frame intervals; each holds the mean specific force rotated into the first sample's frame.
  constexpr int kBins = DI::kMaxFrames;
  std::array<Vec3, kBins> sum;
  sum.fill(Vec3::Zero());  // (Eigen types are not zeroed by value-initialization)
  std::array<int, kBins> cnt{};
  Mat3 R = Mat3::Identity();
  bool started = false;
  double dt_sum = 0.0;
  int dt_n = 0;
  int bin = 0;
  for (int j = 0; j < ws.nimu; ++j) {
    const ImuSample& s = ws.imu[j];
    if (s.t_ns < ws.t_ns[0] || s.t_ns >= ws.t_ns[nf - 1]) continue;
    if (started) {
      const ImuSample& p = ws.imu[j - 1];
      const double dt = ns_to_s(s.t_ns - p.t_ns);
      R = R * so3::Exp((0.5 * (p.gyro_rad_s + s.gyro_rad_s) - b_g) * dt);
      dt_sum += dt;
      ++dt_n;
    }
    started = true;
    while (bin + 1 < nf - 1 && s.t_ns >= ws.t_ns[bin + 1]) ++bin;
    sum[bin] += R * s.accel_m_s2;
    ++cnt[bin];
  }
  if (dt_n < 1) return res;
  const double dt_s = dt_sum / dt_n;
  const double T = ns_to_s(ws.t_ns[nf - 1] - ws.t_ns[0]);
  // Per-sample white noise sigma_a^2 / dt; the gyro's angle random walk rotates gravity by up to
  // sigma_g sqrt(T) over the window (conservative: the whole window's value for every bin).
  const double var_sample = noise.accel_noise_density * noise.accel_noise_density / dt_s;
  const double var_rot = gravity_m_s2 * gravity_m_s2 * noise.gyro_noise_density * noise.gyro_noise_density * T;
  // Weighted least squares fit c0 + c1 tau + c2 tau^2 per axis (gyro-bias error rotates gravity about
  // linearly in time; the quadratic term takes its curvature), then the chi-square of the residuals.
  Mat3 N = Mat3::Zero();
  Mat<3, 3> rhs = Mat<3, 3>::Zero();  // column = axis
  int K = 0;
  std::array<double, kBins> tau{}, wgt{};
  std::array<Vec3, kBins> mean{};
  for (int k = 0; k < nf - 1; ++k) {
    if (cnt[k] == 0) continue;
    tau[K] = 0.5 * (ns_to_s(ws.t_ns[k] - ws.t_ns[0]) + ns_to_s(ws.t_ns[k + 1] - ws.t_ns[0])) - 0.5 * T;
    wgt[K] = 1.0 / (var_sample / cnt[k] + var_rot);
    mean[K] = sum[k] / cnt[k];
    const Vec3 phi(1.0, tau[K], tau[K] * tau[K]);
    N += wgt[K] * phi * phi.transpose();
    rhs += wgt[K] * phi * mean[K].transpose();
    ++K;
  }
  if (K < 5) return res;
  const Mat3 coef = N.ldlt().solve(rhs);  // row i: coefficient i for the three axes
  double chi2 = 0.0, sq = 0.0;
  for (int k = 0; k < K; ++k) {
    const Vec3 phi(1.0, tau[k], tau[k] * tau[k]);
    const Vec3 r = mean[k] - coef.transpose() * phi;
    chi2 += wgt[k] * r.squaredNorm();
    sq += r.squaredNorm();
  }
  res.rms_m_s2 = std::sqrt(sq / K);
  res.chi2 = chi2;
  res.chi2_bound = chi2_quantile(probability, 3 * (K - 3));
  res.excited = chi2 > res.chi2_bound;
  res.ok = std::isfinite(chi2);
  return res;
}

double heading(const Mat3& R_G_I, int axis) {
  const Vec3 c = R_G_I.col(axis);
  return std::atan2(c.y(), c.x());
}

Vec3 heading_jacobian(const Mat3& R_G_I, int axis) {
  // c = R e_j, left perturbation: dc = d x c; psi = atan2(c1, c0).
  const Vec3 c = R_G_I.col(axis);
  const double h2 = std::max(c.x() * c.x() + c.y() * c.y(), 1e-12);
  return Vec3(-c.x() * c.z() / h2, -c.y() * c.z() / h2, 1.0);
}

ImuState perturb(const ImuState& x_first, const Vec12& d) {
  ImuState x = x_first;
  x.R_G_I = so3::Exp(d.segment<3>(0)) * x.R_G_I;
  x.v_I_in_G += d.segment<3>(3);
  x.b_g += d.segment<3>(6);
  x.b_a += d.segment<3>(9);
  return x;
}

}  // namespace plv::init::detail
