#!/usr/bin/env bash
# Installs the most-used Python peer (OmniSafe 0.5.0) into build/peer-venv and times it against
# saferl on the same tasks and settings, one core each, interleaved (scripts/peer_bench.py; its
# arguments pass through, e.g. --rounds 3 --algo ppo_lag). Not part of the tests: it downloads
# torch and takes minutes. For a fair number, run it on a machine with nothing else running.
#
# The install route: Safety-Gymnasium 1.0.0 pins pygame 2.1.0, which has no wheel for Python 3.11
# and fails to build, and pygame is used only for its human rendering; so Safety-Gymnasium and
# OmniSafe go in without their dependencies, and those they need are installed by name (numpy
# 1.23.5, below 2 and what gymnasium-robotics accepts, with the matplotlib, contourpy and moviepy
# releases that still take it; pandas 2.0.3 as OmniSafe pins it;
# Gymnasium 0.28.1 and MuJoCo 2.3.3 as Safety-Gymnasium pins them).
set -euo pipefail
cd "$(dirname "$0")/.."
venv=build/peer-venv
# (Safety-Gymnasium 1.0.0 imports on Python 3.11 only with tests/python/conftest.py's patch)
if [[ ! -x $venv/bin/python ]] ||
  ! "$venv/bin/python" -c "import sys; sys.path.insert(0, 'tests/python'); import conftest, omnisafe" 2> /dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q --upgrade pip
  "$venv/bin/pip" install -q --no-deps safety-gymnasium==1.0.0 omnisafe==0.5.0 gymnasium-robotics==1.2.2 \
    pettingzoo==1.23.1
  "$venv/bin/pip" install -q numpy==1.23.5 pandas==2.0.3 "matplotlib<3.9" "contourpy<1.3" "moviepy<2" torch \
    gymnasium==0.28.1 mujoco==2.3.3 xmltodict pyyaml tensorboard wandb typer seaborn gdown imageio
fi
[[ -x build/saferl ]] || bash scripts/build.sh
python3 scripts/peer_bench.py "$@"
