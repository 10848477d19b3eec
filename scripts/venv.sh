# Sourced by the scripts: creates (once) and activates .venv with the build and test tools.
if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
# shellcheck disable=SC1091
source .venv/bin/activate
python -m pip install --quiet --disable-pip-version-check --upgrade pip >/dev/null
python -m pip install --quiet --disable-pip-version-check "maturin>=1.9.4,<2" "numpy>=1.22" "pytest>=7"
