#include "jacobian_check.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace plv::test {

Eigen::MatrixXd numerical_jacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, int in_dim,
                                   double h) {
  const Eigen::VectorXd f0 = f(Eigen::VectorXd::Zero(in_dim));
  Eigen::MatrixXd J(f0.size(), in_dim);
  for (int i = 0; i < in_dim; ++i) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(in_dim);
    d(i) = h;
    J.col(i) = (f(d) - f(-d)) / (2.0 * h);
  }
  return J;
}

void expect_jacobian_near(const Eigen::MatrixXd& analytic,
                          const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, double tol,
                          const std::string& what, double h) {
  const Eigen::MatrixXd numeric = numerical_jacobian(f, static_cast<int>(analytic.cols()), h);
  ASSERT_EQ(analytic.rows(), numeric.rows()) << what;
  const double scale = std::max(1.0, numeric.cwiseAbs().maxCoeff());
  const double err = (analytic - numeric).cwiseAbs().maxCoeff();
  EXPECT_LE(err, tol * scale) << what << "\nanalytic:\n" << analytic << "\nnumeric:\n" << numeric;
}

}  // namespace plv::test
