#!/usr/bin/env bash
# Beyond one machine, on this one (scripts/test.sh --full runs it, after the Python module is
# installed in build/pyenv): Ray is installed there, and saferl sweep --launcher ray is tested on a
# cluster of a head and two worker nodes on 127.0.0.2, a worker node and then the head killed
# mid-sweep (tests/python/test_ray_sweep.py; its transcript is printed). The tests stop every Ray
# process of this machine when they end (ray stop --force).
#   bash scripts/cluster_test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
venv=build/pyenv
"$venv/bin/pip" install -q -r tests/python/requirements-ray.txt
(cd tests/python && SAFERL_REQUIRE_RAY=1 SAFERL_CLI="$PWD/../../build/saferl" \
  "../../$venv/bin/python" -m pytest -q -s -p no:cacheprovider test_ray_sweep.py)
