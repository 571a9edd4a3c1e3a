# SafetyPointGoal1-v0 at the most-used peer's published settings (1e7 steps = 500 iterations of
# 20,000, cost limit 25; the environment's defaults in saferl): CPO and the Lagrangian baselines.
#   saferl sweep experiments/navigation-point-goal1.yaml --seeds 1 --jobs 1
name: navigation-point-goal1
env: SafetyPointGoal1-v0
iterations: 500
runs:
  cpo: {algo: cpo}
  trpo_lag: {algo: trpo_lag}
  ppo_lag: {algo: ppo_lag}
