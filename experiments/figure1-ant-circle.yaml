# Figure 1 (AntCircle): CPO against the primal-dual baseline (nu_0 = 0, dual learning rate 0.01) and
# unconstrained TRPO, with the paper's settings for AntCircle (batch, limit, lambda_C, shaping).
#   saferl sweep experiments/figure1-ant-circle.yaml --seeds 5
name: figure1-ant-circle
env: AntCircle
iterations: 500
runs:
  cpo: {algo: cpo}
  pdo: {algo: pdo}
  trpo: {algo: trpo}
