// PID Lagrangian TRPO (Stooke, Achiam, Abbeel 2020, "Responsive Safety in Reinforcement Learning
// by PID Lagrangian Methods", Algorithm 2 with a trust-region policy step): the multipliers from
// the PID controller on J_C(pi_k) - d (PidLagrangeMultiplier, lagrangian.hpp; its gains at the
// most-used peer's TRPOPID defaults, the same as cppo_pid's), then TRPO's step on the penalised
// advantage (A_R - sum_i lambda_i A_Ci) / (1 + sum_i lambda_i). TRPO-Lag with the integral-only
// dual ascent replaced by the controller.
#include "saferl/algos/algorithm.hpp"
#include "saferl/algos/lagrangian.hpp"

namespace saferl {

AlgorithmEntry trpo_pid_algorithm() {
  using Update = PenalisedTrpo<PidLagrangeMultiplier>;
  return {"trpo_pid", "TRPO on the Lagrangian, multipliers by a PID controller", "Stooke, Achiam, Abbeel 2020", true,
          Update::parameters(), [](const AlgorithmContext& c) { return std::make_unique<Update>("trpo_pid", c); }};
}

}  // namespace saferl
