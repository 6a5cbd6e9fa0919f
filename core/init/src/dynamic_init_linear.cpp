// Closed-form linear visual-inertial alignment (docs/init.md, "Linear alignment").
//
// In the first frame's IMU frame I0, with the gyro rotations R_k = R_I0_Ik and the specific-force double
// integrals alpha_k (b_a = 0), the IMU position at frame k is p_k = v0 t_k + g0 t_k^2 / 2 + alpha_k. A
// feature p_f (in I0) seen at normalised (u, v) in camera k satisfies M p_f_in_Ck = 0, M = [1 0 -u; 0 1 -v],
// p_f_in_Ck = R_C_I R_k^T (p_f - p_k) + p_I_in_C: two rows linear in (p_f, v0, g0). Every feature's 3
// unknowns are eliminated (Schur), the 6x6 system in (v0, g0) is solved with |g0| = |g| (secular equation),
// and the features follow by back-substitution. A second pass weights each row by 1 / depth^2 (rows are
// depth x normalised-plane error).
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "dynamic_init_workspace.hpp"

namespace plv::init::detail {
namespace {

using Mat6 = Mat<6, 6>;
using Vec6d = Vec<6>;

/// argmin g^T A g - 2 b^T g subject to |g| = G, A symmetric 3x3 (trust-region subproblem on a sphere).
Vec3 solve_on_sphere(const Mat3& A, const Vec3& b, double G, const Vec3& hint) {
  Eigen::SelfAdjointEigenSolver<Mat3> eig;
  eig.computeDirect(A);
  const Vec3 lam = eig.eigenvalues();  // ascending
  const Mat3 Q = eig.eigenvectors();
  const Vec3 beta = Q.transpose() * b;
  auto g_of = [&](double l) {
    Vec3 c;
    for (int i = 0; i < 3; ++i) c(i) = beta(i) / (lam(i) - l);
    return c;
  };
  // |g(l)| increases on (-inf, lam0); |g(lam0 - |b|/G)| <= G.
  double lo = lam(0) - b.norm() / G - 1e-12 * (1.0 + std::abs(lam(0)));
  double hi = lam(0);
  const double tiny = 1e-14 * (1.0 + std::abs(lam(0)) + std::abs(lam(2)));
  if (g_of(hi - tiny).norm() < G) {
    // Hard case (beta_0 ~ 0): the remaining components plus the first eigenvector to reach |g| = G.
    Vec3 c = Vec3::Zero();
    for (int i = 1; i < 3; ++i) c(i) = beta(i) / std::max(lam(i) - lam(0), tiny);
    c(0) = std::sqrt(std::max(G * G - c.squaredNorm(), 0.0));
    Vec3 g = Q * c;
    const Vec3 g2 = Q * Vec3(-c(0), c(1), c(2));
    return (g2.dot(hint) > g.dot(hint)) ? g2 : g;
  }
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (g_of(mid).norm() < G ? lo : hi) = mid;
  }
  return Q * g_of(0.5 * (lo + hi));
}

double correlation_condition(const Mat6& N) {
  Vec6d d = N.diagonal();
  for (int i = 0; i < 6; ++i) d(i) = d(i) > 0.0 ? 1.0 / std::sqrt(d(i)) : 0.0;
  const Mat6 C = d.asDiagonal() * N * d.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Mat6> eig(C, Eigen::EigenvaluesOnly);
  const double lo = eig.eigenvalues()(0), hi = eig.eigenvalues()(5);
  return lo > 0.0 ? hi / lo : std::numeric_limits<double>::infinity();
}

}  // namespace

LinearResult linear_alignment(DynamicInitWorkspace& ws, const Extrinsics& T_I_C, const Vec3& b_g, double gravity_m_s2) {
  LinearResult res;
  ImuState x;
  x.b_g = b_g;
  if (!integrate_window(ws, x, Vec3::Zero(), ws.xs.data())) return res;  // R_I0_Ik, alpha_k
  const Mat3 R_C_I = T_I_C.R_I_C.transpose();
  const Vec3 p_I_in_C = -R_C_I * T_I_C.p_C_in_I;
  const double t0 = ns_to_s(ws.t_ns[0]);
  Vec6d y = Vec6d::Zero();
  for (int pass = 0; pass < 2; ++pass) {
    Mat6 N = Mat6::Zero();
    Vec6d n = Vec6d::Zero();
    int used = 0;
    for (int i = 0; i < ws.ntr; ++i) {
      WindowTrack& t = ws.tr[i];
      if (!t.active) continue;
      const auto& tr = ws.store[t.index];
      Mat3 Aff = Mat3::Zero();
      Mat<3, 6> Afy = Mat<3, 6>::Zero();
      Vec3 bf = Vec3::Zero();
      Mat6 C = Mat6::Zero();
      Vec6d c = Vec6d::Zero();
      for (int k = t.first; k <= t.last; ++k) {
        if (!(tr.slot_mask >> k & 1ULL)) continue;
        const Vec2& uv = tr.obs[k];
        Mat<2, 3> M;
        M << 1.0, 0.0, -uv.x(), 0.0, 1.0, -uv.y();
        const Mat3 R_Ck_I0 = R_C_I * ws.xs[k].R_G_I.transpose();
        const Mat<2, 3> A = M * R_Ck_I0;
        const double tk = ns_to_s(ws.t_ns[k]) - t0;
        Mat<2, 6> Y;
        Y << -tk * A, -0.5 * tk * tk * A;
        const Vec2 rhs = A * ws.xs[k].p_I_in_G - M * p_I_in_C;
        double w = 1.0;
        if (pass > 0) {
          const Vec3 p_k = y.head<3>() * tk + 0.5 * tk * tk * y.tail<3>() + ws.xs[k].p_I_in_G;
          const double z = (R_Ck_I0 * (t.p_f - p_k) + p_I_in_C).z();
          w = 1.0 / std::max(z * z, 0.25);  // (pass 1 can be poor: depths under 0.5 m are not trusted)
        }
        Aff += w * A.transpose() * A;
        Afy += w * A.transpose() * Y;
        bf += w * A.transpose() * rhs;
        C += w * Y.transpose() * Y;
        c += w * Y.transpose() * rhs;
      }
      Eigen::SelfAdjointEigenSolver<Mat3> eig;
      eig.computeDirect(Aff, Eigen::EigenvaluesOnly);
      if (!(eig.eigenvalues()(0) > 1e-9 * eig.eigenvalues()(2))) {
        t.active = false;  // bearings (nearly) parallel: no depth
        continue;
      }
      ws.A_inv[i] = Aff.inverse();
      ws.B[i].leftCols<6>() = Afy;
      ws.bf[i] = bf;
      N += C - Afy.transpose() * ws.A_inv[i] * Afy;
      n += c - Afy.transpose() * ws.A_inv[i] * bf;
      ++used;
    }
    if (used < 2) return res;
    const Vec6d y_unc = N.ldlt().solve(n);
    if (!y_unc.allFinite()) return res;
    res.gravity_norm_unconstrained = y_unc.tail<3>().norm();
    res.condition = correlation_condition(N);
    // |g0| = G: eliminate v0, then the sphere-constrained quadratic in g0.
    const Mat3 Nvv = N.topLeftCorner<3, 3>(), Nvg = N.topRightCorner<3, 3>(), Ngg = N.bottomRightCorner<3, 3>();
    const Mat3 Nvv_inv = Nvv.inverse();
    const Mat3 Abar = Ngg - Nvg.transpose() * Nvv_inv * Nvg;
    const Vec3 bbar = n.tail<3>() - Nvg.transpose() * Nvv_inv * n.head<3>();
    const Vec3 g0 = solve_on_sphere(0.5 * (Abar + Abar.transpose()), bbar, gravity_m_s2, y_unc.tail<3>());
    const Vec3 v0 = Nvv_inv * (n.head<3>() - Nvg * g0);
    if (!g0.allFinite() || !v0.allFinite()) return res;
    y << v0, g0;
    // Features, and (after the weighted pass only) the depth test.
    for (int i = 0; i < ws.ntr; ++i) {
      WindowTrack& t = ws.tr[i];
      if (!t.active) continue;
      t.p_f = ws.A_inv[i] * (ws.bf[i] - ws.B[i].leftCols<6>() * y);
      if (pass == 0) continue;
      const auto& tr = ws.store[t.index];
      for (int k = t.first; k <= t.last; ++k) {
        if (!(tr.slot_mask >> k & 1ULL)) continue;
        const double tk = ns_to_s(ws.t_ns[k]) - t0;
        const Vec3 p_k = v0 * tk + 0.5 * tk * tk * g0 + ws.xs[k].p_I_in_G;
        const double z = (R_C_I * ws.xs[k].R_G_I.transpose() * (t.p_f - p_k) + p_I_in_C).z();
        if (!(z > 0.05)) {
          t.active = false;
          break;
        }
      }
    }
  }
  res.g_in_I0 = y.tail<3>();
  res.v_in_I0 = y.head<3>();
  res.ok = true;
  return res;
}

}  // namespace plv::init::detail
