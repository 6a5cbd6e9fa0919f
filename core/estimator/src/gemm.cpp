#include "plv/estimator/linalg/gemm.hpp"

#include <Eigen/Core>
#include <cstdlib>
#include <new>

namespace plv::linalg {
namespace {

using Index = Eigen::Index;

/// A level-3 blocking whose packing buffers are given, so Eigen's GEMM never allocates.
class GivenBlocking : public Eigen::internal::level3_blocking<double, double> {
 public:
  GivenBlocking(double* a, double* b) {
    m_blockA = a;
    m_blockB = b;
    m_mc = GemmWorkspace::kMc;
    m_nc = GemmWorkspace::kNc;
    m_kc = GemmWorkspace::kKc;
  }
};

double* aligned_alloc_doubles(std::size_t n) {
  void* p = std::aligned_alloc(64, ((n * sizeof(double) + 63) / 64) * 64);
  if (p == nullptr) throw std::bad_alloc();
  return static_cast<double*>(p);
}

template <int OrderA, int OrderB>
void run(int m, int n, int k, double alpha, const double* A, int lda, const double* B, int ldb, double* C, int ldc,
         GivenBlocking& blocking) {
  Eigen::internal::general_matrix_matrix_product<Index, double, OrderA, false, double, OrderB, false, Eigen::ColMajor,
                                                 1>::run(m, n, k, A, lda, B, ldb, C, 1, ldc, alpha, blocking, nullptr);
}

}  // namespace

void GemmWorkspace::Free::operator()(double* p) const { std::free(p); }

GemmWorkspace::GemmWorkspace()
    : block_a_(aligned_alloc_doubles(static_cast<std::size_t>(kKc) * kMc)),
      block_b_(aligned_alloc_doubles(static_cast<std::size_t>(kKc) * kNc)) {}

void gemm(GemmWorkspace& ws, Op op_a, Op op_b, int m, int n, int k, double alpha, const double* A, int lda,
          const double* B, int ldb, double beta, double* C, int ldc) {
  if (m <= 0 || n <= 0) return;
  MatMap Cm(C, m, n, Eigen::OuterStride<>(ldc));
  if (beta == 0.0) {
    Cm.setZero();
  } else if (beta != 1.0) {
    Cm *= beta;
  }
  if (k <= 0 || alpha == 0.0) return;
  GivenBlocking blocking(ws.block_a(), ws.block_b());
  // A transposed column-major operand is the same memory read as row-major.
  const bool ta = op_a == Op::kTranspose;
  const bool tb = op_b == Op::kTranspose;
  if (!ta && !tb) {
    run<Eigen::ColMajor, Eigen::ColMajor>(m, n, k, alpha, A, lda, B, ldb, C, ldc, blocking);
  } else if (ta && !tb) {
    run<Eigen::RowMajor, Eigen::ColMajor>(m, n, k, alpha, A, lda, B, ldb, C, ldc, blocking);
  } else if (!ta && tb) {
    run<Eigen::ColMajor, Eigen::RowMajor>(m, n, k, alpha, A, lda, B, ldb, C, ldc, blocking);
  } else {
    run<Eigen::RowMajor, Eigen::RowMajor>(m, n, k, alpha, A, lda, B, ldb, C, ldc, blocking);
  }
}

}  // namespace plv::linalg
