// The rotation-only hypothesis test and the parallax of the window's tracks (docs/init.md, "Parallax and
// pure rotation").
#include <algorithm>
#include <cmath>

#include "dynamic_init_workspace.hpp"
#include "plv/estimator/chi2.hpp"
#include "plv/estimator/so3.hpp"

namespace plv::init::detail {
namespace {

Vec3 bearing(const Vec2& uv) { return Vec3(uv.x(), uv.y(), 1.0).normalized(); }

double angle(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

/// R_Cl_Cf from the gyro rotations R_I0_Ik.
Mat3 camera_rotation(const Mat3* R, const Extrinsics& T_I_C, int f, int l) {
  return T_I_C.R_I_C.transpose() * R[l].transpose() * R[f] * T_I_C.R_I_C;
}

/// p_Cf_in_Cl when the IMU rotates in place (the rotation-only hypothesis): the camera moves on the lever arm.
Vec3 lever_translation(const Mat3* R, const Extrinsics& T_I_C, int f, int l) {
  return T_I_C.R_I_C.transpose() * (R[l].transpose() * R[f] - Mat3::Identity()) * T_I_C.p_C_in_I;
}

double median(std::array<double, DI::kMaxCandidates>& v, int n) {
  if (n <= 0) return 0.0;
  auto* mid = v.data() + n / 2;
  std::nth_element(v.data(), mid, v.data() + n);
  return *mid;
}

/// The rotation-only model's prediction of a track's view k: the first view's direction (x, y, 1) with
/// inverse depth rho, the camera rotated by the gyro (rotation set R) about the IMU, which stays in place.
/// False when the point is behind the camera.
bool predict(const Mat3* R, const Extrinsics& T_I_C, int f, int k, const Vec3& d, Vec2& uv, Mat<2, 3>* J_d) {
  const Mat3 R_kf = camera_rotation(R, T_I_C, f, k);
  const Vec3 t = lever_translation(R, T_I_C, f, k);
  const Vec3 q = R_kf * Vec3(d.x(), d.y(), 1.0) + d.z() * t;
  if (!(q.z() > 1e-6)) return false;
  uv = q.head<2>() / q.z();
  if (J_d != nullptr) {
    Mat<2, 3> P;
    P << 1.0 / q.z(), 0.0, -q.x() / (q.z() * q.z()), 0.0, 1.0 / q.z(), -q.y() / (q.z() * q.z());
    Mat3 dq;
    dq << R_kf.col(0), R_kf.col(1), t;
    *J_d = P * dq;
  }
  return true;
}

}  // namespace

ParallaxResult measure_parallax(DynamicInitWorkspace& ws, const Extrinsics& T_I_C, const RotationOnlyInput& in) {
  ParallaxResult res;
  // Gauss-Newton on the gyro bias and, per track, the first view's direction and an inverse depth (the
  // lever arm moves the camera even when the IMU only rotates), features eliminated by a Schur complement.
  // The bias Jacobian by central differences of the whole gyro integration (1e-4 rad/s: the rotation moves
  // by 1.5e-4 rad over 1.5 s).
  constexpr double kEps = 1e-4;
  const double inv_s = 1.0 / in.sigma_norm;
  const double w_prior = 1.0 / (in.sigma_b_g_prior * in.sigma_b_g_prior);
  const double w_rho = 1.0 / (in.max_inverse_depth * in.max_inverse_depth);
  auto& d = ws.rot_only_d;          // per track: the first view's (x, y) and the inverse depth
  auto& in_model = ws.rot_only_in;  // tracks the rotation-only gate kept
  int n_in = 0;
  for (int i = 0; i < ws.ntr; ++i) {
    const WindowTrack& t = ws.tr[i];
    in_model[i] = t.active;
    if (!t.active) continue;
    const Vec2& z = ws.store[t.index].obs[t.first];
    d[i] = Vec3(z.x(), z.y(), 0.0);
    ++n_in;
  }
  if (n_in == 0) return res;
  // Whitened cost of the included tracks at bias b (rotations into ws.rot[0]); per-track chi-square into
  // ws.scratch. +inf when a point is behind a camera or the integration fails.
  auto cost = [&](const Vec3& b, const std::array<Vec3, DI::kMaxTracks>& dir) {
    if (!gyro_rotations(ws, b, ws.rot[0].data())) return HUGE_VAL;
    double c = 0.0;
    for (int i = 0; i < ws.ntr; ++i) {
      if (!in_model[i]) continue;
      const WindowTrack& t = ws.tr[i];
      const auto& tr = ws.store[t.index];
      double ci = 0.0;
      for (int k = t.first; k <= t.last; ++k) {
        if (!(tr.slot_mask >> k & 1ULL)) continue;
        Vec2 uv;
        if (!predict(ws.rot[0].data(), T_I_C, t.first, k, dir[i], uv, nullptr)) return HUGE_VAL;
        ci += ((tr.obs[k] - uv) * inv_s).squaredNorm();
      }
      ws.scratch[i] = ci;
      c += ci;
    }
    return c;
  };
  Vec3 b = in.b_g_prior;
  auto& d_trial = ws.p_f_trial;
  double c_now = cost(b, d);
  if (!std::isfinite(c_now)) return res;
  int removed = 0;
  for (int round = 0; round < 3; ++round) {
    for (int it = 0; it < 10; ++it) {
      if (!gyro_rotations(ws, b, ws.rot[0].data())) return res;
      for (int a = 0; a < 3; ++a) {
        const Vec3 e = kEps * Vec3::Unit(a);
        if (!gyro_rotations(ws, b + e, ws.rot[1 + 2 * a].data())) return res;
        if (!gyro_rotations(ws, b - e, ws.rot[2 + 2 * a].data())) return res;
      }
      Mat3 S = w_prior * Mat3::Identity();
      Vec3 s = -w_prior * (b - in.b_g_prior);
      for (int i = 0; i < ws.ntr; ++i) {
        if (!in_model[i]) continue;
        const WindowTrack& t = ws.tr[i];
        const auto& tr = ws.store[t.index];
        Mat3 A = Mat3::Zero(), B = Mat3::Zero();  // d-d and d-b blocks
        Vec3 gd = Vec3::Zero();
        // A weak zero-mean prior of the clamp's width regularises an inverse depth the lever arm does not
        // observe (no rotation); it is not a residual (not in the chi-square).
        A(2, 2) = w_rho;
        gd(2) = -w_rho * d[i].z();
        for (int k = t.first; k <= t.last; ++k) {
          if (!(tr.slot_mask >> k & 1ULL)) continue;
          Vec2 uv;
          Mat<2, 3> Jd;
          if (!predict(ws.rot[0].data(), T_I_C, t.first, k, d[i], uv, &Jd)) return res;
          Mat<2, 3> Jb;
          for (int a = 0; a < 3; ++a) {
            Vec2 up, um;
            if (!predict(ws.rot[1 + 2 * a].data(), T_I_C, t.first, k, d[i], up, nullptr) ||
                !predict(ws.rot[2 + 2 * a].data(), T_I_C, t.first, k, d[i], um, nullptr)) {
              return res;
            }
            Jb.col(a) = (up - um) / (2.0 * kEps);
          }
          const Vec2 r = (tr.obs[k] - uv) * inv_s;
          Jd *= inv_s;
          Jb *= inv_s;
          A += Jd.transpose() * Jd;
          B += Jd.transpose() * Jb;
          gd += Jd.transpose() * r;
          S += Jb.transpose() * Jb;
          s += Jb.transpose() * r;
        }
        const Mat3 Ai = A.inverse();
        if (!Ai.allFinite()) return res;
        ws.A_inv[i] = Ai;
        ws.B[i].leftCols<3>() = B;
        ws.bf[i] = gd;
        S -= B.transpose() * Ai * B;
        s -= B.transpose() * Ai * gd;
      }
      const Vec3 db = S.ldlt().solve(s);
      if (!db.allFinite()) return res;
      // Backtracking: the model is nearly linear, a full step almost always decreases the cost.
      double step = 1.0, c_new = HUGE_VAL;
      for (int h = 0; h < 6; ++h, step *= 0.5) {
        for (int i = 0; i < ws.ntr; ++i) {
          if (!in_model[i]) continue;
          d_trial[i] = d[i] + step * ws.A_inv[i] * (ws.bf[i] - ws.B[i].leftCols<3>() * db);
          d_trial[i].z() = std::clamp(d_trial[i].z(), 0.0, in.max_inverse_depth);  // in front, >= 0.5 m
        }
        c_new = cost(b + step * db, d_trial);
        if (c_new < c_now) break;
      }
      if (!(c_new < c_now)) break;  // at the minimum (to round-off)
      b += step * db;
      for (int i = 0; i < ws.ntr; ++i) {
        if (in_model[i]) d[i] = d_trial[i];
      }
      const double decrease = c_now - c_new;
      c_now = c_new;
      if (decrease < 1e-6 * c_now + 1e-9) break;
    }
    // Per-track gate (2n residuals, 2n - 3 dof), as the refinement's; refit without the rejected tracks.
    c_now = cost(b, d);
    if (!std::isfinite(c_now)) return res;
    int out = 0;
    for (int i = 0; i < ws.ntr; ++i) {
      if (!in_model[i]) continue;
      if (ws.scratch[i] > chi2_quantile(in.track_gate_probability, 2 * ws.tr[i].views - 3)) {
        in_model[i] = false;
        ++out;
      }
    }
    removed += out;
    if (out == 0 || removed > in.max_outlier_fraction * n_in) break;
    c_now = cost(b, d);
    if (!std::isfinite(c_now)) return res;
  }
  res.rotation_only_outliers = removed;
  res.rotation_only_tracks = n_in;
  // The window's chi-square over the kept tracks (dof: 2n - 3 per track, 3 for the bias).
  int dof = -3;
  double chi2 = 0.0;
  if (!std::isfinite(cost(b, d))) return res;
  for (int i = 0; i < ws.ntr; ++i) {
    if (!in_model[i]) continue;
    chi2 += ws.scratch[i];
    dof += 2 * ws.tr[i].views - 3;
  }
  res.rotation_only_chi2 = chi2;
  res.rotation_only_dof = dof;
  res.rotation_only_chi2_bound = dof > 0 ? chi2_quantile(in.residual_probability, dof) : 0.0;
  res.rotation_explains = removed <= in.max_outlier_fraction * n_in && dof > 0 && chi2 <= res.rotation_only_chi2_bound;

  // Diagnostics: median first-to-last angle with the fitted bias's rotation (what a rotation does not
  // explain, lever arm included) and without any compensation.
  if (!gyro_rotations(ws, b, ws.rot[0].data())) return res;
  int n = 0;
  for (int i = 0; i < ws.ntr; ++i) {
    const WindowTrack& t = ws.tr[i];
    if (!t.active) continue;
    const auto& tr = ws.store[t.index];
    const Vec3 bf = bearing(tr.obs[t.first]), bl = bearing(tr.obs[t.last]);
    ws.scratch[n++] = angle(bl, camera_rotation(ws.rot[0].data(), T_I_C, t.first, t.last) * bf);
  }
  res.compensated_rad = median(ws.scratch, n);
  n = 0;
  for (int i = 0; i < ws.ntr; ++i) {
    const WindowTrack& t = ws.tr[i];
    if (!t.active) continue;
    const auto& tr = ws.store[t.index];
    ws.scratch[n++] = angle(bearing(tr.obs[t.last]), bearing(tr.obs[t.first]));
  }
  res.raw_parallax_rad = median(ws.scratch, n);
  res.rotation_rad = so3::Log(ws.rot[0][ws.nf - 1]).norm();
  res.b_g_rotation_only = b;
  res.ok = n > 0;
  return res;
}

TriangulationResult triangulation_precision(DynamicInitWorkspace& ws, const Extrinsics& T_I_C, double sigma_norm) {
  TriangulationResult res;
  auto center = [&](int k) -> Vec3 { return ws.xs[k].p_I_in_G + ws.xs[k].R_G_I * T_I_C.p_C_in_I; };
  int n = 0;
  for (int i = 0; i < ws.ntr; ++i) {
    const WindowTrack& t = ws.tr[i];
    if (t.active) ws.scratch[n++] = angle(t.p_f - center(t.first), t.p_f - center(t.last));
  }
  if (n == 0) return res;
  res.parallax_rad = median(ws.scratch, n);
  // Per track the information of its views about the point with the window's poses held (the
  // triangulation's), and from it the sigma of the depth along the newest view's ray.
  const double w = 1.0 / (sigma_norm * sigma_norm);
  n = 0;
  for (int i = 0; i < ws.ntr; ++i) {
    const WindowTrack& t = ws.tr[i];
    if (!t.active) continue;
    const auto& tr = ws.store[t.index];
    Mat3 A = Mat3::Zero();
    for (int k = t.first; k <= t.last; ++k) {
      if (!(tr.slot_mask >> k & 1ULL)) continue;
      const Mat3 R_G_C = ws.xs[k].R_G_I * T_I_C.R_I_C;
      const Vec3 q = R_G_C.transpose() * (t.p_f - center(k));
      Mat<2, 3> P;
      P << 1.0 / q.z(), 0.0, -q.x() / (q.z() * q.z()), 0.0, 1.0 / q.z(), -q.y() / (q.z() * q.z());
      const Mat<2, 3> J = P * R_G_C.transpose();
      A += w * J.transpose() * J;
    }
    const Vec3 ray = t.p_f - center(t.last);
    const Vec3 u = ray.normalized();
    const Eigen::LDLT<Mat3> ldlt(A);
    const double var = ldlt.info() == Eigen::Success ? u.dot(ldlt.solve(u)) : HUGE_VAL;
    ws.scratch[n++] = var > 0.0 && std::isfinite(var) ? std::sqrt(var) / ray.norm() : HUGE_VAL;
  }
  res.depth_rel_sigma = median(ws.scratch, n);
  return res;
}

}  // namespace plv::init::detail
