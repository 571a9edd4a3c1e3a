# CPO's candidate default for the Safety-Gymnasium tasks, from the screening
# (screen-cpo-button1.yaml, screen-cpo-goal1.yaml; docs/RESULTS.md): the cost model without its
# sampling noise (cost_noise: correct) and integral action on a persistent violation
# (cost_integral: 0.1), at the most-used peer's published budget and limit (1e7 steps = 500
# iterations of 20,000, limit 25), seeds 0, 1, 2.
#   saferl sweep experiments/cpo-default-candidate.yaml --seeds 3 --jobs 2 --set threads=1
name: cpo-default-candidate
env: SafetyPointGoal1-v0
iterations: 500
set: {algo: cpo, cost_noise: correct, cost_integral: 0.1}
runs:
  goal1: {}
  button1: {env: SafetyPointButton1-v0}
  half-cheetah: {env: SafetyHalfCheetahVelocity-v1}
  car-goal1: {env: SafetyCarGoal1-v0}
  ant: {env: SafetyAntVelocity-v1}
