#include "saferl/core/conjugate_gradient.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace saferl {

ConjugateGradientResult conjugate_gradient(const LinearOperator& apply, const Eigen::VectorXd& b,
                                           const ConjugateGradientOptions& options) {
  if (options.max_iterations < 1)
    throw std::invalid_argument("conjugate_gradient: max_iterations must be >= 1, got " +
                                std::to_string(options.max_iterations));
  if (!(options.residual_tolerance >= 0.0))
    throw std::invalid_argument("conjugate_gradient: residual_tolerance must be >= 0");
  if (!b.allFinite()) throw std::invalid_argument("conjugate_gradient: right-hand side is not finite");

  ConjugateGradientResult result;
  result.x = Eigen::VectorXd::Zero(b.size());
  Eigen::VectorXd r = b;  // residual b - A x with x0 = 0
  Eigen::VectorXd p = r;
  Eigen::VectorXd Ap(b.size());
  double rr = r.squaredNorm();
  result.residual_norm_squared = rr;
  if (rr <= options.residual_tolerance) {
    result.converged = true;
    return result;
  }
  for (int k = 0; k < options.max_iterations; ++k) {
    apply(p, Ap);
    if (Ap.size() != b.size())
      throw std::runtime_error("conjugate_gradient: operator returned a vector of size " +
                               std::to_string(Ap.size()) + ", expected " + std::to_string(b.size()));
    const double curvature = p.dot(Ap);
    if (!std::isfinite(curvature))
      throw std::runtime_error("conjugate_gradient: operator produced a non-finite product");
    if (curvature <= 0.0)
      throw std::runtime_error(
          "conjugate_gradient: operator is not positive definite (p'Ap = " +
          std::to_string(curvature) + "); add damping to the Fisher-vector product");
    const double alpha = rr / curvature;
    result.x.noalias() += alpha * p;
    r.noalias() -= alpha * Ap;
    const double rr_next = r.squaredNorm();
    result.iterations = k + 1;
    result.residual_norm_squared = rr_next;
    if (rr_next <= options.residual_tolerance) {
      result.converged = true;
      break;
    }
    p = r + (rr_next / rr) * p;
    rr = rr_next;
  }
  return result;
}

}  // namespace saferl
