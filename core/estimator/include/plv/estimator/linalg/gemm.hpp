#pragma once
// Allocation-free dense matrix products for the filter's large blocks.
//
// Eigen's own large products allocate their packing buffers on the heap (or with alloca, up to
// EIGEN_STACK_ALLOCATION_LIMIT = 128 KiB, on the stack). The filter must neither allocate after
// construction nor use large stack temporaries, so every product bigger than a few dozen rows goes
// through gemm() below: Eigen's GEBP kernel with packing buffers owned by a GemmWorkspace that the
// filter allocates once, at construction.
#include <Eigen/Core>
#include <cstddef>
#include <memory>

namespace plv::linalg {

enum class Op { kNone, kTranspose };

using MatMap = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
using ConstMatMap = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;

/// Packing buffers for gemm(). Blocks of at most kKc (depth) x kMc (rows) of the left factor and
/// kKc x kNc of the right factor are packed; larger products loop over blocks.
class GemmWorkspace {
 public:
  static constexpr int kKc = 128;
  static constexpr int kMc = 256;
  static constexpr int kNc = 256;

  GemmWorkspace();
  double* block_a() { return block_a_.get(); }
  double* block_b() { return block_b_.get(); }

 private:
  struct Free {
    void operator()(double* p) const;
  };
  std::unique_ptr<double[], Free> block_a_;
  std::unique_ptr<double[], Free> block_b_;
};

/// C = beta * C + alpha * op(A) * op(B), all column-major with leading dimensions lda, ldb, ldc.
/// op(A) is m x k, op(B) is k x n, C is m x n. Never allocates.
void gemm(GemmWorkspace& ws, Op op_a, Op op_b, int m, int n, int k, double alpha, const double* A, int lda,
          const double* B, int ldb, double beta, double* C, int ldc);

/// Convenience overload on column-major Eigen blocks or maps (anything with data() and outerStride()).
template <typename DA, typename DB, typename DC>
void gemm(GemmWorkspace& ws, Op op_a, Op op_b, double alpha, const DA& A, const DB& B, double beta, DC&& C) {
  const int k = static_cast<int>(op_a == Op::kNone ? A.cols() : A.rows());
  gemm(ws, op_a, op_b, static_cast<int>(C.rows()), static_cast<int>(C.cols()), k, alpha, A.data(),
       static_cast<int>(A.outerStride()), B.data(), static_cast<int>(B.outerStride()), beta, C.data(),
       static_cast<int>(C.outerStride()));
}

}  // namespace plv::linalg
