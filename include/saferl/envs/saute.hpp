#pragma once
// Saute RL (Sootla, Cowen-Rivers, Jafferjee, Wang, Mguni, Wang, Bou-Ammar 2022): the safety
// budget as part of the state. The wrapped environment's observation gains one entry per cost,
// the remaining budget z_i (1 at reset), which each step updates as
//   z_i <- (z_i - c_i / B_i) / gamma_s,
// and the reward becomes `unsafe_reward` on every step after which some z_i <= 0. An
// unconstrained method on the wrapped task then learns to keep its budget (their Theorem 1), and
// any constrained method sees the budget too. B_i is the cost limit d_i, scaled (as the peer
// does by default) to d_i (1 - gamma_s^T) / ((1 - gamma_s) T) for the episode length T, so that
// the discounted budget matches the undiscounted limit. The costs pass through unchanged; the
// task's own reward is kept in StepOutcome::task_reward for the logs.
#include <memory>
#include <vector>

#include "saferl/envs/env.hpp"

namespace saferl {

struct SauteOptions {
  std::vector<double> limits;     // d_i, one per cost
  double gamma = 0.9997;          // gamma_s
  double unsafe_reward = -0.1;
  bool scale_budget = true;
};

// the budgets B_i the wrapper uses for an environment's episode length
std::vector<double> saute_budgets(const SauteOptions& options, int max_episode_steps);
// the wrapped spec: the observation size plus one per cost, the name "NAME+saute"
EnvSpec saute_spec(const EnvSpec& inner);
// throws std::invalid_argument when the limits do not match the costs, or a limit is not > 0
std::unique_ptr<Env> make_saute(std::unique_ptr<Env> inner, const SauteOptions& options);

}  // namespace saferl
