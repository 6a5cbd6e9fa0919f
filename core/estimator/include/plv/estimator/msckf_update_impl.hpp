#pragma once
// MsckfUpdate's member bodies (interface and the step numbers: msckf_update.hpp; the equations:
// docs/estimator.md, "Update"). Include this only where an update is instantiated: filter_impl.hpp
// (hence core/estimator/src/filter_20.cpp), and the tests and benchmarks that run other window sizes.
// The bodies are `inline`, as they were when defined in the class body.
#include <algorithm>
#include <cstddef>
#include <limits>

#include "plv/estimator/linalg/dense_kernels.hpp"
#include "plv/estimator/msckf_update.hpp"

namespace plv {

template <int N, int kDim>
template <typename PMap>
inline typename MsckfUpdate<N, kDim>::TrackResult MsckfUpdate<N, kDim>::add_track(
    ErrorForm form, const PointTrack<N>& tr, const std::array<CameraClone, N>& clones, const PMap& P,
    linalg::GemmWorkspace& ws) {
  TrackResult res;
  // Step 1: the views, triangulation, whitened residual and Jacobians.
  int n = 0;
  for (int s = 0; s < N; ++s) {
    if ((tr.slot_mask >> s) & 1U) {
      slots_[n] = s;
      views_[n] = TriangulationView{&clones[s], tr.obs[s]};
      ++n;
    }
  }
  (void)ws;
  Vec3 p_f;
  res.geometry = triangulate_point(views_.data(), n, tri_, p_f);
  if (res.geometry != TriangulationStatus::kOk) return res;

  for (int i = 0; i < n; ++i) {
    Vec2 r;
    Mat<2, 6> Hc;
    Mat<2, 3> Hf;
    if (!point_residual(form, clones[slots_[i]], p_f, views_[i].uv, r, &Hc, &Hf)) {
      res.geometry = TriangulationStatus::kBehindCamera;
      return res;
    }
    set_block(i, slots_[i], inv_sigma_, r, Hc, Hf);
  }
  // Steps 2-4.
  res = process_blocks<3>(n, P, res);
  if (res.status == TrackStatus::kGeometry) res.geometry = TriangulationStatus::kRankDeficient;
  return res;
}

template <int N, int kDim>
template <typename PMap>
inline typename MsckfUpdate<N, kDim>::LineTrackResult MsckfUpdate<N, kDim>::add_line_track(
    ErrorForm form, LineErrorForm line_form, const LineTrack<N>& tr, const std::array<CameraClone, N>& clones,
    const PMap& P, bool use_vp) {
  LineTrackResult res;
  // Step 1: the views, triangulation and refinement, whitened line and VP rows.
  int n = 0;
  for (int s = 0; s < N; ++s) {
    if ((tr.slot_mask >> s) & 1U) {
      const LineMeasurement& ob = tr.obs[s];
      slots_[n] = s;
      // The refinement weighs each VP by its own sigma, as the update whitens it.
      const double ratio = line_sigma_ / vp_sigma_of(ob);
      line_views_[n] = LineView{&clones[s], ob.uv_s, ob.uv_e, use_vp && ob.has_vp, ob.vp_uv, ratio * ratio};
      ++n;
    }
  }
  OrthonormalLine o;
  res.geometry = triangulate_line(line_views_.data(), n, line_tri_, o);
  if (res.geometry != LineTriangulationStatus::kOk) return res;
  int nb = 0;
  const LineLinearization lin(line_form, o, true);
  for (int i = 0; i < n; ++i) {
    Vec2 r;
    Mat<2, 6> Hc;
    Mat<2, 4> Hl;
    const LineView& v = line_views_[i];
    if (!line_residual(form, *v.clone, lin, v.uv_s, v.uv_e, r, &Hc, &Hl)) {
      res.geometry = LineTriangulationStatus::kThroughCameraCentre;
      return res;
    }
    set_block(nb++, slots_[i], inv_sigma_line_, r, Hc, Hl);
    if (v.has_vp && vp_residual(*v.clone, lin, v.vp, r, &Hc, &Hl)) {
      set_block(nb++, slots_[i], 1.0 / vp_sigma_of(tr.obs[slots_[i]]), r, Hc, Hl);
      ++res.vp_rows;
    }
  }
  res.vp_rows *= 2;
  // Steps 2-4.
  TrackResult tr_res;
  tr_res = process_blocks<4>(nb, P, tr_res);
  res.status = tr_res.status;
  if (res.status == TrackStatus::kGeometry) res.geometry = LineTriangulationStatus::kRankDeficient;
  res.rows = tr_res.rows;
  res.gamma = tr_res.gamma;
  res.gate_full = tr_res.gate_full;
  return res;
}

template <int N, int kDim>
template <int K, typename PMap>
inline typename MsckfUpdate<N, kDim>::TrackResult MsckfUpdate<N, kDim>::process_blocks(int nb, const PMap& P,
                                                                                       TrackResult res) {
  const int m = 2 * nb;
  const int mo = m - K;
  if (mo <= 0) {
    res.status = TrackStatus::kGeometry;
    return res;
  }
  // Step 2: left null space of H_f through the orthogonal projector A A^T = I - Q Q^T, with Q an
  // orthonormal basis of range(H_f): exactly the Householder projection's rows, without forming
  // them.
  if (!orthonormalize<K>(m)) {
    res.status = TrackStatus::kGeometry;
    return res;
  }
  const auto Q = feature_jac_.template topLeftCorner<Eigen::Dynamic, K>(m, K);
  const auto r = residual_.head(m);
  const Vec<K> qr = Q.transpose() * r;
  const double ro2 = r.squaredNorm() - qr.squaredNorm();

  // A clone slot's blocks (a line view's line and VP rows) are consecutive: gate and accumulate
  // them as one group of 2 or 4 rows acting on the slot's 6 columns.
  const int ng = group_blocks(nb);

  // Step 3: chi-square gate on gamma = r_o^T (H_o P H_o^T + I)^-1 r_o. gamma <= |r_o|^2, so a small
  // residual passes without forming the innovation covariance. Otherwise, with M = H_x P H_x^T + I,
  // gamma = r^T M^-1 r - (Q^T M^-1 r)^T (Q^T M^-1 Q)^-1 (Q^T M^-1 r) (gate_gamma).
  const double thresh = chi2_[mo];
  res.gamma = ro2;
  if (ro2 > thresh) {
    res.gate_full = true;
    res.gamma = gate_gamma<K>(m, ng, P);
    if (!(res.gamma <= thresh)) {
      res.status = TrackStatus::kChi2;
      return res;
    }
  }

  // Step 4: normal equations of the projected rows: H_o^T H_o = H_x^T H_x - B B^T,
  // H_o^T r_o = H_x^T r - B Q^T r, with B = H_x^T Q (6n x K), clone slot by clone slot (H_x is block
  // diagonal before the projection). Only the lower triangle of Lambda is authoritative
  // (normal_matrix() mirrors it; compress() reads it): the groups are in ascending slot order.
  for (int g = 0; g < ng; ++g) {
    if (group_rows_[g] == 2) {
      group_normal_equations<2, K>(g);
    } else {
      group_normal_equations<4, K>(g);
    }
  }
  // Lambda(a, b) -= B_a B_b^T for every pair: the groups' B are stacked (hxt_q_), so a column of
  // Lambda takes its update from all later groups of a run of consecutive slots in one contiguous
  // pass (a track's slots are one or two such runs of the clone ring).
  double* lam = lambda_.data();
  for (int a = 0; a < ng; ++a) {
    const int ca = 6 * group_slot_[a];
    const auto Ba = hxt_q_.template block<6, K>(6 * a, 0);
    eta_.template segment<6>(ca) += group_htr_[a] - Ba * qr;
    lambda_.m().template block<6, 6>(ca, ca) += group_hth_[a];
    int b0 = a;
    while (b0 < ng) {
      int b1 = b0 + 1;
      while (b1 < ng && group_slot_[b1] == group_slot_[b1 - 1] + 1) ++b1;
      const int len = 6 * (b1 - b0);
      // Columns ca..ca+5 of Lambda take B_a's rows as multipliers (hxt_q_ is column-major, kC rows).
      linalg::sub_outer6<K>(lam + static_cast<std::ptrdiff_t>(ca) * kC + 6 * group_slot_[b0], kC,
                            hxt_q_.data() + 6 * b0, kC, hxt_q_.data() + 6 * a, kC, len);
      b0 = b1;
    }
  }
  res.status = TrackStatus::kUsed;
  res.rows = mo;
  return res;
}

template <int N, int kDim>
inline int MsckfUpdate<N, kDim>::compress() {
  // Step 5: P^T Lambda P = L L^T, H_c = L^T P^T, L_11 r_c = (P^T eta)_1:r.
  lambda_chol_.m() = lambda_.m();
  auto L = linalg::MatMap(lambda_chol_.data(), kC, kC, Eigen::OuterStride<>(kC));
  rank_ = linalg::pivoted_cholesky(L, perm_.data(), 1e-12);
  compressed_h_.m().setZero();
  for (int k = 0; k < rank_; ++k) {
    for (int i = k; i < kC; ++i) compressed_h_(k, perm_[i]) = lambda_chol_(i, k);
    compressed_r_(k) = eta_(perm_[k]);
  }
  // apply() multiplies by L directly: zero its strict upper triangle (pivoted_cholesky leaves it).
  for (int k = 1; k < rank_; ++k) std::fill(lambda_chol_.data() + k * kC, lambda_chol_.data() + k * kC + k, 0.0);
  if (rank_ > 0) {
    linalg::solve_lower(linalg::ConstMatMap(lambda_chol_.data(), rank_, rank_, Eigen::OuterStride<>(kC)),
                        compressed_r_.data());
  }
  return rank_;
}

template <int N, int kDim>
inline typename linalg::Buffer<MsckfUpdate<N, kDim>::kC, MsckfUpdate<N, kDim>::kC>::ConstMapT
MsckfUpdate<N, kDim>::normal_matrix() {
  linalg::symmetrize_from_lower(linalg::MatMap(lambda_.data(), kC, kC, Eigen::OuterStride<>(kC)));
  return static_cast<const linalg::Buffer<kC, kC>&>(lambda_).m();
}

template <int N, int kDim>
template <typename PMap>
inline bool MsckfUpdate<N, kDim>::apply(PMap&& P, linalg::GemmWorkspace& ws, Vec<kDim>& dx) {
  // Step 6.
  const int r = rank_;
  double* Pd = P.data();
  const double* P_cols = Pd + static_cast<std::ptrdiff_t>(15) * kDim;  // P(:, clone block)
  // H_c = L^T Pi^T with L (kC x r) lower trapezoidal in the pivot order Pi (compress()). With
  // P_g = P(:, C) Pi (columns gathered in pivot order): PHt (kDim x r) = P(:, C) H_c^T = P_g L, one
  // gemm per 32-column panel of L, each from the panel's first row on (L is zero above).
  const double* lf = lambda_chol_.data();
  for (int i = 0; i < kC; ++i) {
    const double* src = P_cols + static_cast<std::ptrdiff_t>(perm_[i]) * kDim;
    std::copy(src, src + kDim, p_clone_cols_pivoted_.data() + static_cast<std::ptrdiff_t>(i) * kDim);
  }
  for (int j0 = 0; j0 < r; j0 += kPanel) {
    const int nb = std::min(kPanel, r - j0);
    linalg::gemm(ws, linalg::Op::kNone, linalg::Op::kNone, kDim, nb, kC - j0, 1.0,
                 p_clone_cols_pivoted_.data() + static_cast<std::ptrdiff_t>(j0) * kDim, kDim, lf + j0 * kC + j0, kC,
                 0.0, pht_.data() + static_cast<std::ptrdiff_t>(j0) * kDim, kDim);
  }
  // S (r x r) = H_c PHt(C, :) + I = L^T Y + I with Y = Pi^T PHt(C, :) (rows in pivot order); only
  // its lower triangle is needed, row panel by row panel: S(k0:k1, 0:k1) = L(k0:, k0:k1)^T Y(k0:, 0:k1).
  for (int j = 0; j < r; ++j) {
    const double* src = pht_.data() + static_cast<std::ptrdiff_t>(j) * kDim + 15;
    double* dst = pht_clone_rows_pivoted_.data() + static_cast<std::ptrdiff_t>(j) * kC;
    for (int i = 0; i < kC; ++i) dst[i] = src[perm_[i]];
  }
  for (int k0 = 0; k0 < r; k0 += kPanel) {
    const int kb = std::min(kPanel, r - k0);
    linalg::gemm(ws, linalg::Op::kTranspose, linalg::Op::kNone, kb, k0 + kb, kC - k0, 1.0, lf + k0 * kC + k0, kC,
                 pht_clone_rows_pivoted_.data() + k0, kC, 0.0, innovation_cov_.data() + k0, kC);
  }
  auto S = linalg::MatMap(innovation_cov_.data(), r, r, Eigen::OuterStride<>(kC));
  S.diagonal().array() += 1.0;
  if (!linalg::cholesky_lower(S)) return false;
  // W = PHt L_S^-T (in place in pht_), dx = W L_S^-1 r_c, P <- P - W W^T.
  const linalg::ConstMatMap L(innovation_cov_.data(), r, r, Eigen::OuterStride<>(kC));
  innovation_whitened_.head(r) = compressed_r_.head(r);
  linalg::solve_lower(L, innovation_whitened_.data());
  auto W = linalg::MatMap(pht_.data(), kDim, r, Eigen::OuterStride<>(kDim));
  linalg::right_solve_lower_transpose(ws, L, W);
  dx.setZero();
  for (int j = 0; j < r; ++j) dx += innovation_whitened_(j) * W.col(j);
  const linalg::MatMap Pm(Pd, kDim, kDim, Eigen::OuterStride<>(kDim));
  linalg::rank_update_lower(ws, Pm, linalg::ConstMatMap(pht_.data(), kDim, r, Eigen::OuterStride<>(kDim)), -1.0);
  linalg::symmetrize_from_lower(Pm);
  return dx.allFinite();
}

template <int N, int kDim>
template <int K>
inline bool MsckfUpdate<N, kDim>::orthonormalize(int m) {
  auto Q = feature_jac_.topRows(m);
  const double scale = Q.leftCols(K).cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) return false;
  for (int pass = 0; pass < 2; ++pass) {
    for (int c = 0; c < K; ++c) {
      for (int k = 0; k < c; ++k) Q.col(c) -= Q.col(k).dot(Q.col(c)) * Q.col(k);
      const double nrm = Q.col(c).norm();
      // A column left with less than 1e-9 of the largest entry after removing the others is
      // dependent on them (double precision leaves ~1e-16): H_f has rank below K.
      if (!(nrm > 1e-9 * (pass == 0 ? scale : 1.0))) return false;
      Q.col(c) /= nrm;
    }
  }
  return true;
}

template <int N, int kDim>
inline int MsckfUpdate<N, kDim>::group_blocks(int nb) {
  int ng = 0;
  for (int a = 0; a < nb; ++a) {
    if (ng > 0 && group_slot_[ng - 1] == block_slot_[a] && group_rows_[ng - 1] == 2) {
      group_clone_jac_[ng - 1].template bottomRows<2>() = block_clone_jac_[a];
      group_rows_[ng - 1] = 4;
    } else {
      group_slot_[ng] = block_slot_[a];
      group_row_[ng] = 2 * a;
      group_rows_[ng] = 2;
      group_clone_jac_[ng].template topRows<2>() = block_clone_jac_[a];
      ++ng;
    }
  }
  return ng;
}

template <int N, int kDim>
template <int RG, int RH, typename Block>
inline void MsckfUpdate<N, kDim>::gate_block(int g, int h, const Block& Pgh) {
  // T = P(g, h) H_h^T, written out (fixed trip counts: inlined and unrolled); VP rows use P's
  // first 3 columns only.
  Mat<6, RH> T;
  const Mat<4, 6>& Hh = group_clone_jac_[h];
  for (int c = 0; c < RH; ++c) {
    const int kc = c < 2 ? 6 : 3;
    for (int i = 0; i < 6; ++i) {
      double acc = Pgh(i, 0) * Hh(c, 0);
      for (int k = 1; k < kc; ++k) acc += Pgh(i, k) * Hh(c, k);
      T(i, c) = acc;
    }
  }
  Eigen::Map<Mat<RG, RH>, Eigen::Unaligned, Eigen::OuterStride<kLd>> out(gate_matrix_.data() + group_row_[h] * kLd +
                                                                         group_row_[g]);
  out.template topRows<2>().noalias() = group_clone_jac_[g].template topRows<2>() * T;
  if constexpr (RG == 4) {
    out.template bottomRows<2>().noalias() = group_clone_jac_[g].template block<2, 3>(2, 0) * T.template topRows<3>();
  }
}

template <int N, int kDim>
template <int K, typename PMap>
inline double MsckfUpdate<N, kDim>::gate_gamma(int m, int ng, const PMap& P) {
  for (int h = 0; h < ng; ++h) {
    const int ch = idx::clone(group_slot_[h]);
    for (int g = h; g < ng; ++g) {
      const auto Pgh = P.template block<6, 6>(idx::clone(group_slot_[g]), ch);
      if (group_rows_[g] == 2) {
        if (group_rows_[h] == 2) {
          gate_block<2, 2>(g, h, Pgh);
        } else {
          gate_block<2, 4>(g, h, Pgh);
        }
      } else if (group_rows_[h] == 2) {
        gate_block<4, 2>(g, h, Pgh);
      } else {
        gate_block<4, 4>(g, h, Pgh);
      }
    }
  }
  double* a = gate_matrix_.data();
  for (int j = 0; j < m; ++j) {
    double* cj = a + j * kLd;
    cj[j] += 1.0;
    for (int c = 0; c < K; ++c) cj[m + c] = feature_jac_(j, c);
    cj[m + K] = residual_(j);
  }
  if (!linalg::cholesky_lower_bordered(a, kLd, m, m + K + 1)) return std::numeric_limits<double>::infinity();
  Mat<K + 1, K + 1> G = Mat<K + 1, K + 1>::Zero();
  for (int j = 0; j < m; ++j) {
    const Eigen::Map<const Vec<K + 1>> z(a + j * kLd + m);
    G.noalias() += z * z.transpose();
  }
  const Vec<K> zy = G.template topRightCorner<K, 1>();
  const Mat<K, K> ZtZ = G.template topLeftCorner<K, K>();
  return G(K, K) - zy.dot(ZtZ.ldlt().solve(zy));
}

template <int N, int kDim>
template <int R, int K>
inline void MsckfUpdate<N, kDim>::group_normal_equations(int g) {
  const auto H = group_clone_jac_[g].template topRows<R>();
  const int row = group_row_[g];
  hxt_q_.template block<6, K>(6 * g, 0).noalias() = H.transpose() * feature_jac_.template block<R, K>(row, 0);
  group_hth_[g].noalias() = H.transpose() * H;
  group_htr_[g].noalias() = H.transpose() * residual_.template segment<R>(row);
}

template <int N, int kDim>
template <int K>
inline void MsckfUpdate<N, kDim>::set_block(int b, int slot, double w, const Vec2& r, const Mat<2, 6>& Hc,
                                            const Mat<2, K>& Hf) {
  block_slot_[b] = slot;
  residual_.template segment<2>(2 * b) = w * r;
  block_clone_jac_[b] = w * Hc;
  feature_jac_.template block<2, K>(2 * b, 0) = w * Hf;
}

}  // namespace plv
