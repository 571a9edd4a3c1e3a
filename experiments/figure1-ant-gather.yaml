# Figure 1 (AntGather): CPO against the primal-dual baseline (nu_0 = 0, dual learning rate 0.01) and
# unconstrained TRPO, with the paper's settings for AntGather (batch, limit, lambda_C, shaping).
# The value and predictor fits in single precision (fit_precision: float, docs/training.md: the
# same learning, the fits in half the time): each run takes hours here.
#   saferl sweep experiments/figure1-ant-gather.yaml --seeds 5
name: figure1-ant-gather
env: AntGather
iterations: 500
set: {fit_precision: float}
runs:
  cpo: {algo: cpo}
  pdo: {algo: pdo}
  trpo: {algo: trpo}
