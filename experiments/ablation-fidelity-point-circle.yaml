# Which of the fidelity changes lowers shaped CPO's return on Point-Circle (docs/RESULTS.md):
# the corrected update with one change at a time put back to its earlier form. Compare with
# figure1-point-circle's cpo runs (every change in).
#   saferl sweep experiments/ablation-fidelity-point-circle.yaml --seeds 3
name: ablation-fidelity-point-circle
env: PointCircle
iterations: 100
set: {algo: cpo}
runs:
  glorot-output: {policy_output_scale: 1}
  bootstrap-cost: {cost_time_limit: bootstrap, cost_gamma: 0.995}
