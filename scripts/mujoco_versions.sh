#!/usr/bin/env bash
# MuJoCo's own speed in its two builds here: bare mj_step (bench/mj_step_rate.c) on our
# environments' models, compiled against the system's MuJoCo (Debian's, which the C++ library
# and the CLI build on) and against the Python package's (which `pip install .` builds on),
# the two alternating on each model, twice.
#   bash scripts/mujoco_versions.sh [ENV ...]
set -euo pipefail
cd "$(dirname "$0")/.."
[[ -x build/saferl ]] || bash scripts/build.sh
# the test command's virtual environment has the package (Safety-Gymnasium pins 2.3.3); else one of its own
py=build/pyenv/bin/python
if ! { [[ -x $py ]] && "$py" -c "import mujoco" 2> /dev/null; }; then
  py=build/mujoco-venv/bin/python
  [[ -x $py ]] || python3 -m venv build/mujoco-venv
  "$py" -m pip install -q mujoco==2.3.3
fi
pkg=$("$py" -c "import mujoco, os; print(os.path.dirname(mujoco.__file__))")
version=$("$py" -c "import mujoco; print(mujoco.__version__)")
out=build/mujoco-versions
mkdir -p "$out"
cc -O2 bench/mj_step_rate.c -o "$out/system" -lmujoco
cc -O2 bench/mj_step_rate.c -o "$out/python" -I"$pkg/include" "$pkg/libmujoco.so.$version" -Wl,-rpath,"$pkg"
envs=("$@")
((${#envs[@]})) || envs=(PointCircle AntCircle HumanoidCircle SafetyHalfCheetahVelocity-v1 SafetyAntVelocity-v1
  SafetyPointGoal1-v0 SafetyCarGoal1-v0)
echo "| model | round | system's MuJoCo, steps/s | the Python package's | ratio |"
echo "|---|---|---:|---:|---:|"
for round in 1 2; do
  for env in "${envs[@]}"; do
    ./build/saferl envs --xml "$env" > "$out/$env.xml"
    read -r sv system < <("$out/system" "$out/$env.xml" 20000 1000)
    read -r pv python < <("$out/python" "$out/$env.xml" 20000 1000)
    echo "| $env | $round | $system ($sv) | $python ($pv) | $(awk -v a="$system" -v b="$python" 'BEGIN { printf "%.2f", b / a }') |"
  done
done
