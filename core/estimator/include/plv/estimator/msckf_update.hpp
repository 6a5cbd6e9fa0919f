#pragma once
// MSCKF point update (paper eqs. 6-7, Proposition 1) with fixed-size workspaces.
//
// Per track: triangulate from all views, whiten residual and Jacobians by the pixel sigma, project
// onto the left null space of H_f (through the projector I - Q Q^T, Q an orthonormal basis of
// range(H_f), which equals the Householder projection A A^T), gate with a chi-square test (95 %),
// and accumulate the projected rows into the normal equations (Lambda = H^T H, eta = H^T r)
// over the clone block. compress() factors Lambda by pivoted Cholesky: H_c = L^T P^T has R^T R = H^T H
// and H_c^T r_c = H^T r, i.e. it is the R factor of a QR of the stacked rows (Cholesky-QR), so the
// update with (H_c, r_c, I) equals the update with all stacked rows, at a cost that grows with the
// number of tracks instead of the number of rows. apply() runs the EKF update.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "plv/estimator/chi2.hpp"
#include "plv/estimator/config.hpp"
#include "plv/estimator/linalg/buffer.hpp"
#include "plv/estimator/linalg/dense_kernels.hpp"
#include "plv/estimator/linalg/gemm.hpp"
#include "plv/estimator/line_tracks.hpp"
#include "plv/estimator/line_triangulation.hpp"
#include "plv/estimator/point_model.hpp"
#include "plv/estimator/point_tracks.hpp"
#include "plv/estimator/triangulation.hpp"

namespace plv {

/// Project the rows of [Hf | Hx | r] (m rows, column-major with leading dimension ld) onto the left
/// null space of Hf (m x 3) by Householder reflections. Afterwards rows 3..m-1 of Hx and r are the
/// projected system A^T Hx, A^T r with A orthonormal (A^T Hf = 0). Returns false if Hf is rank deficient.
bool nullspace_project(double* Hf, double* Hx, int hx_cols, double* r, int m, int ld);

template <int N, int kDim>
class MsckfUpdate {
 public:
  static constexpr int kC = 6 * N;                 ///< clone block size
  static constexpr int kMaxBlocks = 2 * N;         ///< 2-row blocks of one feature (line + VP per view)
  static constexpr int kMaxRows = 2 * kMaxBlocks;  ///< rows of one feature

  enum class TrackStatus : std::uint8_t { kUsed, kChi2, kGeometry };
  struct TrackResult {
    TrackStatus status = TrackStatus::kGeometry;
    TriangulationStatus geometry = TriangulationStatus::kOk;
    int rows = 0;
    /// Gate statistic: gamma = r_o^T (H_o P H_o^T + I)^-1 r_o when the full gate ran (gate_full),
    /// otherwise its upper bound |r_o|^2, which passed the threshold; 0 before the gate.
    double gamma = 0.0;
    bool gate_full = false;
  };
  struct LineTrackResult {
    TrackStatus status = TrackStatus::kGeometry;
    LineTriangulationStatus geometry = LineTriangulationStatus::kOk;
    int rows = 0;        ///< projected rows (line and VP)
    int vp_rows = 0;     ///< VP rows before projection
    double gamma = 0.0;  ///< gate statistic, as TrackResult::gamma
    bool gate_full = false;
  };

  explicit MsckfUpdate(const FilterConfig& cfg)
      : inv_sigma_(1.0 / cfg.pixel_sigma_norm),
        inv_sigma_line_(1.0 / cfg.line_sigma_norm),
        vp_sigma_(cfg.vp_sigma_norm),
        line_sigma_(cfg.line_sigma_norm) {
    line_tri_.max_rms_residual = cfg.max_reprojection_norm * cfg.line_sigma_norm;
    line_tri_.min_centre_distance_m = cfg.min_depth_m;
    line_tri_.max_distance_m = cfg.max_depth_m;
    tri_.min_parallax_rad = cfg.min_parallax_rad;
    tri_.min_depth_m = cfg.min_depth_m;
    tri_.max_depth_m = cfg.max_depth_m;
    tri_.max_rms_residual = cfg.max_reprojection_norm * cfg.pixel_sigma_norm;
    chi2_[0] = 0.0;
    for (int d = 1; d <= kMaxRows; ++d) chi2_[d] = chi2_quantile(cfg.chi2_probability, d);
  }

  void begin() {
    lambda_.m().setZero();
    eta_.setZero();
    rank_ = 0;
  }

  double chi2_threshold(int dof) const { return chi2_[dof]; }

  /// Triangulate, linearise, project, gate and accumulate one track.
  template <typename PMap>
  TrackResult add_track(ErrorForm form, const PointTrack<N>& tr, const std::array<CameraClone, N>& clones,
                        const PMap& P, linalg::GemmWorkspace& ws) {
    TrackResult res;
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
    res = process_blocks<3>(n, P, res);
    if (res.status == TrackStatus::kGeometry) res.geometry = TriangulationStatus::kRankDeficient;
    return res;
  }

  /// Triangulate and refine a line track (with its VPs when use_vp), linearise its line and VP
  /// measurements, project onto the left null space of the 4 line-parameter columns, gate and
  /// accumulate (paper eqs. 10, 13, 29, 14; section V-B).
  template <typename PMap>
  LineTrackResult add_line_track(ErrorForm form, LineErrorForm line_form, const LineTrack<N>& tr,
                                 const std::array<CameraClone, N>& clones, const PMap& P, bool use_vp) {
    LineTrackResult res;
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
    TrackResult tr_res;
    tr_res = process_blocks<4>(nb, P, tr_res);
    res.status = tr_res.status;
    if (res.status == TrackStatus::kGeometry) res.geometry = LineTriangulationStatus::kRankDeficient;
    res.rows = tr_res.rows;
    res.gamma = tr_res.gamma;
    res.gate_full = tr_res.gate_full;
    return res;
  }

  /// Gate and accumulate the nb whitened 2-row blocks set by set_block(); K landmark columns.
  template <int K, typename PMap>
  TrackResult process_blocks(int nb, const PMap& P, TrackResult res) {
    const int m = 2 * nb;
    const int mo = m - K;
    if (mo <= 0) {
      res.status = TrackStatus::kGeometry;
      return res;
    }
    // Left null space of H_f through the orthogonal projector A A^T = I - Q Q^T, with Q an
    // orthonormal basis of range(H_f): exactly the Householder projection's rows, without forming
    // them (docs/estimator.md).
    if (!orthonormalize<K>(m)) {
      res.status = TrackStatus::kGeometry;
      return res;
    }
    const auto Q = hf_.template topLeftCorner<Eigen::Dynamic, K>(m, K);
    const auto r = r_.head(m);
    const Vec<K> qr = Q.transpose() * r;
    const double ro2 = r.squaredNorm() - qr.squaredNorm();

    // A clone slot's blocks (a line view's line and VP rows) are consecutive: gate and accumulate
    // them as one group of 2 or 4 rows acting on the slot's 6 columns.
    const int ng = group_blocks(nb);

    // Chi-square gate on gamma = r_o^T (H_o P H_o^T + I)^-1 r_o. gamma <= |r_o|^2, so a small residual
    // passes without forming the innovation covariance. Otherwise, with M = H_x P H_x^T + I,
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

    // Normal equations of the projected rows: H_o^T H_o = H_x^T H_x - B B^T, H_o^T r_o = H_x^T r - B Q^T r,
    // with B = H_x^T Q (6n x K), clone slot by clone slot (H_x is block diagonal before the projection).
    // Only the lower triangle of Lambda is authoritative (normal_matrix() mirrors it; compress()
    // reads it): the groups are in ascending slot order.
    for (int g = 0; g < ng; ++g) {
      if (grp_rows_[g] == 2) {
        group_normal_equations<2, K>(g);
      } else {
        group_normal_equations<4, K>(g);
      }
    }
    // Lambda(a, b) -= B_a B_b^T for every pair: the groups' B are stacked (b_stk_), so a column of
    // Lambda takes its update from all later groups of a run of consecutive slots in one contiguous
    // pass (a track's slots are one or two such runs of the clone ring).
    double* lam = lambda_.data();
    for (int a = 0; a < ng; ++a) {
      const int ca = 6 * grp_slot_[a];
      const auto Ba = b_stk_.template block<6, K>(6 * a, 0);
      eta_.template segment<6>(ca) += e_grp_[a] - Ba * qr;
      lambda_.m().template block<6, 6>(ca, ca) += d_grp_[a];
      int b0 = a;
      while (b0 < ng) {
        int b1 = b0 + 1;
        while (b1 < ng && grp_slot_[b1] == grp_slot_[b1 - 1] + 1) ++b1;
        const int len = 6 * (b1 - b0);
        // Columns ca..ca+5 of Lambda take B_a's rows as multipliers (b_stk_ is column-major, kC rows).
        linalg::sub_outer6<K>(lam + static_cast<std::ptrdiff_t>(ca) * kC + 6 * grp_slot_[b0], kC,
                              b_stk_.data() + 6 * b0, kC, b_stk_.data() + 6 * a, kC, len);
        b0 = b1;
      }
    }
    res.status = TrackStatus::kUsed;
    res.rows = mo;
    return res;
  }

  /// Add whitened rows H (m x 6n, column-major, leading dimension ld; column block a acts on clone
  /// slot slots[a]) and residual r to the normal equations.
  void accumulate(const int* slots, int n, const double* H, int ld, const double* r, int m, linalg::GemmWorkspace& ws) {
    const int cols = 6 * n;
    linalg::gemm(ws, linalg::Op::kTranspose, linalg::Op::kNone, cols, cols, m, 1.0, H, ld, H, ld, 0.0, psub_.data(),
                 kC);
    const linalg::ConstMatMap Hm(H, m, cols, Eigen::OuterStride<>(ld));
    const Eigen::Map<const Eigen::VectorXd> rm(r, m);
    for (int a = 0; a < n; ++a) {
      const int ca = 6 * slots[a];
      for (int c = 0; c < 6; ++c) eta_(ca + c) += Hm.col(6 * a + c).dot(rm);
      for (int b = 0; b < n; ++b) {
        lambda_.m().template block<6, 6>(ca, 6 * slots[b]) += psub_.m().template block<6, 6>(6 * a, 6 * b);
      }
    }
  }

  /// Compress the accumulated rows; returns the number of compressed rows (the rank).
  int compress() {
    lfac_.m() = lambda_.m();
    auto L = linalg::MatMap(lfac_.data(), kC, kC, Eigen::OuterStride<>(kC));
    rank_ = linalg::pivoted_cholesky(L, perm_.data(), 1e-12);
    hc_.m().setZero();
    for (int k = 0; k < rank_; ++k) {
      for (int i = k; i < kC; ++i) hc_(k, perm_[i]) = lfac_(i, k);
      rc_(k) = eta_(perm_[k]);
    }
    // apply() multiplies by L directly: zero its strict upper triangle (pivoted_cholesky leaves it).
    for (int k = 1; k < rank_; ++k) std::fill(lfac_.data() + k * kC, lfac_.data() + k * kC + k, 0.0);
    if (rank_ > 0) {
      linalg::solve_lower(linalg::ConstMatMap(lfac_.data(), rank_, rank_, Eigen::OuterStride<>(kC)), rc_.data());
    }
    return rank_;
  }

  int rank() const { return rank_; }
  typename linalg::Buffer<kC, kC>::ConstMapT compressed_H() const { return hc_.m(); }
  const Vec<kC>& compressed_r() const { return rc_; }
  /// The accumulated H^T H (its lower triangle is kept; this mirrors it first).
  typename linalg::Buffer<kC, kC>::ConstMapT normal_matrix() {
    linalg::symmetrize_from_lower(linalg::MatMap(lambda_.data(), kC, kC, Eigen::OuterStride<>(kC)));
    return static_cast<const linalg::Buffer<kC, kC>&>(lambda_).m();
  }
  const Vec<kC>& normal_vector() const { return eta_; }

  /// EKF update with the compressed measurement (whitened: noise covariance I). H_c acts on the
  /// clone block only. P <- P - W W^T with W = P H^T L^-T, S = L L^T; dx = W L^-1 r.
  template <typename PMap>
  bool apply(PMap&& P, linalg::GemmWorkspace& ws, Vec<kDim>& dx) {
    const int r = rank_;
    double* Pd = P.data();
    const double* P_cols = Pd + static_cast<std::ptrdiff_t>(15) * kDim;  // P(:, clone block)
    // H_c = L^T Pi^T with L (kC x r) lower trapezoidal in the pivot order Pi (compress()). With
    // P_g = P(:, C) Pi (columns gathered in pivot order): PHt (kDim x r) = P(:, C) H_c^T = P_g L, one
    // gemm per 32-column panel of L, each from the panel's first row on (L is zero above).
    const double* lf = lfac_.data();
    for (int i = 0; i < kC; ++i) {
      const double* src = P_cols + static_cast<std::ptrdiff_t>(perm_[i]) * kDim;
      std::copy(src, src + kDim, pg_.data() + static_cast<std::ptrdiff_t>(i) * kDim);
    }
    for (int j0 = 0; j0 < r; j0 += kPanel) {
      const int nb = std::min(kPanel, r - j0);
      linalg::gemm(ws, linalg::Op::kNone, linalg::Op::kNone, kDim, nb, kC - j0, 1.0,
                   pg_.data() + static_cast<std::ptrdiff_t>(j0) * kDim, kDim, lf + j0 * kC + j0, kC, 0.0,
                   pht_.data() + static_cast<std::ptrdiff_t>(j0) * kDim, kDim);
    }
    // S (r x r) = H_c PHt(C, :) + I = L^T Y + I with Y = Pi^T PHt(C, :) (rows in pivot order); only
    // its lower triangle is needed, row panel by row panel: S(k0:k1, 0:k1) = L(k0:, k0:k1)^T Y(k0:, 0:k1).
    for (int j = 0; j < r; ++j) {
      const double* src = pht_.data() + static_cast<std::ptrdiff_t>(j) * kDim + 15;
      double* dst = ybuf_.data() + static_cast<std::ptrdiff_t>(j) * kC;
      for (int i = 0; i < kC; ++i) dst[i] = src[perm_[i]];
    }
    for (int k0 = 0; k0 < r; k0 += kPanel) {
      const int kb = std::min(kPanel, r - k0);
      linalg::gemm(ws, linalg::Op::kTranspose, linalg::Op::kNone, kb, k0 + kb, kC - k0, 1.0, lf + k0 * kC + k0, kC,
                   ybuf_.data() + k0, kC, 0.0, s_.data() + k0, kC);
    }
    auto S = linalg::MatMap(s_.data(), r, r, Eigen::OuterStride<>(kC));
    S.diagonal().array() += 1.0;
    if (!linalg::cholesky_lower(S)) return false;
    const linalg::ConstMatMap L(s_.data(), r, r, Eigen::OuterStride<>(kC));
    y_full_.head(r) = rc_.head(r);
    linalg::solve_lower(L, y_full_.data());
    auto W = linalg::MatMap(pht_.data(), kDim, r, Eigen::OuterStride<>(kDim));
    linalg::right_solve_lower_transpose(ws, L, W);
    dx.setZero();
    for (int j = 0; j < r; ++j) dx += y_full_(j) * W.col(j);
    const linalg::MatMap Pm(Pd, kDim, kDim, Eigen::OuterStride<>(kDim));
    linalg::rank_update_lower(ws, Pm, linalg::ConstMatMap(pht_.data(), kDim, r, Eigen::OuterStride<>(kDim)), -1.0);
    linalg::symmetrize_from_lower(Pm);
    return dx.allFinite();
  }

 private:
  /// Modified Gram-Schmidt, twice, on the first K columns of hf_'s top m rows, in place. False if
  /// the rank is below K.
  template <int K>
  bool orthonormalize(int m) {
    auto Q = hf_.topRows(m);
    const double scale = Q.leftCols(K).cwiseAbs().maxCoeff();
    if (!(scale > 0.0)) return false;
    for (int pass = 0; pass < 2; ++pass) {
      for (int c = 0; c < K; ++c) {
        for (int k = 0; k < c; ++k) Q.col(c) -= Q.col(k).dot(Q.col(c)) * Q.col(k);
        const double nrm = Q.col(c).norm();
        if (!(nrm > 1e-9 * (pass == 0 ? scale : 1.0))) return false;
        Q.col(c) /= nrm;
      }
    }
    return true;
  }

  /// Groups consecutive blocks of the same clone slot (at most two: a line and its VP) into
  /// gh_ / grp_*; returns the number of groups.
  int group_blocks(int nb) {
    int ng = 0;
    for (int a = 0; a < nb; ++a) {
      if (ng > 0 && grp_slot_[ng - 1] == blk_slot_[a] && grp_rows_[ng - 1] == 2) {
        gh_[ng - 1].template bottomRows<2>() = hc_blk_[a];
        grp_rows_[ng - 1] = 4;
      } else {
        grp_slot_[ng] = blk_slot_[a];
        grp_row_[ng] = 2 * a;
        grp_rows_[ng] = 2;
        gh_[ng].template topRows<2>() = hc_blk_[a];
        ++ng;
      }
    }
    return ng;
  }

  /// M(g, h) = H_g P(g, h) H_h^T into the gate matrix at the groups' rows. A 4-row group is a line's
  /// 2 rows and its VP's 2 rows (add_line_track), and the VP rows' position columns are zero
  /// (vp_residual): they take only the rotation columns.
  template <int RG, int RH, typename Block>
  void gate_block(int g, int h, const Block& Pgh) {
    // T = P(g, h) H_h^T, written out (fixed trip counts: inlined and unrolled); VP rows use P's
    // first 3 columns only.
    Mat<6, RH> T;
    const Mat<4, 6>& Hh = gh_[h];
    for (int c = 0; c < RH; ++c) {
      const int kc = c < 2 ? 6 : 3;
      for (int i = 0; i < 6; ++i) {
        double acc = Pgh(i, 0) * Hh(c, 0);
        for (int k = 1; k < kc; ++k) acc += Pgh(i, k) * Hh(c, k);
        T(i, c) = acc;
      }
    }
    Eigen::Map<Mat<RG, RH>, Eigen::Unaligned, Eigen::OuterStride<kLd>> out(st_.data() + grp_row_[h] * kLd +
                                                                           grp_row_[g]);
    out.template topRows<2>().noalias() = gh_[g].template topRows<2>() * T;
    if constexpr (RG == 4) {
      out.template bottomRows<2>().noalias() = gh_[g].template block<2, 3>(2, 0) * T.template topRows<3>();
    }
  }

  /// gamma = r^T M^-1 r - (Q^T M^-1 r)^T (Q^T M^-1 Q)^-1 (Q^T M^-1 r), M = H_x P H_x^T + I (m x m, from
  /// the groups' 6x6 blocks of P, lower triangle only), by one Cholesky of M bordered with the rows
  /// Q^T and r^T: the border becomes [Z y]^T = (L^-1 [Q r])^T, and gamma = y^T y - zy^T (Z^T Z)^-1 zy
  /// with zy = Z^T y. Infinity if M is not numerically positive definite.
  template <int K, typename PMap>
  double gate_gamma(int m, int ng, const PMap& P) {
    for (int h = 0; h < ng; ++h) {
      const int ch = idx::clone(grp_slot_[h]);
      for (int g = h; g < ng; ++g) {
        const auto Pgh = P.template block<6, 6>(idx::clone(grp_slot_[g]), ch);
        if (grp_rows_[g] == 2) {
          if (grp_rows_[h] == 2) {
            gate_block<2, 2>(g, h, Pgh);
          } else {
            gate_block<2, 4>(g, h, Pgh);
          }
        } else if (grp_rows_[h] == 2) {
          gate_block<4, 2>(g, h, Pgh);
        } else {
          gate_block<4, 4>(g, h, Pgh);
        }
      }
    }
    double* a = st_.data();
    for (int j = 0; j < m; ++j) {
      double* cj = a + j * kLd;
      cj[j] += 1.0;
      for (int c = 0; c < K; ++c) cj[m + c] = hf_(j, c);
      cj[m + K] = r_(j);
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

  /// B, H^T H and H^T r of group g (R rows).
  template <int R, int K>
  void group_normal_equations(int g) {
    const auto H = gh_[g].template topRows<R>();
    const int row = grp_row_[g];
    b_stk_.template block<6, K>(6 * g, 0).noalias() = H.transpose() * hf_.template block<R, K>(row, 0);
    d_grp_[g].noalias() = H.transpose() * H;
    e_grp_[g].noalias() = H.transpose() * r_.template segment<R>(row);
  }

  /// A VP observation's sigma: its own, or FilterConfig::vp_sigma_norm when it gives none.
  double vp_sigma_of(const LineMeasurement& m) const { return m.vp_sigma > 0.0 ? m.vp_sigma : vp_sigma_; }

  template <int K>
  void set_block(int b, int slot, double w, const Vec2& r, const Mat<2, 6>& Hc, const Mat<2, K>& Hf) {
    blk_slot_[b] = slot;
    r_.template segment<2>(2 * b) = w * r;
    hc_blk_[b] = w * Hc;
    hf_.template block<2, K>(2 * b, 0) = w * Hf;
  }

  double inv_sigma_;
  double inv_sigma_line_;
  double vp_sigma_;
  double line_sigma_;
  LineTriangulationOptions line_tri_;
  TriangulationOptions tri_;
  std::array<double, kMaxRows + 1> chi2_;

  std::array<int, N> slots_;
  std::array<TriangulationView, N> views_;
  std::array<LineView, N> line_views_;
  std::array<int, kMaxBlocks> blk_slot_;
  Mat<kMaxRows, 4> hf_;
  std::array<Mat<2, 6>, kMaxBlocks> hc_blk_;
  Mat<kC, 4> b_stk_;                      ///< B = H_x^T Q of each group (6 rows per group, in group order)
  std::array<Mat<4, 6>, kMaxBlocks> gh_;  ///< H_x rows of each group (2 or 4 used)
  std::array<int, kMaxBlocks> grp_slot_;
  std::array<int, kMaxBlocks> grp_row_;   ///< first row of each group
  std::array<int, kMaxBlocks> grp_rows_;  ///< rows of each group (2 or 4)
  std::array<Mat6, kMaxBlocks> d_grp_;
  std::array<Vec6, kMaxBlocks> e_grp_;
  Vec<kMaxRows> r_;
  linalg::Buffer<kC, kC> psub_;
  static constexpr int kLd = kMaxRows + 5;  ///< gate matrix rows: m, then the K + 1 border rows
  alignas(64) std::array<double, static_cast<std::size_t>(kLd) * kMaxRows> st_{};

  linalg::Buffer<kC, kC> lambda_;
  Vec<kC> eta_;
  linalg::Buffer<kC, kC> lfac_;
  std::array<int, kC> perm_;
  linalg::Buffer<kC, kC> hc_;
  Vec<kC> rc_;
  int rank_ = 0;

  static constexpr int kPanel = 32;  ///< column panel of apply()'s triangular products
  linalg::Buffer<kDim, kC> pht_;
  linalg::Buffer<kDim, kC> pg_;  ///< P(:, C) with its columns in pivot order
  linalg::Buffer<kC, kC> ybuf_;  ///< PHt(C, :) with its rows in pivot order
  linalg::Buffer<kC, kC> s_;
  Vec<kC> y_full_;
};

}  // namespace plv
