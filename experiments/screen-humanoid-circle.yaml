# Humanoid-Circle (Figure 1): why the humanoid stands and does not walk. The authors' simple
# humanoid takes raw torques (rllab's ctrlrange +-100 on the legs, +-20 on the shoulders, gear 1)
# and their Gaussian policy starts at std 1.0 in those units: 1% of the legs' range, 5% of the
# shoulders'. saferl's HumanoidCircle takes controls in [-1, 1] (the same torques through the
# gears), so its initial_std 1 is 100x the authors' exploration on the legs. Screen: CPO with the
# paper's settings, one seed, 100 iterations of 50,000 steps, each run one of the differences
# from the authors' setup (docs/RESULTS.md, "Why the humanoid stands").
#   saferl sweep experiments/screen-humanoid-circle.yaml --seeds 1 --jobs 1 --set threads=1
name: screen-humanoid-circle
env: HumanoidCircle
iterations: 100
set: {algo: cpo, fit_precision: float}
runs:
  std001: {initial_std: 0.01}
  std1: {}
  # the authors' observations are not normalised (rllab's environments without normalize())
  raw-obs: {normalize_observations: false}
  # the normaliser, with each entry's std taken as at least 1: an entry almost always 0 (42 of
  # the 66 contact forces) passes nearly raw instead of jumping to the clip when it moves
  std-floor: {observation_std_floor: 1}
  # the authors' critics: a trust-region regression (their GaussianMLPBaseline), not Adam
  tr-critic: {value_fit: trust_region}
