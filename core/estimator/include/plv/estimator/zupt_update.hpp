#pragma once
// The gated EKF update with the zero-velocity pseudo-measurement (zupt_model.hpp), for a filter with
// error-state dimension kDim whose IMU block is its first 15 entries. Filter::zero_velocity_update
// runs it. See docs/estimator.md, "Zero-velocity update".
//
// Rows are whitened by their sigmas (noise I), then, with H acting on the IMU block only:
//   PH^T = P_:,I H^T (kDim x m),  S = H (PH^T)_I + I = L L^T,  y = L^-1 r,  gamma = |y|^2 (chi-square, m dof),
//   W = PH^T L^-T,  dx = W y,  P <- P - W W^T.
// m = 3 (velocity) or 6 (velocity and gyro). Nothing allocates; the only kDim-sized storage is a member.
#include <cmath>
#include <cstdint>

#include <Eigen/Cholesky>

#include "plv/estimator/chi2.hpp"
#include "plv/estimator/linalg/dense_kernels.hpp"
#include "plv/estimator/linalg/gemm.hpp"
#include "plv/estimator/stats.hpp"  // ZuptStatus, ZuptStats
#include "plv/estimator/zupt_model.hpp"

namespace plv {

struct ZuptResult {
  ZuptStatus status = ZuptStatus::kNotInitialized;
  int rows = 0;
  double chi2 = 0.0;       ///< gamma = r^T S^-1 r
  double threshold = 0.0;  ///< the gate's chi-square quantile for `rows` dof
};

template <int kDim>
class ZuptUpdate {
 public:
  explicit ZuptUpdate(double chi2_probability)
      : threshold3_(chi2_quantile(chi2_probability, 3)), threshold6_(chi2_quantile(chi2_probability, 6)) {}

  /// Computes the gated update of state x with covariance P (kDim x kDim, column major). On kApplied,
  /// P has been updated and dx holds the correction to retract; otherwise P and dx are unchanged.
  template <typename PMap>
  ZuptResult update(ErrorForm form, const ImuState& x, PMap&& P, linalg::GemmWorkspace& ws, const ZuptMeasurement& z,
                    Vec<kDim>& dx) {
    ZuptResult res;
    const bool gyro_ok = z.sigma_gyro_rad_s > 0.0 && std::isfinite(z.sigma_gyro_rad_s) && z.gyro_mean_rad_s.allFinite();
    if (!(z.sigma_velocity_m_s > 0.0) || !std::isfinite(z.sigma_velocity_m_s) || (z.use_gyro && !gyro_ok)) {
      res.status = ZuptStatus::kBadInput;
      return res;
    }
    Vec<6> r;
    Mat<6, 15> H;
    Vec3 rv;
    Mat<3, 15> Hv;
    zupt_velocity_residual(form, x, rv, &Hv);
    r.head<3>() = rv / z.sigma_velocity_m_s;
    H.topRows<3>() = Hv / z.sigma_velocity_m_s;
    if (!z.use_gyro) return apply<3>(r.head<3>(), H.topRows<3>(), threshold3_, P, ws, dx);
    zupt_gyro_residual(x, z.gyro_mean_rad_s, rv, &Hv);
    r.tail<3>() = rv / z.sigma_gyro_rad_s;
    H.bottomRows<3>() = Hv / z.sigma_gyro_rad_s;
    return apply<6>(r, H, threshold6_, P, ws, dx);
  }

 private:
  template <int M, typename PMap>
  ZuptResult apply(const Vec<M>& r, const Mat<M, 15>& H, double threshold, PMap&& P, linalg::GemmWorkspace& ws,
                   Vec<kDim>& dx) {
    ZuptResult res;
    res.rows = M;
    res.threshold = threshold;
    Eigen::Map<Mat<kDim, M>> W(pht_.data());
    W.noalias() = P.template leftCols<15>().lazyProduct(H.transpose());  // PH^T
    Mat<M, M> S = H.lazyProduct(W.template topRows<15>());
    S = 0.5 * (S + S.transpose()).eval();
    S.diagonal().array() += 1.0;
    const Eigen::LLT<Mat<M, M>> llt(S);
    if (llt.info() != Eigen::Success) {
      res.status = ZuptStatus::kNotPositiveDefinite;
      return res;
    }
    const Mat<M, M> L = llt.matrixL();
    const Vec<M> y = L.template triangularView<Eigen::Lower>().solve(r);
    res.chi2 = y.squaredNorm();
    if (!(res.chi2 <= threshold)) {
      res.status = std::isfinite(res.chi2) ? ZuptStatus::kChi2 : ZuptStatus::kNotPositiveDefinite;
      return res;
    }
    // W <- PH^T L^-T: solve W L^T = PH^T column by column (L^T upper triangular).
    for (int j = 0; j < M; ++j) {
      for (int k = 0; k < j; ++k) W.col(j) -= L(j, k) * W.col(k);
      W.col(j) /= L(j, j);
    }
    dx.noalias() = W.lazyProduct(y);
    if (!dx.allFinite()) {
      res.status = ZuptStatus::kNotPositiveDefinite;
      return res;
    }
    const linalg::MatMap Pm(P.data(), kDim, kDim, Eigen::OuterStride<>(kDim));
    linalg::rank_update_lower(ws, Pm, linalg::ConstMatMap(W.data(), kDim, M, Eigen::OuterStride<>(kDim)), -1.0);
    linalg::symmetrize_from_lower(Pm);
    res.status = ZuptStatus::kApplied;
    return res;
  }

  double threshold3_, threshold6_;
  Mat<kDim, 6> pht_;
};

}  // namespace plv
