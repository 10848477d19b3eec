"""Shared helpers of the Python tests: paths, the recorded reference numbers, loaders.

The reference numbers in tests/reference/*.json come from the real `robotic` 0.4.2
(tests/reference/README.md gives the protocol and the tolerances used here).
"""

from __future__ import annotations

import functools
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import robotic_rs as ry

ROOT = Path(__file__).resolve().parents[2]
REFERENCE_DIR = ROOT / "tests" / "reference"
FIXTURES_DIR = ROOT / "tests" / "fixtures"
GFORMAT_EXAMPLE = REFERENCE_DIR / "fixtures" / "gformat_example" / "scene.g"
TWO_LINK = "two_link_manipulator.g"

# The three Panda scenes recorded in fk_models.json (paths relative to ry.raiPath()).
PANDA_MODELS = ("panda/panda.g", "scenarios/pandaSingle.g", "scenarios/pandasTable.g")

# README.md: FK poses, raw quaternions and Jacobians agree to 1e-9 (plain double chains).
FK_TOL = 1e-9


def _restore_non_finite(x: Any) -> Any:
    """The JSON files write non-finite floats as the strings 'nan', 'inf', '-inf'."""
    if isinstance(x, dict):
        return {k: _restore_non_finite(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_restore_non_finite(v) for v in x]
    if x in ("nan", "inf", "-inf"):
        return float(x)
    return x


@functools.cache
def load_reference(name: str) -> dict[str, Any]:
    """tests/reference/<name>.json, parsed once per session."""
    with open(REFERENCE_DIR / f"{name}.json", encoding="utf-8") as f:
        data: dict[str, Any] = _restore_non_finite(json.load(f))
    return data


def load_model(rel: str, prefix: str | None = None) -> ry.Config:
    """A fresh configuration with one model file (a path relative to ry.raiPath())."""
    C = ry.Config()
    C.addFile(ry.raiPath(rel), prefix)
    return C


def load_file(path: Path | str) -> ry.Config:
    C = ry.Config()
    C.addFile(str(path))
    return C


def assert_close(actual: Any, expected: Any, tol: float, what: str = "") -> None:
    """Absolute-tolerance comparison with the offending entry in the message."""
    a = np.asarray(actual, dtype=float)
    e = np.asarray(expected, dtype=float)
    assert a.shape == e.shape, f"{what}: shape {a.shape}, expected {e.shape}"
    np.testing.assert_allclose(a, e, rtol=0.0, atol=tol, err_msg=what)


def get_frame(C: ry.Config, name: str) -> ry.Frame:
    """The frame of this name (the test fails if it does not exist)."""
    f = C.getFrame(name, False)
    assert f is not None, f"no frame '{name}' in {C.getFrameNames()}"
    return f


def parent_name(f: ry.Frame) -> str | None:
    p = f.getParent()
    return None if p is None else p.name


def rotation_from_quaternion(q: Any) -> np.ndarray:
    """behaviour.md §K2: the rotation matrix of a unit quaternion (w, x, y, z)."""
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def quat_axis_angle(axis: Any, angle: float) -> np.ndarray:
    """(cos θ/2, sin θ/2 · n) for the unit axis n."""
    n = np.asarray(axis, dtype=float)
    n = n / np.linalg.norm(n)
    return np.r_[np.cos(angle / 2), np.sin(angle / 2) * n]


def quat_mul(a: Any, b: Any) -> np.ndarray:
    """Hamilton product a ⊗ b of (w, x, y, z) quaternions."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ]
    )


def same_rotation(q1: Any, q2: Any, tol: float) -> bool:
    """q and −q are the same rotation."""
    a = np.asarray(q1, dtype=float)
    b = np.asarray(q2, dtype=float)
    return bool(min(np.abs(a - b).max(), np.abs(a + b).max()) < tol)


@pytest.fixture
def panda() -> ry.Config:
    """A fresh panda/panda.g at its home pose."""
    return load_model("panda/panda.g")


@pytest.fixture(scope="session")
def fk_reference() -> dict[str, Any]:
    return load_reference("fk_models")["models"]
