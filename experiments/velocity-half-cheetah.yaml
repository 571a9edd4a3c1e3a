# Beyond the paper: SafetyHalfCheetahVelocity-v1 at the most-used peer's published budget and limit (1e7 steps = 500
# iterations of 20,000, limit 25, gamma 0.99, lambda = lambda_C = 0.95, (64, 64) networks,
# damping 0.1, CG 15, initial policy std 0.5, critic minibatch 128 with an L2 penalty; these are
# the environment's defaults in saferl).
name: velocity-half-cheetah
env: SafetyHalfCheetahVelocity-v1
iterations: 500
runs:
  cpo: {algo: cpo, preset: paper}
  pdo: {algo: pdo}
  trpo: {algo: trpo}
