#include "plv/estimator/linalg/dense_kernels.hpp"

#include <cmath>
#include <utility>

namespace plv::linalg {

bool cholesky_lower(MatMap A) {
  const Eigen::Index n = A.rows();
  // Right-looking, column-oriented: every inner operation is a contiguous column axpy.
  for (Eigen::Index k = 0; k < n; ++k) {
    const double d = A(k, k);
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double l = std::sqrt(d);
    A(k, k) = l;
    const Eigen::Index m = n - k - 1;
    if (m == 0) break;
    A.col(k).tail(m) /= l;
    for (Eigen::Index j = k + 1; j < n; ++j) {
      A.col(j).segment(j, n - j) -= A(j, k) * A.col(k).segment(j, n - j);
    }
  }
  return true;
}

void solve_lower(const ConstMatMap& L, double* b) {
  const Eigen::Index n = L.rows();
  Eigen::Map<Eigen::VectorXd> y(b, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    y(k) /= L(k, k);
    const Eigen::Index m = n - k - 1;
    if (m > 0) y.tail(m) -= y(k) * L.col(k).tail(m);
  }
}

void right_solve_lower_transpose(const ConstMatMap& L, MatMap X) {
  // W L^T = X  =>  column j of W: (X_j - sum_{k<j} W_k L(j,k)) / L(j,j).
  const Eigen::Index n = L.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index k = 0; k < j; ++k) {
      const double ljk = L(j, k);
      if (ljk != 0.0) X.col(j) -= ljk * X.col(k);
    }
    X.col(j) /= L(j, j);
  }
}

int pivoted_cholesky(MatMap A, int* perm, double rel_tol) {
  const Eigen::Index n = A.rows();
  for (Eigen::Index i = 0; i < n; ++i) perm[i] = static_cast<int>(i);
  double max_diag = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) max_diag = std::max(max_diag, A(i, i));
  if (!(max_diag > 0.0)) return 0;
  const double tol = rel_tol * max_diag;
  for (Eigen::Index k = 0; k < n; ++k) {
    Eigen::Index p = k;
    for (Eigen::Index i = k + 1; i < n; ++i) {
      if (A(i, i) > A(p, p)) p = i;
    }
    if (!(A(p, p) > tol)) return static_cast<int>(k);
    if (p != k) {
      // Symmetric swap of rows/columns k and p in full storage.
      A.row(k).swap(A.row(p));
      A.col(k).swap(A.col(p));
      std::swap(perm[k], perm[p]);
    }
    const double l = std::sqrt(A(k, k));
    A(k, k) = l;
    const Eigen::Index m = n - k - 1;
    if (m == 0) return static_cast<int>(n);
    A.col(k).tail(m) /= l;
    // Trailing update (full storage, kept symmetric so later row/column swaps stay valid).
    for (Eigen::Index j = k + 1; j < n; ++j) {
      const double a = A(j, k);
      if (a != 0.0) A.col(j).tail(m) -= a * A.col(k).tail(m);
    }
    A.row(k).tail(m) = A.col(k).tail(m).transpose();
  }
  return static_cast<int>(n);
}

void symmetrize_from_lower(MatMap A) {
  const Eigen::Index n = A.rows();
  for (Eigen::Index j = 1; j < n; ++j) A.col(j).head(j) = A.row(j).head(j).transpose();
}

void symmetrize(MatMap A) {
  const Eigen::Index n = A.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = j + 1; i < n; ++i) {
      const double s = 0.5 * (A(i, j) + A(j, i));
      A(i, j) = s;
      A(j, i) = s;
    }
  }
}

}  // namespace plv::linalg
