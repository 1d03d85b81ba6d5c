#!/usr/bin/env bash
# The declared minimum versions work: a venv with every direct dependency of pyproject.toml at
# its lower bound (constraints from .ci/lower_bounds.py), the project with the extras the test
# suite imports (`.[test]`: server, embeddings, dask and the test tools), then the test suite.
# The lint and type tools of the dev extra are left out: their findings differ by version and
# none of them is imported by the project or its tests.
set -euo pipefail
cd "$(dirname "$0")/.."
venv=.venv-lowest
constraints=$(mktemp)
trap 'rm -f "$constraints"' EXIT
python3 .ci/lower_bounds.py >"$constraints"
python3 -m venv "$venv"
"$venv/bin/python" -m pip install -q -c "$constraints" -e ".[test]"
# Every pinned package that is installed has its lower bound (constraints are enforced, but
# say so in the log, so that a reader sees what was tested).
"$venv/bin/python" - "$constraints" <<'PY'
import sys
from importlib.metadata import PackageNotFoundError, version

from packaging.version import Version  # matplotlib's dependency, so installed here

wrong, shown = [], []
for line in open(sys.argv[1], encoding="utf-8"):
    name, want = line.strip().split("==")
    try:
        got = version(name)
    except PackageNotFoundError:
        continue
    shown.append(f"{name} {got}")
    if Version(got) != Version(want):
        wrong.append(f"{name}: {got} installed, lower bound {want}")
print("lowest versions: " + ", ".join(shown))
if wrong:
    sys.exit("lowest: error: " + "; ".join(wrong))
PY
"$venv/bin/python" -m pytest -q
