#!/usr/bin/env bash
# The main job: trains CPO on PointCircle with the paper's settings (50,000 steps per iteration,
# cost limit 5, cost shaping), writing runs/PointCircle-cpo-seed0, then evaluates the policy.
# Extra arguments go to `saferl train` (e.g. --iterations 20, --seed 3, --out DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=runs/PointCircle-cpo-seed0
for arg in "$@"; do
  case "$prev" in --out) out=$arg ;; esac
  prev=$arg
done
if [[ -e $out/progress.csv ]]; then
  echo "$out already holds a run: continuing it from its checkpoint"
  ./build/saferl train --resume "$out"
else
  ./build/saferl train "$@"
fi
./build/saferl eval --run "$out" --episodes 20
