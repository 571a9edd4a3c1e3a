#!/usr/bin/env bash
# Installs what is needed, builds, runs every test, then installs the package into a scratch
# prefix and builds and runs a separate consumer project against it with find_package(saferl).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure --parallel "$(nproc)"

prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install build --prefix "$prefix" > /dev/null
cmake -S tests/consumer -B "$prefix/consumer-build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix"
cmake --build "$prefix/consumer-build"
"$prefix/consumer-build/saferl_consumer"
"$prefix/bin/saferl" --version
