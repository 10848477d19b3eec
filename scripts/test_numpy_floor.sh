#!/usr/bin/env bash
# Checks the numpy floor that pyproject.toml declares: a fresh venv with exactly that
# numpy, the wheel scripts/test.sh built (target/ci-wheel), and the pytest files of the
# core API (configurations, frames, features, KOMO, solvers, rendering, round trips).
# Usage: bash scripts/test.sh (once, for the wheel); then bash scripts/test_numpy_floor.sh
set -euo pipefail
cd "$(dirname "$0")/.."
floor=$(python3 -c 'import re, tomllib; d = tomllib.load(open("pyproject.toml", "rb"))
print(next(re.sub(r"^numpy>=", "", x) for x in d["project"]["dependencies"] if x.startswith("numpy")))')
wheel=$(ls target/ci-wheel/*.whl)
venv=$(mktemp -d)/venv
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check "numpy==$floor" "pytest>=7"
"$venv/bin/pip" install --quiet --disable-pip-version-check --no-deps "$wheel"
echo "== pytest with numpy $floor"
"$venv/bin/python" -m pytest -q -p no:cacheprovider tests/python/test_config.py \
  tests/python/test_features.py tests/python/test_frame.py tests/python/test_komo.py \
  tests/python/test_nlp_solver.py tests/python/test_enums.py tests/python/test_errors.py \
  tests/python/test_models_fk.py tests/python/test_render.py tests/python/test_roundtrip.py \
  tests/python/test_collisions.py
