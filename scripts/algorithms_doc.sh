#!/usr/bin/env bash
# Writes the registry's table (saferl algos --markdown) into docs/algorithms.md between its markers.
set -euo pipefail
cd "$(dirname "$0")/.."
table=$(./build/saferl algos --markdown)
python3 - "$table" <<'PY'
import sys
path = "docs/algorithms.md"
text = open(path).read()
begin, end = "<!-- generated: saferl algos --markdown -->\n", "<!-- end of generated table -->"
a, b = text.index(begin) + len(begin), text.index(end)
open(path, "w").write(text[:a] + sys.argv[1] + "\n" + text[b:])
PY
