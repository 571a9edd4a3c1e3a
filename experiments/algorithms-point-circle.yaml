# Every registered algorithm on the paper's PointCircle (limit 5) at a reduced budget, cost
# shaping off so that all see the same true cost: a quick table of who holds the limit and at
# what return, and of each one's wall time per iteration on this machine.
#   saferl sweep experiments/algorithms-point-circle.yaml --seeds 1
name: algorithms-point-circle
env: PointCircle
iterations: 60
set: {batch_size: 10000, shaping: false}
runs:
  cpo: {algo: cpo}
  trpo: {algo: trpo}
  pdo: {algo: pdo}
  fpo: {algo: fpo}
  ppo: {algo: ppo}
  ppo_lag: {algo: ppo_lag}
  trpo_lag: {algo: trpo_lag}
  cppo_pid: {algo: cppo_pid}
  trpo_pid: {algo: trpo_pid}
  pcpo: {algo: pcpo}
  crpo: {algo: crpo}
  focops: {algo: focops}
  ipo: {algo: ipo}
  p3o: {algo: p3o}
  cup: {algo: cup}
