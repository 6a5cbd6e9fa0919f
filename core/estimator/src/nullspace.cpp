#include <cmath>

#include "plv/estimator/linalg/gemm.hpp"
#include "plv/estimator/msckf_update.hpp"

namespace plv {

bool nullspace_project(double* Hf_data, double* Hx_data, int hx_cols, double* r_data, int m, int ld) {
  linalg::MatMap Hf(Hf_data, m, 3, Eigen::OuterStride<>(ld));
  linalg::MatMap Hx(Hx_data, m, hx_cols, Eigen::OuterStride<>(ld));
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

}  // namespace plv
