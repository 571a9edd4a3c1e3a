#!/usr/bin/env bash
# The main job. Until the trainer lands, it runs one full CPO update on a synthetic batch (gradients,
# Fisher-vector products, conjugate gradient, the dual, the line search) and prints every quantity.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/saferl demo "$@"
