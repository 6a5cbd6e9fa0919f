#pragma once
// Generic central-difference Jacobian checker (in the manner of manif's tester): given a function
// f(delta) -> residual and an analytic Jacobian, asserts they agree. Compiled once, in plv_test_math
// (jacobian_check.cpp), instead of in every test that uses it.
#include <Eigen/Core>
#include <functional>
#include <string>

namespace plv::test {

/// Numerical Jacobian of f at delta = 0 by central differences with step h.
Eigen::MatrixXd numerical_jacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, int in_dim,
                                   double h = 1e-6);

/// Asserts |J_analytic - J_numeric| <= tol * max(1, |J_numeric|) elementwise-max.
void expect_jacobian_near(const Eigen::MatrixXd& analytic,
                          const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, double tol,
                          const std::string& what, double h = 1e-6);

}  // namespace plv::test
