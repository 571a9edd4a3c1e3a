// TRPO-Lagrangian (Ray, Achiam, Amodei 2019): the multipliers' dual step with J_C(pi_k)
// (lagrangian.hpp), then TRPO's step (natural gradient, line search: KL <= delta, the surrogate
// improves) on the penalised advantage (A_R - sum_i lambda_i A_Ci) / (1 + sum_i lambda_i). The
// most-used peer's TRPO-Lag; PDO is the CPO paper's form of the same idea (its own units, its
// dual step after the update).
#include "saferl/algos/algorithm.hpp"
#include "saferl/algos/lagrangian.hpp"

namespace saferl {

AlgorithmEntry trpo_lag_algorithm() {
  using Update = PenalisedTrpo<LagrangeMultiplier>;
  return {"trpo_lag", "TRPO on the Lagrangian, multipliers by gradient ascent", "Ray, Achiam, Amodei 2019", true,
          Update::parameters(), [](const AlgorithmContext& c) { return std::make_unique<Update>("trpo_lag", c); }};
}

}  // namespace saferl
