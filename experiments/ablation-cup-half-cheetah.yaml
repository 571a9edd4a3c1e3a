# CUP on SafetyHalfCheetahVelocity-v1 (saferl's Safety-Gymnasium defaults, as in algorithms-half-cheetah.yaml,
# whose CUP run collapsed after iteration ~160: its KL per update rose from 0.02-0.05 to 0.1-7)
# with the KL target of the peer's CUP configuration (0.01, against the 0.02 of its PPO that
# saferl's first-order methods share). 0.01 is CUP's default since; the 0.02 run repeats the
# collapse (docs/RESULTS.md).
#   saferl sweep experiments/ablation-cup-half-cheetah.yaml --seeds 1 --jobs 1
name: ablation-cup-half-cheetah
env: SafetyHalfCheetahVelocity-v1
iterations: 500
set: {algo: cup}
runs:
  target-kl-0.01: {policy_target_kl: 0.01}
  target-kl-0.02: {policy_target_kl: 0.02}
