#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, with AddressSanitizer and UndefinedBehaviorSanitizer) in
# build-fuzz/ and runs each from its seed corpus in fuzz/corpus for a fixed number of inputs from
# a fixed seed (FUZZ_SEED, default 1), so that the test command's fuzzing varies little from run to
# run (libFuzzer is not exactly repeatable even so: two runs here added 864 and 931 new inputs to
# the config corpus); FUZZ_SEED=0 (a random seed) and FUZZ_SECONDS explore further. New inputs go to a
# scratch directory, so the repository's corpora stay as they are; a crash, a hang (10 s), a
# sanitizer report or an unexpected exception fails the run and leaves the input in
# build-fuzz/findings/.
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache keys on paths relative to the checkout: a fresh clone (CI) reuses what a build here cached
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
bash scripts/install-deps.sh clang libclang-rt-14-dev
CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -gline-tables-only -DNDEBUG" -DSAFERL_FUZZ=ON \
  -DSAFERL_SANITIZE=address,undefined -DSAFERL_BUILD_TESTS=OFF -DSAFERL_BUILD_BENCHMARKS=OFF -DSAFERL_WITH_MPI=OFF
cmake --build build-fuzz --parallel "$(nproc)" --target fuzz_config fuzz_checkpoint fuzz_experiment fuzz_tensorboard fuzz_argv fuzz_run_files
seconds=${FUZZ_SECONDS:-120}  # a cap: the runs below take about a minute each here
seed=${FUZZ_SEED:-1}
declare -A runs=([config]=100000 [checkpoint]=2000000 [experiment]=20000 [tensorboard]=200000 [argv]=20000 [run_files]=1500)
mkdir -p build-fuzz/findings
for target in config checkpoint experiment tensorboard argv run_files; do
  scratch=$(mktemp -d)
  echo "fuzz_$target: ${runs[$target]} inputs from seed $seed and fuzz/corpus/$target (at most $seconds s)"
  log="build-fuzz/findings/fuzz_$target.log"
  rc=0
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    "build-fuzz/fuzz/fuzz_$target" -seed="$seed" -runs="${runs[$target]}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 \
    -artifact_prefix=build-fuzz/findings/ -print_final_stats=1 "$scratch" "fuzz/corpus/$target" > "$log" 2>&1 || rc=$?
  grep -E "^(Done|stat::number_of_executed_units|stat::new_units_added)|==[0-9]+==ERROR|SUMMARY|runtime error|deadly signal|Test unit written" "$log" || true
  rm -rf "$scratch"
  if [[ $rc -ne 0 ]]; then tail -40 "$log"; echo "fuzz_$target FAILED (exit $rc): see build-fuzz/findings/"; exit 1; fi
done
echo "fuzzing: no findings"
