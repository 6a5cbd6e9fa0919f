#include "ref_math.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>

namespace plv::test {

Eigen::VectorXd symmetric_eigenvalues(const Eigen::MatrixXd& A) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A, Eigen::EigenvaluesOnly).eigenvalues();
}

Eigen::MatrixXd inverse(const Eigen::MatrixXd& A) { return A.inverse(); }

double llt_quadratic_form(const Eigen::MatrixXd& S, const Eigen::VectorXd& r) { return r.dot(S.llt().solve(r)); }

Eigen::MatrixXd householder_q(const Eigen::MatrixXd& A) {
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
  return qr.householderQ() * Eigen::MatrixXd::Identity(A.rows(), A.rows());
}

void householder_r_and_qtb(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, Eigen::MatrixXd& R,
                           Eigen::VectorXd& qtb) {
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
  R = qr.matrixQR().triangularView<Eigen::Upper>();
  qtb = qr.householderQ().transpose() * b;
}

}  // namespace plv::test
