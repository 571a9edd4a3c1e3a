# CPO and the Lagrangian baselines (TRPO-Lag, PPO-Lag) on SafetyCarGoal1-v0 at the most-used
# peer's published budget and limit for the navigation suite (1e7 steps = 500 iterations of 20,000, cost limit 25 on the reference's summed cost indicator;
# the environment's defaults in saferl).
#   saferl sweep experiments/navigation-car-goal1.yaml --seeds 1 --jobs 1
#   (--only cpo for the CPO row alone)
name: navigation-car-goal1
env: SafetyCarGoal1-v0
iterations: 500
runs:
  cpo: {algo: cpo, preset: paper}
  # the Lagrangian baselines at their defaults (docs/algorithms.md), the peer's published columns
  trpo_lag: {algo: trpo_lag}
  ppo_lag: {algo: ppo_lag}
