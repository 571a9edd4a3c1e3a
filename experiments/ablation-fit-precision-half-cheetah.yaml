# The value fits in double or float (fit_precision) with CPO on SafetyHalfCheetahVelocity-v1 (the
# peer's budget; saferl's defaults), where they are the largest part of the update: the same learning up to float
# rounding, the fits faster. 100 iterations of 20,000 steps (2e6 steps), 1 seed.
#   saferl sweep experiments/ablation-fit-precision-half-cheetah.yaml --seeds 1
name: ablation-fit-precision-half-cheetah
env: SafetyHalfCheetahVelocity-v1
iterations: 100
set: {algo: cpo, preset: paper}
runs:
  double: {fit_precision: double}
  float: {fit_precision: float}
