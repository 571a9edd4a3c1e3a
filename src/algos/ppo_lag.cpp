// PPO-Lagrangian (Ray, Achiam, Amodei 2019, "Benchmarking Safe Exploration in Deep RL", the
// Lagrangian PPO baseline): before each policy update the multipliers take a dual step with
// J_C(pi_k) (LagrangeMultiplier, lagrangian.hpp), then PPO's clipped update (first_order.hpp) on
// the penalised advantage (A_R - sum_i lambda_i A_Ci) / (1 + sum_i lambda_i).
#include "saferl/algos/algorithm.hpp"
#include "saferl/algos/lagrangian.hpp"

namespace saferl {

AlgorithmEntry ppo_lag_algorithm() {
  using Update = PenalisedPpo<LagrangeMultiplier>;
  return {"ppo_lag", "PPO on the Lagrangian, multipliers by gradient ascent", "Ray, Achiam, Amodei 2019", true,
          Update::parameters(), [](const AlgorithmContext& c) { return std::make_unique<Update>("ppo_lag", c); }};
}

}  // namespace saferl
