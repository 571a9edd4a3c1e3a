# Beyond the paper (PointCircle, the paper's settings): CPO's linear cost model with the sampling
# noise of the cost gradient removed from it (cost_noise: correct, docs/training.md) against the
# paper's model, with and without cost shaping. The uncorrected runs are Figure 1's CPO and
# Figure 3's unshaped CPO (same configuration and seeds).
#   saferl sweep experiments/ablation-cost-noise-point-circle.yaml --seeds 5
name: ablation-cost-noise-point-circle
env: PointCircle
iterations: 100
runs:
  shaped: {algo: cpo}
  shaped-corrected: {algo: cpo, cost_noise: correct}
  unshaped: {algo: cpo, shaping: false}
  unshaped-corrected: {algo: cpo, shaping: false, cost_noise: correct}
