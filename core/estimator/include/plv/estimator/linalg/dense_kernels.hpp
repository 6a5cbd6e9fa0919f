#pragma once
// Small in-place dense kernels on column-major storage that never allocate and use no large stack
// temporaries: Cholesky, triangular solves and pivoted Cholesky (for measurement compression).
#include <cstddef>

#include "plv/estimator/linalg/gemm.hpp"

namespace plv::linalg {

/// In-place lower Cholesky A = L L^T of the leading n x n block (only the lower triangle is read and
/// written). Returns false if A is not numerically positive definite.
bool cholesky_lower(MatMap A);

/// Lower Cholesky of the leading n x n block of the column-major matrix a (leading dimension ld),
/// bordered by rows n..rows-1 of the same n columns: with a = [M; B^T] on entry (only M's lower
/// triangle is read), on return the top holds L (M = L L^T) and the border holds (L^-1 B)^T. False
/// if M is not numerically positive definite.
bool cholesky_lower_bordered(double* a, std::ptrdiff_t ld, int n, int rows);

/// y[0..len) -= B[0..len, 0..K) f for column-major B (leading dimension ldb), y not overlapping B.
template <int K>
inline void sub_outer(double* __restrict y, const double* __restrict b, int ldb, const double* __restrict f, int len) {
  for (int i = 0; i < len; ++i) {
    double s = 0.0;
    for (int k = 0; k < K; ++k) s += b[k * ldb + i] * f[k];
    y[i] -= s;
  }
}

/// The same for six consecutive columns y_j = y + j ldy at once: y_j -= B f_j with f_j[k] =
/// f[j + k ldf] (row j of a column-major K-column matrix); each row of B is loaded once for the six.
template <int K>
inline void sub_outer6(double* __restrict y, int ldy, const double* __restrict b, int ldb, const double* f, int ldf,
                       int len) {
  double w[6][K];
  for (int j = 0; j < 6; ++j) {
    for (int k = 0; k < K; ++k) w[j][k] = f[j + k * ldf];
  }
  for (int i = 0; i < len; ++i) {
    double x[K];
    for (int k = 0; k < K; ++k) x[k] = b[k * ldb + i];
    for (int j = 0; j < 6; ++j) {
      double s = w[j][0] * x[0];
      for (int k = 1; k < K; ++k) s += w[j][k] * x[k];
      y[j * ldy + i] -= s;
    }
  }
}

/// Solve L y = b in place (b overwritten by y), L lower triangular n x n.
void solve_lower(const ConstMatMap& L, double* b);

/// X <- X L^{-T} in place for X (m x n): solves W L^T = X, blocked (gemm between blocks,
/// contiguous column axpys inside them).
void right_solve_lower_transpose(GemmWorkspace& ws, const ConstMatMap& L, MatMap X);

/// Lower triangle of C (n x n) += alpha * W W^T (W n x k), in column panels; the upper triangle is
/// not touched (mirror it with symmetrize_from_lower).
void rank_update_lower(GemmWorkspace& ws, MatMap C, const ConstMatMap& W, double alpha);

/// Diagonally pivoted Cholesky of a symmetric PSD n x n matrix A (n <= 512; only the lower triangle
/// is read; destroyed): P^T A P = L L^T with L n x rank. On return the lower part of the first `rank`
/// columns of A holds L, perm[k] is the original index of pivot k. Stops when the remaining diagonal
/// falls below rel_tol * max(diag(A)). Returns the rank.
int pivoted_cholesky(MatMap A, int* perm, double rel_tol);

/// Copies the lower triangle onto the upper one.
void symmetrize_from_lower(MatMap A);

}  // namespace plv::linalg
