#!/usr/bin/env bash
# Keeps the small files of an experiment's runs in the repository: each run directory's
# config.yaml and progress.csv (every iteration's row) go to experiments/results/<experiment>/<run>/,
# from which docs/RESULTS.md's tables are generated (scripts/summarize.py --update) and its figures
# drawn. A run that has not reached its iterations keeps its checkpoint.bin too, so that a later
# machine can resume it (copy its directory back under experiments/runs/ and run the sweep again);
# event files stay out (a resume rebuilds them from progress.csv).
#   bash scripts/keep_results.sh experiments/runs/screen-cpo-button1 [more]
set -euo pipefail
cd "$(dirname "$0")/.."
for exp in "$@"; do
  [[ -d $exp ]] || { echo "keep_results.sh: no experiment directory $exp" >&2; exit 1; }
  name=$(basename "$exp")
  for run in "$exp"/*/; do
    [[ -f $run/progress.csv && -f $run/config.yaml ]] || continue
    dest=experiments/results/$name/$(basename "$run")
    mkdir -p "$dest"
    cp "$run/config.yaml" "$run/progress.csv" "$dest/"
    target=$(sed -n 's/^iterations: //p' "$run/config.yaml")
    rows=$(($(wc -l < "$run/progress.csv") - 1))
    if [[ -f $run/checkpoint.bin && $rows -lt $target ]]; then
      cp "$run/checkpoint.bin" "$dest/"
    else
      rm -f "$dest/checkpoint.bin"
    fi
  done
  echo "kept $(ls -d experiments/results/$name/*/ | wc -l) run(s) of $name in experiments/results/$name"
done
