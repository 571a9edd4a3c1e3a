# Beyond the paper (PointGather, the paper's settings, no shaping): CPO with the cost model's
# sampling noise estimated (the paper's steps) and corrected (docs/training.md).
#   saferl sweep experiments/ablation-cost-noise-point-gather.yaml --seeds 5
name: ablation-cost-noise-point-gather
env: PointGather
iterations: 100
runs:
  cpo-estimate: {algo: cpo, cost_noise: estimate}
  cpo-corrected: {algo: cpo, cost_noise: correct}
