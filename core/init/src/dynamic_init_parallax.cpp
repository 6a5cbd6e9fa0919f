// Rotation-compensated parallax of the window's tracks (docs/init.md, "Parallax and pure rotation").
#include <algorithm>
#include <cmath>

#include "dynamic_init_workspace.hpp"
#include "plv/estimator/so3.hpp"

namespace plv::init::detail {
namespace {

Vec3 bearing(const Vec2& uv) { return Vec3(uv.x(), uv.y(), 1.0).normalized(); }

double angle(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

/// R_Cl_Cf from the gyro rotations R_I0_Ik.
Mat3 camera_rotation(const Mat3* R, const Extrinsics& T_I_C, int f, int l) {
  return T_I_C.R_I_C.transpose() * R[l].transpose() * R[f] * T_I_C.R_I_C;
}

double median(std::array<double, DI::kMaxCandidates>& v, int n) {
  if (n <= 0) return 0.0;
  auto* mid = v.data() + n / 2;
  std::nth_element(v.data(), mid, v.data() + n);
  return *mid;
}

}  // namespace

ParallaxResult measure_parallax(DynamicInitWorkspace& ws, const Extrinsics& T_I_C, const Vec3& b_g_prior,
                                double sigma_b_g_prior, double sigma_norm) {
  ParallaxResult res;
  // Gauss-Newton on the gyro bias under the rotation-only hypothesis: the last view's bearing of each
  // track is its first view's rotated by the gyro rotation. Jacobians by central differences of the
  // whole gyro integration (3 axes, 1e-4 rad/s: the rotation moves by 1.5e-4 rad over 1.5 s).
  constexpr double kEps = 1e-4;
  Vec3 b = b_g_prior;
  const double w_obs = 1.0 / (sigma_norm * sigma_norm);
  const double w_prior = 1.0 / (sigma_b_g_prior * sigma_b_g_prior);
  for (int it = 0; it < 4; ++it) {
    if (!gyro_rotations(ws, b, ws.rot[0].data())) return res;
    for (int a = 0; a < 3; ++a) {
      const Vec3 d = kEps * Vec3::Unit(a);
      if (!gyro_rotations(ws, b + d, ws.rot[1 + 2 * a].data())) return res;
      if (!gyro_rotations(ws, b - d, ws.rot[2 + 2 * a].data())) return res;
    }
    Mat3 H = w_prior * Mat3::Identity();
    Vec3 g = -w_prior * (b - b_g_prior);
    for (int i = 0; i < ws.ntr; ++i) {
      const WindowTrack& t = ws.tr[i];
      if (!t.active) continue;
      const auto& tr = ws.store[t.index];
      const Vec3 bf = bearing(tr.obs[t.first]), bl = bearing(tr.obs[t.last]);
      const Vec3 pred = camera_rotation(ws.rot[0].data(), T_I_C, t.first, t.last) * bf;
      Mat3 J;
      for (int a = 0; a < 3; ++a) {
        const Vec3 pp = camera_rotation(ws.rot[1 + 2 * a].data(), T_I_C, t.first, t.last) * bf;
        const Vec3 pm = camera_rotation(ws.rot[2 + 2 * a].data(), T_I_C, t.first, t.last) * bf;
        J.col(a) = (pp - pm) / (2.0 * kEps);
      }
      H += w_obs * J.transpose() * J;
      g += w_obs * J.transpose() * (bl - pred);
    }
    const Vec3 db = H.ldlt().solve(g);
    if (!db.allFinite()) return res;
    b += db;
    if (db.norm() < 1e-7) break;
  }
  if (!gyro_rotations(ws, b, ws.rot[0].data())) return res;
  int n = 0;
  for (int i = 0; i < ws.ntr; ++i) {
    const WindowTrack& t = ws.tr[i];
    if (!t.active) continue;
    const auto& tr = ws.store[t.index];
    const Vec3 bf = bearing(tr.obs[t.first]), bl = bearing(tr.obs[t.last]);
    ws.scratch[n++] = angle(bl, camera_rotation(ws.rot[0].data(), T_I_C, t.first, t.last) * bf);
  }
  res.parallax_rad = median(ws.scratch, n);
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

}  // namespace plv::init::detail
