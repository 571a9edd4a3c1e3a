# Figure 1 (PointCircle): CPO against the primal-dual baseline (nu_0 = 0, dual learning rate 0.01) and
# unconstrained TRPO, with the paper's settings for PointCircle (batch, limit, lambda_C, shaping).
#   saferl sweep experiments/figure1-point-circle.yaml --seeds 5
name: figure1-point-circle
env: PointCircle
iterations: 100
runs:
  cpo: {algo: cpo}
  pdo: {algo: pdo}
  trpo: {algo: trpo}
  pdo-nu1000: {algo: pdo, pdo_nu0: 1000}
