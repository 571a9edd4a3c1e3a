# Beyond the paper (AntCircle, the paper's settings): CPO with the sampling noise of the cost
# gradient removed from its linear cost model (cost_noise: correct, docs/training.md). The
# uncorrected run is Figure 1's CPO (experiments/figure1-ant-circle.yaml).
#   saferl sweep experiments/ablation-cost-noise-ant-circle.yaml --seeds 5
name: ablation-cost-noise-ant-circle
env: AntCircle
iterations: 500
runs:
  cpo-corrected: {algo: cpo, cost_noise: correct}
