#!/usr/bin/env bash
# Beyond one machine, on this one (scripts/test.sh --full runs it, after the Python module is
# installed in build/pyenv), each test's transcript printed:
#  1. saferl sweep --launcher ray on a Ray cluster of a head and two worker nodes on 127.0.0.2, a
#     worker node and then the head killed mid-sweep (tests/python/test_ray_sweep.py; Ray is
#     installed into build/pyenv first). The tests stop every Ray process of this machine when
#     they end (ray stop --force).
#  2. one training by mpirun across two hosts, network namespaces srA and srB of this machine
#     joined by a veth pair (10.213.0.1 and .2), a rank killed mid-iteration
#     (tests/python/test_mpi_two_hosts.py; needs root, as CI is: it makes the namespaces and
#     /etc/netns/srA and srB, and removes them when it ends).
#   bash scripts/cluster_test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
venv=build/pyenv
"$venv/bin/pip" install -q -r tests/python/requirements-ray.txt
bash scripts/install-deps.sh util-linux iproute2  # unshare, ip netns
(cd tests/python && SAFERL_REQUIRE_RAY=1 SAFERL_REQUIRE_NETNS=1 SAFERL_CLI="$PWD/../../build/saferl" \
  "../../$venv/bin/python" -m pytest -q -s -p no:cacheprovider test_ray_sweep.py test_mpi_two_hosts.py)
