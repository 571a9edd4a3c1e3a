#!/usr/bin/env bash
# Builds the library and its tests under AddressSanitizer and UndefinedBehaviorSanitizer in
# build-sanitize/ and runs the fast tests there (the long training tests, every algorithm's
# two-constraint training among them, and the experiment smoke runs are left to the Release suite:
# under the sanitizers they take several times longer, that one 12 s in Release and 339 s here).
# Any report fails the run: UBSan does not recover, ASan stops at the first error.
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache keys on paths relative to the checkout: a fresh clone (CI) reuses what a build here cached
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
bash scripts/install-deps.sh
# line tables only (-g1): the reports' stack traces keep their files and lines, and the builds
# compile about a fifth faster than with full debug information (measured on src/algos/cpo.cpp)
flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG")
cmake -S . -B build-sanitize -G Ninja "${flags[@]}" -DSAFERL_SANITIZE=address,undefined \
  -DSAFERL_BUILD_BENCHMARKS=OFF -DSAFERL_WITH_MPI=OFF -DSAFERL_NATIVE=ON
cmake --build build-sanitize --parallel "$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-sanitize --output-on-failure --parallel "$(nproc)" \
  -E '^(Training\.|ConstrainedTraining\.|Registry\.EveryAlgorithmTrains|experiments\.|Files\.EveryFailedWrite|cli\.interrupt|GaussianPolicy\.GradientsMatch|Architectures/)'

# ThreadSanitizer over what runs on several threads: the sampler's copies, the parallel passes
# of the update (trust-region chunks, value and predictor fits side by side) and the trainer that
# combines them (a short training on 2 threads)
cmake -S . -B build-tsan -G Ninja "${flags[@]}" -DSAFERL_SANITIZE=thread \
  -DSAFERL_BUILD_BENCHMARKS=OFF -DSAFERL_WITH_MPI=OFF
cmake --build build-tsan --parallel "$(nproc)" --target test_sampler test_parallel test_training test_algorithms
export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1
# (not bench's measurement in forked processes, which runs no thread: ThreadSanitizer's runtime and fork
# do not mix reliably)
build-tsan/tests/test_sampler --gtest_filter='-Bench.*'
build-tsan/tests/test_parallel
build-tsan/tests/test_algorithms
build-tsan/tests/test_training --gtest_filter='Training.ResultsDoNotDependOnTheThreadCount:Training.ResumedRunEqualsUninterruptedRun'
