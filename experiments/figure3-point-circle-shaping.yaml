# Figure 3 (PointCircle): CPO with cost shaping (the failure predictor, T = 5, alpha = 1) and
# without it.
name: figure3-point-circle-shaping
env: PointCircle
iterations: 100
runs:
  cpo-shaped: {algo: cpo, shaping: true}
  cpo-unshaped: {algo: cpo, shaping: false}
