#!/usr/bin/env bash
# Installs what the tests need (a venv in .venv with maturin, numpy, pytest, ruff; the
# extension built from this checkout) and runs every gate CI runs: rustfmt, clippy with
# warnings denied, rustdoc with warnings denied, ruff, the Rust workspace (unit,
# integration, doc and property tests, incl. the bounded .g parser fuzzing), then pytest
# (with stubtest). Usage: bash scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=scripts/venv.sh
source scripts/venv.sh

# The viewer's browser tests drive Debian's chromium over the DevTools protocol (a
# browser that downloads its own build cannot be fetched here).
if ! command -v chromium >/dev/null 2>&1 && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
  echo "== apt-get install chromium (for the viewer's browser tests)"
  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends chromium) >/dev/null 2>&1 \
    || echo "   chromium could not be installed: the browser tests will skip"
fi

echo "== cargo fmt --check"
cargo fmt --all --check

echo "== cargo clippy (warnings denied)"
cargo clippy --workspace --all-targets --quiet -- -D warnings

echo "== cargo doc (warnings denied)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet

echo "== ruff"
ruff check python tests scripts benches examples

echo "== cargo test (workspace, without the Python binding crate)"
cargo test --workspace --exclude ry_python 2>&1 | tail -n +1

echo "== every crate's example runs"
# Built for the whole workspace in one go, with the features cargo test unified (so no
# dependency is rebuilt); `cargo run -p <crate>` would resolve each crate's features on
# its own and rebuild parry, nalgebra and rapier once per crate. Each runs from target/,
# not from its crate: the examples find their files without a working directory.
cargo build --workspace --exclude ry_python --examples --quiet
examples_dir="$(cargo metadata --format-version 1 --no-deps \
  | python -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')/debug/examples"
for example in ry_graph:read_scene ry_geo:pair_distance ry_kin:fk_jacobian ry_optim:solve_nlp \
  ry_komo:komo_ik ry_render:render ry_sim:simulate ry_plan:find_path; do
  crate=${example%%:*} name=${example#*:}
  (cd target && "$examples_dir/$name" >/dev/null) \
    || { echo "example $name of $crate failed"; exit 1; }
done
echo "8 examples ran"

echo "== build the extension into the venv (dev profile: shares the artifacts above)"
maturin develop --quiet 2>&1 | grep -v '^\s*$' | tail -n 3

echo "== the wheel: abi3, accepted by auditwheel as manylinux"
# Same profile as the extension above, so only packaging happens here; the release wheel
# (`maturin build --release`, or .github/workflows/release.yml) links the same libraries.
rm -rf target/ci-wheel
maturin build --profile dev --quiet --out target/ci-wheel 2>&1 | grep -v '^\s*$' | tail -n 1
wheel=$(ls target/ci-wheel/*.whl)
case "$wheel" in *-abi3-*) ;; *) echo "not an abi3 wheel: $wheel"; exit 1 ;; esac
report=$(auditwheel show "$wheel")
case "$(echo $report)" in
  *'platform tag: "manylinux_'*) ;;
  *) echo "$report"; echo "auditwheel does not accept $wheel as manylinux"; exit 1 ;;
esac
echo "$(basename "$wheel"): auditwheel accepts it as manylinux"

echo "== pytest"
python -m pytest -q tests/python
