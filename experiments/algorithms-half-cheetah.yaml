# Every registered algorithm on SafetyHalfCheetahVelocity-v1 at the most-used peer's published
# budget and settings (1e7 steps = 500 iterations of 20,000, limit 25; the environment's defaults
# in saferl, docs/training.md), each algorithm's own keys at their defaults (docs/algorithms.md).
#   saferl sweep experiments/algorithms-half-cheetah.yaml --seeds 1 --jobs 1
name: algorithms-half-cheetah
env: SafetyHalfCheetahVelocity-v1
iterations: 500
runs:
  cpo: {algo: cpo, preset: paper}
  ppo_lag: {algo: ppo_lag}
  trpo_lag: {algo: trpo_lag}
  cppo_pid: {algo: cppo_pid}
  trpo_pid: {algo: trpo_pid}
  focops: {algo: focops}
  pcpo: {algo: pcpo}
  crpo: {algo: crpo}
  ipo: {algo: ipo}
  p3o: {algo: p3o}
  cup: {algo: cup}
  ppo: {algo: ppo}
  trpo: {algo: trpo}
  pdo: {algo: pdo}
  fpo: {algo: fpo}
  # Saute RL's augmentation (the budget in the state) on PPO and TRPO, as the peer ships them
  ppo-saute: {algo: ppo, saute: true}
  trpo-saute: {algo: trpo, saute: true}
