# Beyond the paper: CPO on SafetyPointGoal1-v0 (saferl's Safety-Gymnasium defaults, as in
# navigation-point-goal1.yaml) with the cost model's sampling noise estimated (the paper's steps,
# bit for bit, with the optimism of each predicted cost change recorded) and corrected
# (docs/training.md). 100 iterations (2e6 steps): the full-budget run's cost overshoot (C-return
# ~50 against 25) is there from iteration 25 on.
#   saferl sweep experiments/ablation-cost-noise-point-goal1.yaml --seeds 1 --jobs 1
name: ablation-cost-noise-point-goal1
env: SafetyPointGoal1-v0
iterations: 100
set: {algo: cpo, preset: paper}
runs:
  cpo-estimate: {cost_noise: estimate}
  cpo-corrected: {cost_noise: correct}
