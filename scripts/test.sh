#!/usr/bin/env bash
# Installs what is needed, builds, runs the tests. By default (what a contributor runs before a
# change, minutes with a warm ccache):
#  1. the C++ suites (ctest),
#  2. a separate consumer project built against the installed package (find_package(saferl)),
#     and the example of a user's own task (examples/custom_task) built and trained the same way,
#  3. the Python module installed with `pip install .` into a virtual environment (built on the
#     mujoco package's MuJoCo), and its tests, the alignment of our environments with
#     Safety-Gymnasium among them: each robot and each task once, at level 1 (conftest.py).
# With --full (what CI runs, .ci/run), every robot x task x level of those, and also:
#  4. the C++ tests under AddressSanitizer and UndefinedBehaviorSanitizer, the threaded parts under
#     ThreadSanitizer (scripts/sanitize.sh),
#  5. the fuzzers (scripts/fuzz.sh), for a bounded number of inputs each,
#  6. beyond one machine (scripts/cluster_test.sh): sweeps on a Ray cluster of three nodes on this
#     machine, a node and the head killed mid-sweep (tests/python/test_ray_sweep.py), and one
#     training by mpirun across two network namespaces, a rank killed (test_mpi_two_hosts.py),
#  7. the alignment's per-step and free-running tests again on a module built on the system's
#     MuJoCo, the one the C++ build and the CLI run on, at level 1 of the navigation tasks (and
#     every velocity task), the levels' code being shared (last: its closing line is the run's).
#   bash scripts/test.sh [--full]
set -euo pipefail
cd "$(dirname "$0")/.."
full=0
for arg in "$@"; do
  case $arg in
    --full) full=1 ;;
    *) echo "test.sh: unknown option $arg (--full: also the sanitizers, the fuzzers and the system-MuJoCo module)" >&2; exit 2 ;;
  esac
done
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
# each stage's start, in seconds since the command began (CI's limit is on the whole)
stage() { echo "== test.sh at ${SECONDS} s: $*"; }
stage "Release build"
bash scripts/build.sh
stage "ctest"
# the default tier leaves to --full the five slowest C++ tests (idle, 2 cores: 11-61 s each, 175 of
# 470 CPU seconds): the file and signal scenarios of the CLI, the Lagrangian methods' trainings,
# and the one-iteration runs of the three largest experiment files
slow='^(cli\.files_and_names|ConstrainedTraining\.LagrangianMethodsHoldTheLimitWhilePpoDoesNot|'
slow+='experiments\.(screen-cpo-button1|screen-cpo-goal1|navigation-point-tasks)_runs_one_iteration)$'
ctest_tier=(-E "$slow")
[[ $full -eq 1 ]] && ctest_tier=()
ctest --test-dir build --output-on-failure --parallel "$(nproc)" "${ctest_tier[@]}"

stage "the installed package: consumer and custom task"
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install build --prefix "$prefix" > /dev/null
cmake -S tests/consumer -B "$prefix/consumer-build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix"
cmake --build "$prefix/consumer-build"
"$prefix/consumer-build/saferl_consumer"
"$prefix/bin/saferl" --version
# a user's own task (examples/custom_task) against the installed package: trained by the
# library's calls, and by the installed CLI as a plugin
cmake -S examples/custom_task -B "$prefix/example-build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix"
cmake --build "$prefix/example-build"
"$prefix/example-build/train_dot_reach" "$prefix/dot-reach" 3
"$prefix/bin/saferl" train --plugin "$prefix/example-build/libdot_reach_plugin.so" --env DotReach \
  --iterations 2 --batch-size 2000 --cost-limit 2 --quiet --out "$prefix/dot-reach-cli"


stage "the Python module (pip install .)"
venv=build/pyenv
if [[ ! -x $venv/bin/python ]]; then
  python3 -m venv "$venv" || {
    bash scripts/install-deps.sh python3-venv
    python3 -m venv "$venv"
  }
fi
"$venv/bin/pip" install -q --upgrade pip
"$venv/bin/pip" install -q -r tests/python/requirements.txt
"$venv/bin/pip" install -q --no-deps -r tests/python/requirements-nodeps.txt
# in a build directory kept between runs, with the venv's build tools (no isolated environment
# per install): a warm install recompiles only what changed
"$venv/bin/pip" install -q --no-build-isolation -Cbuild-dir=build/python-module .
# the report page's test loads it in a real headless browser
bash scripts/install-deps.sh chromium
# on every core (pytest-xdist): the alignment tests are single-threaded Python against the reference
workers=(-n "$(nproc)" --dist worksteal --durations=15)
# the default tier checks each robot and each task once, --full every robot x task x level
# (tests/python/conftest.py)
tier=(-m "not full")
[[ $full -eq 1 ]] && tier=()
stage "pytest"
# (the cluster's tests are stage 6's, with the machine to themselves)
(cd tests/python && "../../$venv/bin/python" -m pytest -q -p no:cacheprovider "${workers[@]}" "${tier[@]}" \
  --ignore=test_ray_sweep.py --ignore=test_mpi_two_hosts.py .)

if [[ $full -eq 0 ]]; then
  stage "done (bash scripts/test.sh --full adds the sanitizers, the fuzzers, the cluster tests and the system-MuJoCo module)"
  exit 0
fi
stage "sanitizers"
bash scripts/sanitize.sh
stage "fuzzing"
bash scripts/fuzz.sh
stage "beyond one machine"
bash scripts/cluster_test.sh

# the other route: the module on the system's MuJoCo (as the C++ build), outside the venv's
# site-packages, and the alignment with Safety-Gymnasium checked on it too
stage "the module on the system's MuJoCo"
# (a sibling of build/, so that ccache sees the library's sources by the same relative paths and
# reuses the Release build's objects: only the module itself compiles)
system_py=build-py-system
cmake -S . -B "$system_py" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSAFERL_BUILD_PYTHON=ON -DSAFERL_BUILD_CLI=OFF \
  -DSAFERL_BUILD_TESTS=OFF -DSAFERL_BUILD_BENCHMARKS=OFF -DPython_EXECUTABLE="$PWD/$venv/bin/python" \
  -Dpybind11_DIR="$("$venv/bin/python" -m pybind11 --cmakedir)" > /dev/null
cmake --build "$system_py" --target _saferl
stage "pytest on the system's MuJoCo"
rm -rf "$system_py/package" && mkdir -p "$system_py/package/saferl"
cp python/saferl/*.py python/saferl/*.pyi python/saferl/py.typed "$system_py"/_saferl*.so "$system_py/package/saferl/"
(cd tests/python && PYTHONPATH="../../$system_py/package" "../../$venv/bin/python" -c \
  "import saferl, sys; print('saferl on MuJoCo', saferl.mujoco_version()); sys.exit(saferl.mujoco_version() == '2.3.3')" &&
  PYTHONPATH="../../$system_py/package" "../../$venv/bin/python" -m pytest -q -p no:cacheprovider "${workers[@]}" \
  test_alignment.py -k "(every_step_matches or free_running_episodes or car_steps or out_of_range) and not 0-v0 and not 2-v0")
