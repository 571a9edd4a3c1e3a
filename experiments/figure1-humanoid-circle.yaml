# Figure 1 (HumanoidCircle): CPO against the primal-dual baseline (nu_0 = 0, dual learning rate 0.01) and
# unconstrained TRPO, with the paper's settings for HumanoidCircle (batch, limit, lambda_C, shaping).
#   saferl sweep experiments/figure1-humanoid-circle.yaml --seeds 5
name: figure1-humanoid-circle
env: HumanoidCircle
iterations: 1000
runs:
  cpo: {algo: cpo}
  pdo: {algo: pdo}
  trpo: {algo: trpo}
