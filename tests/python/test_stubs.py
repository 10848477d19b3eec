"""The hand-written stubs (`python/robotic_rs/*.pyi`) match the built module: mypy's
stubtest finds no missing, extra or inconsistent names or signatures."""

from __future__ import annotations

import subprocess
import sys

import pytest


def test_stubtest_finds_no_issues() -> None:
    pytest.importorskip("mypy.stubtest")
    r = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "robotic_rs"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert r.returncode == 0, r.stdout[-4000:] + r.stderr[-2000:]
