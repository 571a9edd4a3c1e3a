#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, with AddressSanitizer and UndefinedBehaviorSanitizer) in
# build-fuzz/ and runs each for a bounded time (FUZZ_SECONDS, default 60) from its seed corpus in
# fuzz/corpus. New inputs go to a scratch directory, so the repository's corpora stay as they are;
# a crash, a sanitizer report or an unexpected exception fails the run and leaves the input in
# build-fuzz/findings/.
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache keys on paths relative to the checkout: a fresh clone (CI) reuses what a build here cached
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
bash scripts/install-deps.sh clang libclang-rt-14-dev
CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSAFERL_FUZZ=ON \
  -DSAFERL_SANITIZE=address,undefined -DSAFERL_BUILD_TESTS=OFF -DSAFERL_BUILD_BENCHMARKS=OFF -DSAFERL_WITH_MPI=OFF
cmake --build build-fuzz --parallel "$(nproc)" --target fuzz_config fuzz_checkpoint fuzz_experiment
seconds=${FUZZ_SECONDS:-60}
mkdir -p build-fuzz/findings
for target in config checkpoint experiment; do
  scratch=$(mktemp -d)
  echo "fuzz_$target: $seconds s from fuzz/corpus/$target"
  log="build-fuzz/findings/fuzz_$target.log"
  rc=0
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    "build-fuzz/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 \
    -artifact_prefix=build-fuzz/findings/ -print_final_stats=1 "$scratch" "fuzz/corpus/$target" > "$log" 2>&1 || rc=$?
  grep -E "^(Done|stat::number_of_executed_units|stat::new_units_added)|==[0-9]+==ERROR|SUMMARY|runtime error|deadly signal|Test unit written" "$log" || true
  rm -rf "$scratch"
  if [[ $rc -ne 0 ]]; then tail -40 "$log"; echo "fuzz_$target FAILED (exit $rc): see build-fuzz/findings/"; exit 1; fi
done
echo "fuzzing: no findings"
