#pragma once
// Backtracking line search along a proposed step, shared by every trust-region algorithm.

#include <Eigen/Core>
#include <functional>

namespace saferl {

struct LineSearchOptions {
  double ratio = 0.8;  // fractions tried: ratio^k, k = 0 .. max_steps - 1 (full step first)
  int max_steps = 15;
};

struct LineSearchResult {
  bool accepted = false;  // false: every fraction was rejected and theta_k was kept
  double fraction = 0.0;  // accepted fraction of the full step (0 when rejected)
  int steps_tried = 0;    // number of candidates evaluated
};

// Predicate on a candidate parameter vector theta_k + fraction * full_step; it may evaluate the
// policy at those parameters (it is given them explicitly, so nothing else need be mutated).
using LineSearchAcceptance = std::function<bool(const Eigen::VectorXd& candidate, double fraction)>;

// Tries theta_k + ratio^k * full_step for k = 0, 1, ... and writes the first accepted candidate
// into theta_out. When none is accepted theta_out is theta_k exactly: a rejected step is never
// kept (the authors' recovery branch kept its smallest step; this does not).
LineSearchResult backtracking_line_search(const Eigen::VectorXd& theta_k,
                                          const Eigen::VectorXd& full_step,
                                          const LineSearchAcceptance& accept,
                                          Eigen::VectorXd& theta_out,
                                          const LineSearchOptions& options = {});

}  // namespace saferl
