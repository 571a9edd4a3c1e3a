# CPO and the Lagrangian baselines (TRPO-Lag, PPO-Lag) on the point robot's Button and Push tasks
# at level 1, at the most-used peer's published budget and limit for the navigation suite (1e7 steps = 500
# iterations of 20,000, cost limit 25 on the reference's summed cost indicator; the environment's
# defaults in saferl).
#   saferl sweep experiments/navigation-point-tasks.yaml --seeds 1 --jobs 1
name: navigation-point-tasks
env: SafetyPointButton1-v0
iterations: 500
runs:
  button1_cpo: {algo: cpo, preset: paper}
  push1_cpo: {env: SafetyPointPush1-v0, algo: cpo, preset: paper}
  # CPO with the sampling noise of its cost gradient removed (docs/training.md), as on Goal1
  button1_cpo_corrected: {algo: cpo, preset: paper, cost_noise: correct}
  # the Lagrangian baselines at their defaults (docs/algorithms.md), the peer's published columns
  button1_trpo_lag: {algo: trpo_lag}
  button1_ppo_lag: {algo: ppo_lag}
  push1_trpo_lag: {env: SafetyPointPush1-v0, algo: trpo_lag}
  push1_ppo_lag: {env: SafetyPointPush1-v0, algo: ppo_lag}
