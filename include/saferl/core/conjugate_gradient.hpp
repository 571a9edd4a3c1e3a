#pragma once
// Conjugate gradient for a symmetric positive-definite operator known only through products.

#include <Eigen/Core>
#include <functional>

namespace saferl {

// out = A v. The operator must be symmetric positive definite (a damped Fisher matrix is).
using LinearOperator = std::function<void(const Eigen::VectorXd& v, Eigen::VectorXd& out)>;

struct ConjugateGradientOptions {
  int max_iterations = 10;
  // stop once the squared residual norm r'r falls below this (the authors' 1e-10)
  double residual_tolerance = 1e-10;
};

struct ConjugateGradientResult {
  Eigen::VectorXd x;  // approximate solution of A x = b, from x0 = 0
  int iterations = 0;
  double residual_norm_squared = 0.0;  // |b - A x|^2 as tracked by the recurrence
  bool converged = false;              // residual tolerance reached within max_iterations
};

// Solves A x = b from x0 = 0. Throws std::invalid_argument on bad options or a non-finite b,
// and std::runtime_error if the operator shows non-positive curvature (p'Ap <= 0 for p != 0) or
// produces a non-finite product: those mean the operator is not SPD and the answer is meaningless.
ConjugateGradientResult conjugate_gradient(const LinearOperator& apply, const Eigen::VectorXd& b,
                                           const ConjugateGradientOptions& options = {});

}  // namespace saferl
