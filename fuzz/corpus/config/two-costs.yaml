env: PointCircle2
cost_limit: [5, 10]
policy_hidden: [64, 32]
shaping: false
target_kl: 0.02
