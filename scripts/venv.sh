# Sourced by the scripts: creates (once) and activates .venv with the build and test tools.
if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
# shellcheck disable=SC1091
source .venv/bin/activate
python -m pip install --quiet --disable-pip-version-check --upgrade pip >/dev/null
python -m pip install --quiet --disable-pip-version-check "maturin>=1.9.4,<2" "numpy>=1.23.2" "pytest>=7"
# The viewer extra (viser, client prebuilt in its wheel), so the viewer tests run too, and
# what the notebook tests need: a kernel, nbclient, a Jupyter server with its proxy.
python -m pip install --quiet --disable-pip-version-check "viser>=1.0" \
  "ipykernel>=6" "nbclient>=0.7" "nbformat>=5" "jupyter-server>=2" "jupyter-server-proxy>=4"
# The URDF tests' registry robot: a UR5 from example-robot-data (a data-only wheel of
# ~130 MB; --no-deps skips its C++ toolchain packages). The Pinocchio cross-check runs
# when `pin` is installed (~900 MB); CI relies on the FK computed by hand from the URDF.
python -m pip install --quiet --disable-pip-version-check --no-deps "example-robot-data>=4"
# mypy's stubtest checks the hand-written .pyi stubs against the built module; ruff lints
# the Python sources (its rules are in pyproject.toml).
python -m pip install --quiet --disable-pip-version-check "mypy>=1.10" "ruff>=0.6"
# The dataset extra (robotic-rs[ray]: ray ~70 MB, pyarrow ~40 MB as wheels), so that
# tests/python/test_dataset.py runs its Ray cluster and Parquet tests here too.
python -m pip install --quiet --disable-pip-version-check "ray>=2.9" "pyarrow>=12"
# auditwheel checks that the wheel is manylinux (scripts/test.sh).
python -m pip install --quiet --disable-pip-version-check "auditwheel>=6"
