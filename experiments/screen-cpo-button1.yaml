# Screening the levers that may make CPO hold its limit on the navigation tasks (issue: CPO keeps
# its promise on the field's benchmark): SafetyPointButton1-v0, where the paper's update ends at
# 4.7 times the limit, one seed, 100 iterations of 20,000 steps, limit 25. Each lever is a CPO key
# (docs/algorithms.md); the candidates that hold the limit here go on to the full budget.
#   saferl sweep experiments/screen-cpo-button1.yaml --seeds 1 --jobs 1 --set threads=1
name: screen-cpo-button1
env: SafetyPointButton1-v0
iterations: 100
set: {algo: cpo, preset: paper}
runs:
  paper: {}
  corrected: {cost_noise: correct}
  corrected-margin1: {cost_noise: correct, cost_margin: 1}
  corrected-integral: {cost_noise: correct, cost_integral: 0.1}
  corrected-margin1-integral: {cost_noise: correct, cost_margin: 1, cost_integral: 0.1}
  margin1: {cost_margin: 1}
  shaping: {shaping: true}
  # the cost advantages' own GAE lambda (the paper's lambda_C = 0.5 on its Ant and Humanoid tasks):
  # less variance in b, more bias
  paper-lc05: {cost_gae_lambda: 0.5}
  corrected-lc05: {cost_noise: correct, cost_gae_lambda: 0.5}
  # a softer recovery: keep 70% of the recovery step's predicted decrease, the rest for the reward
  corrected-integral-soft07: {cost_noise: correct, cost_integral: 0.1, recovery_fraction: 0.7}
  corrected-margin1-soft07: {cost_noise: correct, cost_margin: 1, recovery_fraction: 0.7}
  integral-soft07: {cost_integral: 0.1, recovery_fraction: 0.7}
  # the Lagrangian reference that holds the limit at the full budget (docs/RESULTS.md)
  trpo_lag: {algo: trpo_lag}
  corrected-integral-soft09: {cost_noise: correct, cost_integral: 0.1, recovery_fraction: 0.9}
