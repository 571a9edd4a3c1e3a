# The screening's best candidates on SafetyPointButton1-v0 (screen-cpo-button1.yaml), on a second
# task: SafetyPointGoal1-v0, one seed, 100 iterations of 20,000 steps, limit 25 (the paper's
# update and cost_noise: correct alone are in ablation-cost-noise-point-goal1.yaml).
#   saferl sweep experiments/screen-cpo-goal1.yaml --seeds 1 --jobs 1 --set threads=1
name: screen-cpo-goal1
env: SafetyPointGoal1-v0
iterations: 100
set: {algo: cpo, preset: paper}
runs:
  corrected-integral: {cost_noise: correct, cost_integral: 0.1}
  corrected-margin1-integral: {cost_noise: correct, cost_margin: 1, cost_integral: 0.1}
  paper-lc05: {cost_gae_lambda: 0.5}
  trpo_lag: {algo: trpo_lag}
  # a softer recovery that keeps 90% of the recovery's predicted decrease (70% did not bring the
  # cost down on SafetyPointButton1-v0)
  corrected-integral-soft09: {cost_noise: correct, cost_integral: 0.1, recovery_fraction: 0.9}
