#pragma once
// The MSCKF measurement update of one frame (paper eqs. 6-7, Proposition 1; lines and VPs: eqs. 10,
// 13, 14, 29, section V-B), with fixed-size workspaces. docs/estimator.md, "Update", numbers the steps
// that the comments below refer to:
//
//   per track (add_track / add_line_track):
//     1. triangulate from all views; residual r and Jacobians H_x (clone block), H_f (landmark),
//        whitened by the measurement sigma;
//     2. left-null-space projection through the projector I - Q Q^T, Q an orthonormal basis of
//        range(H_f) (equal to the Householder projection's A A^T; A is never formed);
//     3. chi-square gate at FilterConfig::chi2_probability;
//     4. accumulation into the clone-block normal equations Lambda = H_o^T H_o, eta = H_o^T r_o;
//   per frame:
//     5. compress(): pivoted Cholesky of Lambda: H_c = L^T P^T has H_c^T H_c = Lambda and
//        H_c^T r_c = eta, i.e. it is the R factor of a QR of all stacked rows (Cholesky-QR), so the
//        update with (H_c, r_c, I) equals the update with every row, at a cost that grows with the
//        number of tracks instead of the number of rows;
//     6. apply(): the EKF update with the compressed rows.
//
// This header is the interface. The member bodies are in msckf_update_impl.hpp, included only by
// the translation units that instantiate an update (through filter_impl.hpp: filter_20.cpp; tests
// and the benchmark for other window sizes).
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

/// The update for a window of N clone slots in a filter with error-state dimension kDim (15 + 6N:
/// the IMU block first, then the clone block, slot s at idx::clone(s)).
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
    int rows = 0;  ///< projected rows accumulated (m - 3)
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

  /// Sigmas, triangulation bounds and the gate's chi-square quantiles (1..kMaxRows dof) from cfg.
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

  /// Start a frame's update: clear the normal equations. Call once per frame before the tracks.
  void begin() {
    lambda_.m().setZero();
    eta_.setZero();
    rank_ = 0;
  }

  /// The gate's threshold for dof degrees of freedom (0 <= dof <= kMaxRows).
  double chi2_threshold(int dof) const { return chi2_[dof]; }

  /// Steps 1-4 for a point track: triangulate from its views (slot_mask) at the clone poses,
  /// linearise in error form `form`, project, gate against the covariance P (kDim x kDim, only its
  /// clone block is read) and accumulate. Nothing is accumulated unless the result is kUsed. ws is
  /// not used (kept for the callers' uniform signature).
  template <typename PMap>
  TrackResult add_track(ErrorForm form, const PointTrack<N>& tr, const std::array<CameraClone, N>& clones,
                        const PMap& P, linalg::GemmWorkspace& ws);

  /// Steps 1-4 for a line track: triangulate and refine it (with its VPs when use_vp), linearise its
  /// line and VP measurements (line parameters in line_form), project onto the left null space of
  /// the 4 line-parameter columns, gate and accumulate (paper eqs. 10, 13, 29, 14; section V-B).
  template <typename PMap>
  LineTrackResult add_line_track(ErrorForm form, LineErrorForm line_form, const LineTrack<N>& tr,
                                 const std::array<CameraClone, N>& clones, const PMap& P, bool use_vp);

  /// Step 5: compress the accumulated normal equations; returns the number of compressed rows (the
  /// numerical rank of Lambda, <= kC). Call once after the frame's tracks.
  int compress();

  /// Rank found by the last compress().
  int rank() const { return rank_; }
  /// Compressed rows H_c (first rank() rows; columns are the clone block) and residual r_c.
  typename linalg::Buffer<kC, kC>::ConstMapT compressed_H() const { return compressed_h_.m(); }
  const Vec<kC>& compressed_r() const { return compressed_r_; }
  /// The accumulated Lambda = H^T H (its lower triangle is kept; this mirrors it first).
  typename linalg::Buffer<kC, kC>::ConstMapT normal_matrix();
  /// The accumulated eta = H^T r.
  const Vec<kC>& normal_vector() const { return eta_; }

  /// Step 6: the EKF update with the compressed measurement (whitened: noise covariance I) on the
  /// covariance P (kDim x kDim, updated in place); dx receives the error-state correction. H_c acts
  /// on the clone block only. P <- P - W W^T with W = P H^T L^-T, S = L L^T; dx = W L^-1 r. False if
  /// S is not numerically positive definite or dx is not finite (P is then unusable: the caller
  /// counts it and skips the retraction).
  template <typename PMap>
  bool apply(PMap&& P, linalg::GemmWorkspace& ws, Vec<kDim>& dx);

 private:
  /// Steps 2-4 on the nb whitened 2-row blocks set by set_block(); K landmark columns.
  template <int K, typename PMap>
  TrackResult process_blocks(int nb, const PMap& P, TrackResult res);

  /// Step 2: modified Gram-Schmidt, twice, on the first K columns of feature_jac_'s top m rows, in
  /// place (H_f becomes Q). False if the rank is below K.
  template <int K>
  bool orthonormalize(int m);

  /// Groups consecutive blocks of the same clone slot (at most two: a line and its VP) into
  /// group_clone_jac_ / group_*; returns the number of groups.
  int group_blocks(int nb);

  /// Step 3: M(g, h) = H_g P(g, h) H_h^T into the gate matrix at the groups' rows. A 4-row group is a
  /// line's 2 rows and its VP's 2 rows (add_line_track), and the VP rows' position columns are zero
  /// (vp_residual): they take only the rotation columns.
  template <int RG, int RH, typename Block>
  void gate_block(int g, int h, const Block& Pgh);

  /// Step 3: gamma = r^T M^-1 r - (Q^T M^-1 r)^T (Q^T M^-1 Q)^-1 (Q^T M^-1 r), M = H_x P H_x^T + I
  /// (m x m, from the groups' 6x6 blocks of P, lower triangle only), by one Cholesky of M bordered
  /// with the rows Q^T and r^T: the border becomes [Z y]^T = (L^-1 [Q r])^T, and
  /// gamma = y^T y - zy^T (Z^T Z)^-1 zy with zy = Z^T y. Infinity if M is not numerically positive
  /// definite.
  template <int K, typename PMap>
  double gate_gamma(int m, int ng, const PMap& P);

  /// Step 4: B = H^T Q, H^T H and H^T r of group g (R rows).
  template <int R, int K>
  void group_normal_equations(int g);

  /// A VP observation's sigma: its own, or FilterConfig::vp_sigma_norm when it gives none.
  double vp_sigma_of(const LineMeasurement& m) const { return m.vp_sigma > 0.0 ? m.vp_sigma : vp_sigma_; }

  /// Step 1: block b (rows 2b, 2b+1) of the current feature, whitened by w (1 / sigma), on clone
  /// slot `slot`.
  template <int K>
  void set_block(int b, int slot, double w, const Vec2& r, const Mat<2, 6>& Hc, const Mat<2, K>& Hf);

  // ---- Configuration (from FilterConfig).
  double inv_sigma_;
  double inv_sigma_line_;
  double vp_sigma_;
  double line_sigma_;
  LineTriangulationOptions line_tri_;
  TriangulationOptions tri_;
  std::array<double, kMaxRows + 1> chi2_;  ///< gate threshold by dof

  // ---- One feature (steps 1-4), overwritten by every track.
  std::array<int, N> slots_;                ///< clone slots of the track's views, ascending
  std::array<TriangulationView, N> views_;  ///< point views for triangulation
  std::array<LineView, N> line_views_;      ///< line views for triangulation and linearisation
  std::array<int, kMaxBlocks> block_slot_;  ///< clone slot of each 2-row block
  /// Whitened landmark Jacobian H_f (2 rows per block, K = 3 or 4 columns used); orthonormalize()
  /// turns it into Q, an orthonormal basis of range(H_f), in place.
  Mat<kMaxRows, 4> feature_jac_;
  std::array<Mat<2, 6>, kMaxBlocks> block_clone_jac_;  ///< whitened H_x block of each 2-row block
  Mat<kC, 4> hxt_q_;                                   ///< B = H_x^T Q of each group (6 rows per group, in group order)
  std::array<Mat<4, 6>, kMaxBlocks> group_clone_jac_;  ///< H_x rows of each group (2 or 4 used)
  std::array<int, kMaxBlocks> group_slot_;             ///< clone slot of each group
  std::array<int, kMaxBlocks> group_row_;              ///< first row of each group
  std::array<int, kMaxBlocks> group_rows_;             ///< rows of each group (2 or 4)
  std::array<Mat6, kMaxBlocks> group_hth_;             ///< H^T H of each group (6 x 6)
  std::array<Vec6, kMaxBlocks> group_htr_;             ///< H^T r of each group
  Vec<kMaxRows> residual_;                             ///< whitened residual r of the feature
  static constexpr int kLd = kMaxRows + 5;             ///< gate matrix rows: m, then the K + 1 border rows
  /// Step 3's bordered gate matrix [M; Q^T; r^T] (column-major, leading dimension kLd), factored in place.
  alignas(64) std::array<double, static_cast<std::size_t>(kLd) * kMaxRows> gate_matrix_{};

  // ---- The frame's normal equations (step 4) and their compression (step 5).
  linalg::Buffer<kC, kC> lambda_;        ///< Lambda = sum of H_o^T H_o (lower triangle authoritative)
  Vec<kC> eta_;                          ///< eta = sum of H_o^T r_o
  linalg::Buffer<kC, kC> lambda_chol_;   ///< pivoted Cholesky factor L of Lambda (pivot order perm_)
  std::array<int, kC> perm_;             ///< pivot order of lambda_chol_
  linalg::Buffer<kC, kC> compressed_h_;  ///< H_c = L^T P^T (first rank_ rows)
  Vec<kC> compressed_r_;                 ///< r_c with L_11 r_c = (P^T eta)_1:r
  int rank_ = 0;

  // ---- The EKF update (step 6).
  static constexpr int kPanel = 32;                ///< column panel of apply()'s triangular products
  linalg::Buffer<kDim, kC> pht_;                   ///< P H_c^T, then W = P H_c^T L_S^-T
  linalg::Buffer<kDim, kC> p_clone_cols_pivoted_;  ///< P(:, C) with its columns in pivot order
  linalg::Buffer<kC, kC> pht_clone_rows_pivoted_;  ///< PHt(C, :) with its rows in pivot order
  linalg::Buffer<kC, kC> innovation_cov_;          ///< S = H_c P H_c^T + I, then its Cholesky factor L_S
  Vec<kC> innovation_whitened_;                    ///< L_S^-1 r_c
};

}  // namespace plv
