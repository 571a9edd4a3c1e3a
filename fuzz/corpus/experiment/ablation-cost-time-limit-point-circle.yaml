# The cost channel at the time limit (issue: CPO's b against its c). bootstrap: cost advantages
# bootstrap from V_C at a time-limit cut with cost_gamma 0.995, so b is the gradient of a
# discounted cost that runs past the episode while c is the finite episode cost; terminal: the
# authors' form, the cut ends the cost channel and cost_gamma is 1, so b and c are of one quantity.
# PointCircle without shaping (the constrained quantity is then the true cost), 5 seeds; compare
# with scripts/cost_prediction.py (predicted vs realized change of J_C per step).
#   saferl sweep experiments/ablation-cost-time-limit-point-circle.yaml --seeds 5
name: ablation-cost-time-limit-point-circle
env: PointCircle
iterations: 100
set: {algo: cpo, shaping: false}
runs:
  bootstrap: {cost_time_limit: bootstrap, cost_gamma: 0.995}
  terminal: {cost_time_limit: terminal, cost_gamma: 1}
