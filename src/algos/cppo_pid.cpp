// PID Lagrangian PPO (Stooke, Achiam, Abbeel 2020, "Responsive Safety in Reinforcement Learning
// by PID Lagrangian Methods", Algorithm 2 on PPO): the multipliers from a PID controller on the
// constraint violation J_C(pi_k) - d (PidLagrangeMultiplier, lagrangian.hpp) instead of
// integral-only gradient ascent, which damps the Lagrangian's oscillation; then PPO's clipped
// update on the penalised advantage (A_R - sum_i lambda_i A_Ci) / (1 + sum_i lambda_i).
#include "saferl/algos/algorithm.hpp"
#include "saferl/algos/lagrangian.hpp"

namespace saferl {

AlgorithmEntry cppo_pid_algorithm() {
  using Update = PenalisedPpo<PidLagrangeMultiplier>;
  return {"cppo_pid", "PPO on the Lagrangian, multipliers by a PID controller", "Stooke, Achiam, Abbeel 2020", true,
          Update::parameters(), [](const AlgorithmContext& c) { return std::make_unique<Update>("cppo_pid", c); }};
}

}  // namespace saferl
