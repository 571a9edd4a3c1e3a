#include "saferl/core/line_search.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace saferl {

LineSearchResult backtracking_line_search(const Eigen::VectorXd& theta_k,
                                          const Eigen::VectorXd& full_step,
                                          const LineSearchAcceptance& accept,
                                          Eigen::VectorXd& theta_out,
                                          const LineSearchOptions& options) {
  if (!(options.ratio > 0.0 && options.ratio < 1.0))
    throw std::invalid_argument("line search: ratio must be in (0, 1), got " +
                                std::to_string(options.ratio));
  if (options.max_steps < 1)
    throw std::invalid_argument("line search: max_steps must be >= 1, got " +
                                std::to_string(options.max_steps));
  if (theta_k.size() != full_step.size())
    throw std::invalid_argument("line search: step has size " + std::to_string(full_step.size()) +
                                " but parameters have size " + std::to_string(theta_k.size()));
  LineSearchResult result;
  if (!full_step.allFinite()) {
    // a NaN step can never be accepted; say so instead of evaluating it
    theta_out = theta_k;
    return result;
  }
  Eigen::VectorXd candidate(theta_k.size());
  double fraction = 1.0;
  for (int k = 0; k < options.max_steps; ++k, fraction *= options.ratio) {
    candidate = theta_k + fraction * full_step;
    ++result.steps_tried;
    if (accept(candidate, fraction)) {
      result.accepted = true;
      result.fraction = fraction;
      theta_out = candidate;
      return result;
    }
  }
  theta_out = theta_k;
  return result;
}

}  // namespace saferl
