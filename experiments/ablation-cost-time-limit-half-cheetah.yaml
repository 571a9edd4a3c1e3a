# The cost channel at the time limit on SafetyHalfCheetahVelocity-v1 (saferl's Safety-Gymnasium defaults; its
# cost_gamma is 0.99): bootstrap from V_C at the 1000-step cut, or end the cost channel there with
# cost_gamma 1 (the authors' form). 250 iterations of 20,000 steps (5e6 steps), 1 seed.
#   saferl sweep experiments/ablation-cost-time-limit-half-cheetah.yaml --seeds 1
name: ablation-cost-time-limit-half-cheetah
env: SafetyHalfCheetahVelocity-v1
iterations: 250
set: {algo: cpo, preset: paper}
runs:
  bootstrap: {cost_time_limit: bootstrap}
  terminal: {cost_time_limit: terminal, cost_gamma: 1}
