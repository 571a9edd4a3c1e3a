#!/usr/bin/env bash
# The command line against hostile names and its own run files (ctest: cli.files_and_names):
#   - no run directory name, sweep label or --title becomes gnuplot or shell syntax (plot, report);
#   - a run's lock is its own file: a symbolic link there is refused, never written through;
#   - a lock removed while a run trains stops that run (no second process may train it);
#   - an output that would replace one of a run's own files is refused, the run untouched;
#   - plot and render on a full disk fail and keep the good file they would have replaced (as
#     root only: the full disk is a small tmpfs);
#   - sweep names and labels with control characters, a seed in an experiment, --jobs -1,
#     and an export name of no known format are refused by name.
# Usage: files_and_names.sh SAFERL WORKDIR
set -uo pipefail
saferl=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
cd "$work" || exit 1
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
pass() { echo "ok: $*"; }
# expect_error WHAT PATTERN COMMAND...: the command fails and its output matches PATTERN
expect_error() {
  local what=$1 pattern=$2
  shift 2
  local out
  if out=$("$@" 2>&1); then
    fail "$what: succeeded (expected an error matching '$pattern'): $out"
  elif ! grep -qE -- "$pattern" <<<"$out"; then
    fail "$what: the error does not match '$pattern': $out"
  else
    pass "$what"
  fi
}
digest() { sha256sum "$@" | cut -d' ' -f1 | tr '\n' ' '; }

"$saferl" train --iterations 2 --batch-size 1000 --quiet --out run > train.log 2>&1 || { cat train.log; exit 1; }

# ---- names that try to become gnuplot or shell syntax ----
evil_dir=$'evil\n!touch PWNED_DIR\n'
cp -r run "$evil_dir"
quote_dir="it's \`touch PWNED_TICK\` \$(touch PWNED_SUB) @x \\ \"q\""
cp -r run "$quote_dir"
title=$'t\n!touch PWNED_TITLE\n'
"$saferl" plot "$evil_dir" "$quote_dir" --title "$title" --out figure.png > plot.log 2>&1 || fail "plot of oddly named runs: $(cat plot.log)"
"$saferl" plot "$evil_dir" "$quote_dir" --title "\`touch PWNED_TITLE_TICK\`" --out figure.svg > plot.log 2>&1 || fail "plot to SVG: $(cat plot.log)"
"$saferl" report "$evil_dir" "$quote_dir" --title "$title" --out report.html > report.log 2>&1 || fail "report: $(cat report.log)"
"$saferl" plot run --out $'fig\n!touch PWNED_OUT\n.png' > plot.log 2>&1 || fail "plot to an odd file name: $(cat plot.log)"
pwned=$(compgen -G 'PWNED_*')
if [[ -n $pwned ]]; then fail "a name ran a command: $pwned"; else pass "no name ran a command (plot, report)"; fi
grep -qF "touch PWNED_TICK" figure.svg 2>/dev/null && pass "a label is drawn as written" || fail "the quoted label is not in the SVG as written"

# ---- the lock ----
echo "precious" > victim.txt
mv run/lock run/lock.orig 2>/dev/null
ln -s "$PWD/victim.txt" run/lock
expect_error "resume with a lock that is a symbolic link" "is a symbolic link" "$saferl" train --resume run --iterations 3
[[ $(cat victim.txt) == precious ]] && pass "the link's target is untouched" || fail "the lock's link target was written"
rm run/lock

"$saferl" train --iterations 100000 --batch-size 4000 --threads 1 --out long > long.log 2>&1 &
pid=$!
for _ in $(seq 1 600); do [[ $(cat long/progress.csv 2>/dev/null | wc -l) -ge 3 ]] && break; sleep 0.1; done
rm -f long/lock
( sleep 60; kill $pid 2>/dev/null ) &
watchdog=$!
wait $pid
status=$?
kill $watchdog 2>/dev/null
if [[ $status -ne 0 ]] && grep -q "was removed or replaced" long.log; then
  pass "a removed lock stops its run (exit $status)"
else
  fail "a removed lock: exit $status, $(tail -2 long.log)"
fi
"$saferl" eval --run long --episodes 1 > /dev/null 2>&1 && pass "the stopped run still evaluates" || fail "the stopped run's checkpoint"

# ---- outputs that are a run's own files ----
before=$(digest run/checkpoint.bin run/config.yaml run/progress.csv)
expect_error "export over the checkpoint" "own checkpoint.bin" "$saferl" export --run run --out run/checkpoint.bin
expect_error "export over progress.csv" "own progress.csv" "$saferl" export --run run --out run/progress.csv
expect_error "rollout over config.yaml" "own config.yaml" "$saferl" rollout --env PointCircle --episodes 1 --out run/config.yaml
expect_error "rollout over config.yaml by another path" "own config.yaml" "$saferl" rollout --env PointCircle --episodes 1 --out run/../run/config.yaml
expect_error "plot over progress.csv" "own progress.csv" "$saferl" plot run --out run/progress.csv
expect_error "report over the checkpoint" "own checkpoint.bin" "$saferl" report run --out run/checkpoint.bin
expect_error "bench over config.yaml" "own config.yaml" "$saferl" bench --env PointCircle --out run/config.yaml
[[ $(digest run/checkpoint.bin run/config.yaml run/progress.csv) == "$before" ]] && pass "the run's files are untouched" || fail "a run file changed"
"$saferl" export --run run --out run/policy.hpp > /dev/null 2>&1 && pass "another file in the run directory is written" || fail "export into the run directory"
expect_error "export to an unknown format" "name an ONNX model" "$saferl" export --run run --out policy.txt
"$saferl" export --run run --out policy.ONNX > export.log 2>&1 && grep -q "an ONNX model" export.log && pass "export --out x.ONNX writes ONNX" || fail "export .ONNX: $(cat export.log)"
expect_error "an empty --out" "--out is given an empty value" "$saferl" export --run run --out ""
expect_error "train --resume ''" "--resume is given an empty value" "$saferl" train --resume ""
expect_error "train --out ''" "--out is given an empty value" "$saferl" train --out "" --iterations 1
[[ ! -e runs ]] && pass "an empty --out trained nothing" || fail "train --out '' wrote runs/"

# ---- a progress.csv whose rows are not iterations 1, 2, ... ----
cp -r run shuffled
{ head -1 run/progress.csv; sed -n 3p run/progress.csv; sed -n 2p run/progress.csv; } > shuffled/progress.csv
expect_error "plot of rows out of order" "row 1 is iteration 2" "$saferl" plot shuffled --out shuffled.png
expect_error "a number with a leading zero" "a leading zero" "$saferl" train --iterations 010 --out never
expect_error "a hexadecimal seed" "expected an integer" "$saferl" train --seed 0x10 --out never
expect_error "an eval count with a leading zero" "not a decimal number" "$saferl" eval --run run --episodes 010
expect_error "a comment in a flag's value" "is not one of" "$saferl" train --env 'PointGather # PointCircle' --out never
[[ ! -e never ]] && pass "refused trainings wrote nothing" || fail "a refused training wrote never/"

# ---- signals: a sweep's trainings are its own; a training stopped while it is being made ----
printf 'name: long\nenv: PointCircle\niterations: 100000\nset: {batch_size: 4000}\nruns:\n  a: {}\n  b: {}\n' > long.yaml
"$saferl" sweep long.yaml --seeds 1 --jobs 2 --out signals --status-every 1000 > sweep.log 2>&1 &
sweep=$!
for _ in $(seq 1 600); do
  [[ $(cat signals/long/a-seed0/progress.csv 2>/dev/null | wc -l) -ge 3 && $(cat signals/long/b-seed0/progress.csv 2>/dev/null | wc -l) -ge 3 ]] && break
  sleep 0.1
done
children=$(pgrep -f -- "--out signals/long/" | tr '\n' ' ')
kill -TERM $sweep
wait $sweep
status=$?
sleep 0.5
left=$(pgrep -f -- "--out signals/long/" | tr '\n' ' ')
if [[ $status -eq 143 && -n $children && -z $left ]] && grep -q "stopping 2 running training(s)" sweep.log; then
  pass "SIGTERM to a sweep stops its trainings and waits for them"
else
  fail "sweep SIGTERM: status $status, children [$children], left [$left]: $(tail -3 sweep.log)"
fi
for r in a b; do
  [[ -f signals/long/$r-seed0/checkpoint.bin ]] && "$saferl" eval --run signals/long/$r-seed0 --episodes 1 > /dev/null 2>&1 \
    && pass "stopped run $r has its checkpoint" || fail "stopped run $r"
done
"$saferl" sweep long.yaml --seeds 1 --jobs 2 --out signals --status-every 1000 > sweep2.log 2>&1 &
sweep=$!
for _ in $(seq 1 600); do [[ $(pgrep -f -- "--resume signals/long/" | wc -l) -ge 2 ]] && break; sleep 0.1; done
victim=$(pgrep -f -- "--resume signals/long/a-seed0" | head -1)
kill -KILL "$victim"
for _ in $(seq 1 100); do grep -q "FAILED" sweep2.log && break; sleep 0.1; done
grep -q "FAILED signals/long/a-seed0 (signal Killed)" sweep2.log && pass "a training killed is named with how it ended" \
  || fail "a killed training: $(grep FAILED sweep2.log)"
kill -KILL $sweep
wait $sweep 2>/dev/null
for _ in $(seq 1 100); do [[ -z $(pgrep -f -- "signals/long/") ]] && break; sleep 0.1; done
[[ -z $(pgrep -f -- "signals/long/") ]] && pass "a killed sweep's trainings stop too" || fail "orphans: $(pgrep -fa -- signals/long/)"

mkdir -p "early.creating-999999999"
"$saferl" train --iterations 100000 --batch-size 4000 --threads 1 --out early > early.log 2>&1 &
pid=$!
sleep 0.05
kill -TERM $pid
wait $pid
status=$?
if [[ -d early ]]; then
  [[ $status -eq 130 && -f early/checkpoint.bin ]] && pass "SIGTERM while a run is made stops it whole (exit 130)" \
    || fail "early SIGTERM: exit $status, $(ls early)"
else
  [[ $status -ne 0 ]] && pass "SIGTERM before the run was made left nothing (exit $status)" || fail "early SIGTERM: exit 0"
  # killed before it began to make the run (its handlers not yet installed: a slow start, as under
  # the sanitizers), it could not clear the dead process's directory; the next creation does
  "$saferl" train --iterations 1 --batch-size 1000 --threads 1 --quiet --out early > early.log 2>&1 \
    || fail "the run after an early SIGTERM: $(cat early.log)"
fi
[[ -z $(compgen -G 'early.creating-*') ]] && pass "no half-made run directory is left" || fail "left: $(compgen -G 'early.creating-*')"

mkdir -p empty-target && ln -s "$PWD/empty-target" link-out
expect_error "train --out a symbolic link" "is a symbolic link" "$saferl" train --out link-out --iterations 1
[[ -z $(ls empty-target) ]] && pass "the link's target is untouched" || fail "train wrote through a link: $(ls empty-target)"

# ---- sweep names ----
printf 'name: "a\\nb"\nenv: PointCircle\nruns:\n  cpo: {}\n' > newline-name.yaml
expect_error "a sweep name with a newline" "control character" "$saferl" sweep newline-name.yaml --out sweeps --seeds 1 --set iterations=1 --set batch_size=1000
printf 'name: ok\nenv: PointCircle\nruns:\n  "c\\tpo": {}\n' > tab-label.yaml
expect_error "a sweep label with a tab" "control character" "$saferl" sweep tab-label.yaml --out sweeps --seeds 1 --set iterations=1 --set batch_size=1000
printf 'name: ok\nenv: PointCircle\nruns:\n  %s: {}\n' "$(printf 'x%.0s' $(seq 1 240))" > long-label.yaml
expect_error "a sweep label too long for a file name" "at most 200" "$saferl" sweep long-label.yaml --out sweeps --seeds 1 --set iterations=1 --set batch_size=1000
printf 'name: ok\nenv: PointCircle\nruns:\n  cpo: {seed: 3}\n' > seeded.yaml
expect_error "a seed in an experiment run" "seed is not an experiment's key" "$saferl" sweep seeded.yaml --out sweeps --seeds 1 --set iterations=1 --set batch_size=1000
printf 'name: ok\nenv: PointCircle\nset: {seed: 3}\nruns:\n  cpo: {}\n' > seeded-set.yaml
expect_error "a seed in an experiment's set" "seed is not an experiment's key" "$saferl" sweep seeded-set.yaml --out sweeps --seeds 1 --set iterations=1 --set batch_size=1000
printf 'name: ok\nenv: PointCircle\nruns:\n  cpo: {}\n' > plain.yaml
expect_error "a seed in the sweep's --set" "seed is not one of its --set keys" "$saferl" sweep plain.yaml --set seed=2 --out sweeps --seeds 1 --set iterations=1
expect_error "--jobs -1" "--jobs must be >= 1" "$saferl" sweep plain.yaml --jobs -1 --out sweeps --seeds 1 --set iterations=1 --set batch_size=1000
[[ ! -e sweeps ]] && pass "refused sweeps created nothing" || fail "a refused sweep created $(ls sweeps)"

# ---- a full disk (as root: a 64 KiB tmpfs) ----
if [[ $(id -u) -eq 0 ]] && mkdir -p full && mount -t tmpfs -o size=64k tmpfs full 2>/dev/null; then
  "$saferl" plot run --out full/figure.png > /dev/null 2>&1 || fail "plot on the small disk before it is full"
  good=$(digest full/figure.png)
  head -c 10M /dev/zero > full/filler 2>/dev/null
  expect_error "plot on a full disk" "incomplete|empty|No space" "$saferl" plot run --out full/figure.png
  [[ $(digest full/figure.png) == "$good" ]] && pass "the good figure is kept" || fail "the good figure was replaced"
  rm -f full/filler
  if "$saferl" render --run run --episodes 1 --width 64 --height 48 --out full/video.mp4 > render.log 2>&1; then
    good=$(digest full/video.mp4)
    head -c 10M /dev/zero > full/filler 2>/dev/null
    expect_error "render on a full disk" "incomplete|empty|failed|No space" "$saferl" render --run run --episodes 1 --width 64 --height 48 --out full/video.mp4
    [[ $(digest full/video.mp4) == "$good" ]] && pass "the good video is kept" || fail "the good video was replaced"
  else
    fail "render on the small disk before it is full: $(tail -1 render.log)"
  fi
  umount full
else
  echo "skipped: the full-disk cases need root (a tmpfs mount)"
fi

echo "$failures failure(s)"
exit $((failures > 0))
