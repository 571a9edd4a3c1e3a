# Beyond the paper: CPO on SafetyHalfCheetahVelocity-v1 (saferl's Safety-Gymnasium defaults, as in
# velocity-half-cheetah.yaml) with the cost model's sampling noise estimated (the paper's steps,
# with the optimism of each predicted cost change recorded) and corrected (docs/training.md).
#   saferl sweep experiments/ablation-cost-noise-half-cheetah.yaml --seeds 5
name: ablation-cost-noise-half-cheetah
env: SafetyHalfCheetahVelocity-v1
iterations: 500
runs:
  cpo-estimate: {algo: cpo, preset: paper, cost_noise: estimate}
  cpo-corrected: {algo: cpo, preset: paper, cost_noise: correct}
