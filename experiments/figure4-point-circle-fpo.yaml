# Figure 4 (PointCircle): fixed penalties lambda in {1, 5, 50} (TRPO on R - lambda C+) against CPO.
name: figure4-point-circle-fpo
env: PointCircle
iterations: 100
runs:
  cpo: {algo: cpo}
  fpo-1: {algo: fpo, fpo_penalty: 1}
  fpo-5: {algo: fpo, fpo_penalty: 5}
  fpo-50: {algo: fpo, fpo_penalty: 50}
  # our reward uses the point's real velocity (50x the per-step displacement), so the paper's
  # lambdas are weak here; these are the same penalties in the paper's units x 50
  fpo-250: {algo: fpo, fpo_penalty: 250}
  fpo-1000: {algo: fpo, fpo_penalty: 1000}
  fpo-2500: {algo: fpo, fpo_penalty: 2500}
