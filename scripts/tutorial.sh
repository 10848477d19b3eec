#!/usr/bin/env bash
# The main job on a fresh machine: installs robotic-rs (release wheel built from this
# checkout) into .venv and runs the seed tutorial headless, printing what it computes.
# Usage: bash scripts/tutorial.sh
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=scripts/venv.sh
source scripts/venv.sh
python -m pip install --quiet --disable-pip-version-check .
cd examples && python tutorial1.py
