// Allocation-free kernels against Eigen's reference implementations. (The measurement compression
// that uses them is checked in test_msckf_update.cpp.)
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <tuple>
#include <vector>

#include "plv/estimator/linalg/dense_kernels.hpp"
#include "plv/estimator/linalg/gemm.hpp"
#include "plv/sim/rng.hpp"

namespace plv {
namespace {

using linalg::Op;

Eigen::MatrixXd random_matrix(int r, int c, unsigned seed) {
  sim::Rng rng(seed);
  Eigen::MatrixXd m(r, c);
  for (int j = 0; j < c; ++j)
    for (int i = 0; i < r; ++i) m(i, j) = rng.normal();
  return m;
}

TEST(Gemm, MatchesEigenForAllTransposesAndBlockingBoundaries) {
  linalg::GemmWorkspace ws;
  // Sizes straddle the packing block sizes (kc = 128, mc = nc = 256).
  for (const auto& [m, n, k] : {std::tuple{7, 5, 3}, std::tuple{135, 120, 135}, std::tuple{300, 270, 260}}) {
    for (const bool ta : {false, true}) {
      for (const bool tb : {false, true}) {
        const Eigen::MatrixXd A = ta ? random_matrix(k, m, 1) : random_matrix(m, k, 1);
        const Eigen::MatrixXd B = tb ? random_matrix(n, k, 2) : random_matrix(k, n, 2);
        Eigen::MatrixXd C = random_matrix(m, n, 3);
        const Eigen::MatrixXd opA = ta ? Eigen::MatrixXd(A.transpose()) : A;
        const Eigen::MatrixXd opB = tb ? Eigen::MatrixXd(B.transpose()) : B;
        const Eigen::MatrixXd expected = 0.5 * C - 2.0 * opA * opB;
        linalg::gemm(ws, ta ? Op::kTranspose : Op::kNone, tb ? Op::kTranspose : Op::kNone, m, n, k, -2.0, A.data(),
                     static_cast<int>(A.rows()), B.data(), static_cast<int>(B.rows()), 0.5, C.data(), m);
        EXPECT_LT((C - expected).cwiseAbs().maxCoeff(), 1e-10 * k) << m << "x" << n << "x" << k << " " << ta << tb;
      }
    }
  }
}

TEST(DenseKernels, CholeskyAndSolves) {
  const int n = 75;  // spans several solve blocks
  const Eigen::MatrixXd M = random_matrix(n, n, 4);
  Eigen::MatrixXd S = M * M.transpose() + Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd S0 = S;
  ASSERT_TRUE(linalg::cholesky_lower(linalg::MatMap(S.data(), n, n, Eigen::OuterStride<>(n))));
  const Eigen::MatrixXd L = S.triangularView<Eigen::Lower>();
  EXPECT_LT((L * L.transpose() - S0).norm(), 1e-10 * S0.norm());
  Eigen::VectorXd b = random_matrix(n, 1, 5);
  const Eigen::VectorXd b0 = b;
  linalg::solve_lower(linalg::ConstMatMap(L.data(), n, n, Eigen::OuterStride<>(n)), b.data());
  EXPECT_LT((L * b - b0).norm(), 1e-10);
  Eigen::MatrixXd X = random_matrix(17, n, 6);
  const Eigen::MatrixXd X0 = X;
  linalg::GemmWorkspace ws;
  linalg::right_solve_lower_transpose(ws, linalg::ConstMatMap(L.data(), n, n, Eigen::OuterStride<>(n)),
                                      linalg::MatMap(X.data(), 17, n, Eigen::OuterStride<>(17)));
  EXPECT_LT((X * L.transpose() - X0).norm(), 1e-10 * X0.norm());
  // Lower-triangle rank update.
  Eigen::MatrixXd C = S0;
  const Eigen::MatrixXd Wr = random_matrix(n, 9, 11);
  linalg::rank_update_lower(ws, linalg::MatMap(C.data(), n, n, Eigen::OuterStride<>(n)),
                            linalg::ConstMatMap(Wr.data(), n, 9, Eigen::OuterStride<>(n)), -0.5);
  linalg::symmetrize_from_lower(linalg::MatMap(C.data(), n, n, Eigen::OuterStride<>(n)));
  EXPECT_LT((C - (S0 - 0.5 * Wr * Wr.transpose())).norm(), 1e-10 * S0.norm());
  Eigen::MatrixXd notpd = -Eigen::MatrixXd::Identity(3, 3);
  EXPECT_FALSE(linalg::cholesky_lower(linalg::MatMap(notpd.data(), 3, 3, Eigen::OuterStride<>(3))));
}

TEST(DenseKernels, PivotedCholeskyFindsTheRank) {
  const int n = 30, rank = 22;
  const Eigen::MatrixXd H = random_matrix(rank, n, 7);
  Eigen::MatrixXd A = H.transpose() * H;
  const Eigen::MatrixXd A0 = A;
  std::vector<int> perm(n);
  const int r = linalg::pivoted_cholesky(linalg::MatMap(A.data(), n, n, Eigen::OuterStride<>(n)), perm.data(), 1e-12);
  EXPECT_EQ(r, rank);
  Eigen::MatrixXd Hc = Eigen::MatrixXd::Zero(r, n);
  for (int k = 0; k < r; ++k)
    for (int i = k; i < n; ++i) Hc(k, perm[i]) = A(i, k);
  EXPECT_LT((Hc.transpose() * Hc - A0).norm(), 1e-9 * A0.norm());
}

}  // namespace
}  // namespace plv
