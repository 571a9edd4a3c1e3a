#pragma once
// Generalised advantage estimation (Schulman et al., 2016) over a Batch.

#include <Eigen/Core>

#include "saferl/rl/sampler.hpp"

namespace saferl {

struct Advantages {
  Eigen::VectorXd advantages;  // A_t
  Eigen::VectorXd returns;     // A_t + V(s_t): the value function's targets
};

// GAE(gamma, lambda) of the signal (one entry per batch column) with value estimates `values`
// (V(s_t) per column) and `bootstrap_values` (V of the observation after each cut step, indexed
// by Batch::bootstrap_index). Terminal steps have no future; cut steps (time limit, end of the
// batch) bootstrap from V of the next observation, instead of being treated as terminal as the
// authors' code did. With time_limit_is_terminal, an episode's end at the time limit has no future
// either (the finite episode's signal, as the authors' code treated it); a copy's share that ends
// mid-episode still bootstraps.
Advantages generalized_advantages(const Batch& batch, const Eigen::Ref<const Eigen::VectorXd>& signal,
                                  const Eigen::Ref<const Eigen::VectorXd>& values,
                                  const Eigen::Ref<const Eigen::VectorXd>& bootstrap_values,
                                  double gamma, double lambda, bool time_limit_is_terminal = false);

}  // namespace saferl
