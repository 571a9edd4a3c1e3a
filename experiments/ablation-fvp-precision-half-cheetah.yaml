# The Fisher-vector product's network passes in double or float (fvp_precision) with CPO on
# SafetyHalfCheetahVelocity-v1 (saferl's Safety-Gymnasium defaults), the fits in float in both: the same learning
# up to float rounding, the policy update faster. 100 iterations of 20,000 steps (2e6 steps), 1 seed.
#   saferl sweep experiments/ablation-fvp-precision-half-cheetah.yaml --seeds 1
name: ablation-fvp-precision-half-cheetah
env: SafetyHalfCheetahVelocity-v1
iterations: 100
set: {algo: cpo, preset: paper, fit_precision: float}
runs:
  double: {fvp_precision: double}
  float: {fvp_precision: float}
