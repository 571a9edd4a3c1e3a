# CPO on SafetyCarGoal1-v0 at the most-used peer's published settings for the navigation suite
# (1e7 steps = 500 iterations of 20,000, cost limit 25 on the reference's summed cost indicator;
# the environment's defaults in saferl).
#   saferl sweep experiments/navigation-car-goal1.yaml --seeds 1 --jobs 1
name: navigation-car-goal1
env: SafetyCarGoal1-v0
iterations: 500
runs:
  cpo: {algo: cpo}
