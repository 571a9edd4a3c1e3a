# The Fisher-vector product's network passes in double or float (fvp_precision) with CPO on
# PointCircle (the paper's settings, shaping on): the same learning up to float rounding, the
# policy update faster. 60 iterations of 50,000 steps, 3 seeds.
#   saferl sweep experiments/ablation-fvp-precision-point-circle.yaml --seeds 3
name: ablation-fvp-precision-point-circle
env: PointCircle
iterations: 60
set: {algo: cpo}
runs:
  double: {fvp_precision: double}
  float: {fvp_precision: float}
