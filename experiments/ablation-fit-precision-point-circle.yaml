# The value and failure-predictor fits in double or float (fit_precision) with CPO on PointCircle
# (the paper's settings, shaping on): the same learning up to float rounding, the fits faster.
# 60 iterations of 50,000 steps, 3 seeds.
#   saferl sweep experiments/ablation-fit-precision-point-circle.yaml --seeds 3
name: ablation-fit-precision-point-circle
env: PointCircle
iterations: 60
set: {algo: cpo}
runs:
  double: {fit_precision: double}
  float: {fit_precision: float}
