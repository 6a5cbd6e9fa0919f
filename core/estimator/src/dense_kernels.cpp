#include "plv/estimator/linalg/dense_kernels.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace plv::linalg {

namespace {
constexpr int kTrsmBlock = 32;
}  // namespace

namespace {

/// y[0..len) -= f0 x0 + f1 x1 + f2 x2 + f3 x3 (distinct columns: restrict lets the loop vectorise
/// without run-time overlap checks).
inline void sub4(double* __restrict y, const double* __restrict x0, const double* __restrict x1,
                 const double* __restrict x2, const double* __restrict x3, double f0, double f1, double f2, double f3,
                 int len) {
  for (int i = 0; i < len; ++i) y[i] -= f0 * x0[i] + f1 * x1[i] + f2 * x2[i] + f3 * x3[i];
}

inline void sub1(double* __restrict y, const double* __restrict x, double f, int len) {
  for (int i = 0; i < len; ++i) y[i] -= f * x[i];
}

/// Two target columns at once: ya[i] -= sum_k fa[k ld] x_k[i], yb[i] -= sum_k fb[k ld] x_k[i] over
/// C source columns x_k = x0 + k ld (each source value is loaded once for both targets).
template <int C>
inline void subcx2(double* __restrict ya, double* __restrict yb, const double* __restrict x0, std::ptrdiff_t ld,
                   const double* fa, const double* fb, int len) {
  double a[C], b[C];
  for (int k = 0; k < C; ++k) {
    a[k] = fa[k * ld];
    b[k] = fb[k * ld];
  }
  for (int i = 0; i < len; ++i) {
    double sa = a[0] * x0[i], sb = b[0] * x0[i];
    for (int k = 1; k < C; ++k) {
      const double v = x0[k * ld + i];
      sa += a[k] * v;
      sb += b[k] * v;
    }
    ya[i] -= sa;
    yb[i] -= sb;
  }
}

/// Scales column j below its pivot after the pivot check; false if the pivot is not positive.
inline bool finish_column(double* cj, int j, int rows) {
  const double d = cj[j];
  if (!(d > 0.0) || !std::isfinite(d)) return false;
  const double l = std::sqrt(d);
  cj[j] = l;
  const double inv = 1.0 / l;
  for (int i = j + 1; i < rows; ++i) cj[i] *= inv;
  return true;
}

/// Column j of the left-looking factorisation alone: all earlier columns' contributions to its
/// rows j..rows-1, four at a time, then the pivot.
inline bool single_column(double* a, std::ptrdiff_t ld, int j, int rows) {
  double* cj = a + j * ld;
  const int len = rows - j;
  int k = 0;
  for (; k + 4 <= j; k += 4) {
    const double* c0 = a + k * ld;
    const double* c1 = c0 + ld;
    const double* c2 = c1 + ld;
    const double* c3 = c2 + ld;
    sub4(cj + j, c0 + j, c1 + j, c2 + j, c3 + j, c0[j], c1[j], c2[j], c3[j], len);
  }
  for (; k < j; ++k) {
    const double* ck = a + k * ld;
    sub1(cj + j, ck + j, ck[j], len);
  }
  return finish_column(cj, j, rows);
}

}  // namespace

bool cholesky_lower_bordered(double* a, std::ptrdiff_t ld, int n, int rows) {
  // Left-looking (a column gets all earlier columns' contributions at once, then is scaled), two
  // columns j, j+1 at a time: each pass over the earlier columns' tails (rows j+1.., eight columns
  // per pass) updates both, so a source value is loaded once per two targets and a target once
  // per eight sources. Row j of column j (the pivot) is a separate dot product; column j+1 then
  // takes column j's contribution. The rows below n ride along, which applies L^-1 to the border.
  int j = 0;
  for (; j + 2 <= n; j += 2) {
    double* ca = a + j * ld;
    double* cb = ca + ld;
    const int r0 = j + 1;
    const int len = rows - r0;
    // The pivot row j of column j; then rows j+1.. of both columns. Row j of the earlier
    // columns holds column j's multipliers, row j+1 column j+1's.
    for (int k = 0; k < j; ++k) ca[j] -= a[k * ld + j] * a[k * ld + j];
    int k = 0;
    for (; k + 8 <= j; k += 8) subcx2<8>(ca + r0, cb + r0, a + k * ld + r0, ld, a + k * ld + j, a + k * ld + r0, len);
    for (; k + 4 <= j; k += 4) subcx2<4>(ca + r0, cb + r0, a + k * ld + r0, ld, a + k * ld + j, a + k * ld + r0, len);
    for (; k < j; ++k) subcx2<1>(ca + r0, cb + r0, a + k * ld + r0, ld, a + k * ld + j, a + k * ld + r0, len);
    if (!finish_column(ca, j, rows)) return false;
    sub1(cb + r0, ca + r0, ca[r0], len);
    if (!finish_column(cb, r0, rows)) return false;
  }
  return j == n || single_column(a, ld, j, rows);
}

bool cholesky_lower(MatMap A) {
  const int n = static_cast<int>(A.rows());
  return cholesky_lower_bordered(A.data(), A.outerStride(), n, n);
}

void solve_lower(const ConstMatMap& L, double* b) {
  const int n = static_cast<int>(L.rows());
  const std::ptrdiff_t ld = L.outerStride();
  const double* l = L.data();
  for (int k = 0; k < n; ++k) {
    const double* ck = l + k * ld;
    const double yk = b[k] / ck[k];
    b[k] = yk;
    for (int i = k + 1; i < n; ++i) b[i] -= yk * ck[i];
  }
}

void right_solve_lower_transpose(GemmWorkspace& ws, const ConstMatMap& L, MatMap X) {
  // W L^T = X, column j of W: (X_j - sum_{k<j} W_k L(j,k)) / L(j,j). Blocked: the coupling to
  // earlier blocks is one gemm per block, the rest contiguous column axpys.
  const int n = static_cast<int>(L.rows());
  const int m = static_cast<int>(X.rows());
  for (int j0 = 0; j0 < n; j0 += kTrsmBlock) {
    const int nb = std::min(kTrsmBlock, n - j0);
    if (j0 > 0) {
      gemm(ws, Op::kNone, Op::kTranspose, m, nb, j0, -1.0, X.data(), static_cast<int>(X.outerStride()), L.data() + j0,
           static_cast<int>(L.outerStride()), 1.0, X.data() + static_cast<std::ptrdiff_t>(j0) * X.outerStride(),
           static_cast<int>(X.outerStride()));
    }
    for (int j = j0; j < j0 + nb; ++j) {
      for (int k = j0; k < j; ++k) {
        const double ljk = L(j, k);
        if (ljk != 0.0) X.col(j) -= ljk * X.col(k);
      }
      X.col(j) /= L(j, j);
    }
  }
}

int pivoted_cholesky(MatMap A, int* perm, double rel_tol) {
  // Left-looking, lower storage, diagonal pivoting (the LAPACK dpstf2 scheme): the running squared
  // norms of the computed rows give each candidate's remaining diagonal; only the lower triangle is
  // read or written, and every inner operation is a contiguous column axpy.
  const Eigen::Index n = A.rows();
  constexpr Eigen::Index kMax = 512;
  if (n > kMax) return -1;
  double work[kMax];
  double max_diag = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    perm[i] = static_cast<int>(i);
    work[i] = 0.0;
    max_diag = std::max(max_diag, A(i, i));
  }
  if (!(max_diag > 0.0)) return 0;
  const double tol = rel_tol * max_diag;
  for (Eigen::Index j = 0; j < n; ++j) {
    Eigen::Index p = j;
    double best = -1.0;
    for (Eigen::Index i = j; i < n; ++i) {
      if (j > 0) work[i] += A(i, j - 1) * A(i, j - 1);
      const double d = A(i, i) - work[i];
      if (d > best) {
        best = d;
        p = i;
      }
    }
    if (!(best > tol)) return static_cast<int>(j);
    if (p != j) {
      // Symmetric interchange of j and p in lower storage.
      A(p, p) = A(j, j);
      for (Eigen::Index k = 0; k < j; ++k) std::swap(A(j, k), A(p, k));
      for (Eigen::Index k = j + 1; k < p; ++k) std::swap(A(k, j), A(p, k));
      for (Eigen::Index k = p + 1; k < n; ++k) std::swap(A(k, j), A(k, p));
      std::swap(work[j], work[p]);
      std::swap(perm[j], perm[p]);
    }
    const double ajj = std::sqrt(best);
    A(j, j) = ajj;
    const Eigen::Index m = n - j - 1;
    if (m == 0) return static_cast<int>(n);
    const std::ptrdiff_t ld = A.outerStride();
    const Eigen::Index r0 = j + 1;
    double* cj = A.data() + j * ld + r0;
    const int len = static_cast<int>(m);
    Eigen::Index k = 0;
    for (; k + 4 <= j; k += 4) {
      const double* c0 = A.data() + k * ld;
      const double* c1 = c0 + ld;
      const double* c2 = c1 + ld;
      const double* c3 = c2 + ld;
      sub4(cj, c0 + r0, c1 + r0, c2 + r0, c3 + r0, c0[j], c1[j], c2[j], c3[j], len);
    }
    for (; k < j; ++k) {
      const double* ck = A.data() + k * ld;
      sub1(cj, ck + r0, ck[j], len);
    }
    A.col(j).tail(m) /= ajj;
  }
  return static_cast<int>(n);
}

void rank_update_lower(GemmWorkspace& ws, MatMap C, const ConstMatMap& W, double alpha) {
  const int n = static_cast<int>(C.rows());
  const int k = static_cast<int>(W.cols());
  const int ldw = static_cast<int>(W.outerStride());
  const int ldc = static_cast<int>(C.outerStride());
  for (int j0 = 0; j0 < n; j0 += kTrsmBlock) {
    const int nb = std::min(kTrsmBlock, n - j0);
    gemm(ws, Op::kNone, Op::kTranspose, n - j0, nb, k, alpha, W.data() + j0, ldw, W.data() + j0, ldw, 1.0,
         C.data() + static_cast<std::ptrdiff_t>(j0) * ldc + j0, ldc);
  }
}

void symmetrize_from_lower(MatMap A) {
  const Eigen::Index n = A.rows();
  for (Eigen::Index j = 1; j < n; ++j) A.col(j).head(j) = A.row(j).head(j).transpose();
}

}  // namespace plv::linalg
