#!/usr/bin/env bash
# Installs what the tests need (a venv in .venv with maturin, numpy, pytest; the
# extension built from this checkout) and runs every test: the Rust workspace
# (unit, integration, doc and property tests, incl. the bounded .g parser fuzzing),
# then pytest. Usage: bash scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=scripts/venv.sh
source scripts/venv.sh

echo "== cargo test (workspace, without the Python binding crate)"
cargo test --workspace --exclude ry_python 2>&1 | tail -n +1

echo "== build the extension into the venv (dev profile: shares the artifacts above)"
maturin develop --quiet 2>&1 | grep -v '^\s*$' | tail -n 3

echo "== pytest"
python -m pytest -q tests/python
