# SafetyPointGoal1-v0 at the most-used peer's published budget and limit (1e7 steps = 500 iterations of
# 20,000, cost limit 25; the environment's defaults in saferl): CPO and the Lagrangian baselines,
# and CPO with its cost model's sampling noise removed (cost_noise: correct, docs/training.md; at
# 100 iterations it took the C-return from ~51 to ~29: ablation-cost-noise-point-goal1.yaml).
#   saferl sweep experiments/navigation-point-goal1.yaml --seeds 1 --jobs 1
name: navigation-point-goal1
env: SafetyPointGoal1-v0
iterations: 500
runs:
  cpo: {algo: cpo, preset: paper}
  trpo_lag: {algo: trpo_lag}
  ppo_lag: {algo: ppo_lag}
  cpo-noise-corrected: {algo: cpo, preset: paper, cost_noise: correct}
