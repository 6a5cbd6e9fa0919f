#pragma once
// Test reference for the MSCKF update's null-space projection (docs/estimator.md, "Update" step 2):
// the textbook Householder projection, which forms the projected rows explicitly. The update itself
// never forms them (it works with the projector I - Q Q^T); the tests compare the two.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace plv::test {

/// Project the rows of [Hf | Hx | r] (m rows, column-major with leading dimension ld) onto the left
/// null space of Hf (m x 3) by Householder reflections. Afterwards rows 3..m-1 of Hx and r are the
/// projected system A^T Hx, A^T r with A orthonormal (A^T Hf = 0). Returns false if Hf is rank
/// deficient (a reflection's column norm below 1e-12 of Hf's largest column norm).
inline bool nullspace_project(double* Hf_data, double* Hx_data, int hx_cols, double* r_data, int m, int ld) {
  using MatMap = Eigen::Map<Eigen::MatrixXd, Eigen::Unaligned, Eigen::OuterStride<>>;
  MatMap Hf(Hf_data, m, 3, Eigen::OuterStride<>(ld));
  MatMap Hx(Hx_data, m, hx_cols, Eigen::OuterStride<>(ld));
  Eigen::Map<Eigen::VectorXd> r(r_data, m);
  double scale = 0.0;
  for (int j = 0; j < 3; ++j) scale = std::max(scale, Hf.col(j).norm());
  if (!(scale > 0.0)) return false;
  for (int j = 0; j < 3; ++j) {
    // Householder reflection H = I - tau v v^T with v(0) = 1 zeroing Hf(j+1:m, j).
    const int len = m - j;
    auto x = Hf.col(j).segment(j, len);
    const double alpha = x(0);
    const double sigma = x.tail(len - 1).squaredNorm();
    const double norm = std::sqrt(alpha * alpha + sigma);
    if (!(norm > 1e-12 * scale)) return false;
    const double beta = alpha <= 0.0 ? norm : -norm;
    const double v0 = alpha - beta;
    const double tau = -v0 / beta;  // = (beta - alpha) / beta
    x.tail(len - 1) /= v0;          // v = [1; x(1:) / v0]
    x(0) = beta;
    const auto v = x.tail(len - 1);
    auto apply = [&](auto col) {
      const double w = tau * (col(0) + v.dot(col.tail(len - 1)));
      col(0) -= w;
      col.tail(len - 1) -= w * v;
    };
    for (int k = j + 1; k < 3; ++k) apply(Hf.col(k).segment(j, len));
    for (int k = 0; k < hx_cols; ++k) apply(Hx.col(k).segment(j, len));
    apply(r.segment(j, len));
  }
  return true;
}

}  // namespace plv::test
