# Figure 4 (PointCircle): fixed penalties lambda in {1, 5, 50} (TRPO on R - lambda C+) against CPO.
name: figure4-point-circle-fpo
env: PointCircle
iterations: 100
runs:
  cpo: {algo: cpo}
  fpo-1: {algo: fpo, fpo_lambda: 1}
  fpo-5: {algo: fpo, fpo_lambda: 5}
  fpo-50: {algo: fpo, fpo_lambda: 50}
