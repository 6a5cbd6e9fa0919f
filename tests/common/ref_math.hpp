#pragma once
// Dense reference math of the tests in dynamic-size Eigen, compiled once in plv_test_math
// (ref_math.cpp): each Eigen decomposition costs seconds of CPU to instantiate at -O3 (more under the
// sanitizers), once per test file that uses it, and fixed-size ones once per size too.
#include <Eigen/Core>

namespace plv::test {

/// Eigenvalues (ascending) of the symmetric matrix A (its lower triangle), Eigen's
/// SelfAdjointEigenSolver without eigenvectors.
Eigen::VectorXd symmetric_eigenvalues(const Eigen::MatrixXd& A);

/// A^-1 of the square matrix A (Eigen's inverse(): LU with partial pivoting).
Eigen::MatrixXd inverse(const Eigen::MatrixXd& A);

/// r^T S^-1 r for the symmetric positive definite S, by Cholesky (LLT).
double llt_quadratic_form(const Eigen::MatrixXd& S, const Eigen::VectorXd& r);

/// The full orthonormal factor Q (m x m) of the Householder QR of A (m x n).
Eigen::MatrixXd householder_q(const Eigen::MatrixXd& A);

/// The Householder QR of A (m x n) applied to b: R, the upper triangle of the factored A (m x n),
/// and Q^T b (m).
void householder_r_and_qtb(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, Eigen::MatrixXd& R,
                           Eigen::VectorXd& qtb);

}  // namespace plv::test
