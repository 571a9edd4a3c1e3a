# Beyond the paper (AntGather, the paper's settings): CPO with the sampling noise of the cost
# gradient removed from its linear cost model (cost_noise: correct, docs/training.md). The
# uncorrected run is Figure 1's CPO (experiments/figure1-ant-gather.yaml); the fits in single
# precision as there.
#   saferl sweep experiments/ablation-cost-noise-ant-gather.yaml --seeds 5
name: ablation-cost-noise-ant-gather
env: AntGather
iterations: 500
set: {fit_precision: float}
runs:
  cpo-corrected: {algo: cpo, cost_noise: correct}
