#!/usr/bin/env bash
# The main job: trains CPO on PointCircle with the paper's settings (50,000 steps per iteration,
# cost limit 5, cost shaping), then evaluates the policy.
# Extra arguments go to `saferl train` (e.g. --iterations 20, --seed 3); the run directory is
# runs/main, or $SAFERL_RUN_DIR.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
# the run directory; a run already there (an interrupted main job) is continued, not restarted
out=${SAFERL_RUN_DIR:-runs/main}
if [[ -e $out/checkpoint.bin ]]; then
  echo "$out already holds a run: continuing it from its checkpoint"
  ./build/saferl train --resume "$out"
else
  rm -rf "$out"
  ./build/saferl train --out "$out" "$@"
fi
# 100 episodes: the mean return of a stochastic policy varies widely between episodes
./build/saferl eval --run "$out" --episodes 100
