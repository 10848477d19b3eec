"""The global parameters: params_add, set_params, params_file, params_print with the
defaults components read, rai.cfg.

params.json was recorded from robotic 0.4.2 by tests/reference/generate_params.py; the
same script runs here on robotic_rs in a fresh interpreter and must print the same text.
"""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import pytest
import robotic_rs as ry

HERE = Path(__file__).resolve().parent
REF = json.loads((HERE.parent / "reference" / "params.json").read_text())


def _generator():
    spec = importlib.util.spec_from_file_location("generate_params", HERE.parent / "reference" / "generate_params.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_params_print_shows_what_is_in_effect_as_robotic() -> None:
    steps = _generator().run(sys.executable, "robotic_rs")
    assert list(steps) == list(REF["steps"])
    for name, text in REF["steps"].items():
        assert steps[name] == text, name


def test_rai_cfg_is_read_first(tmp_path: Path) -> None:
    (tmp_path / "rai.cfg").write_text('message: "from rai.cfg"\nopt/stopEvals: 7\n')
    code = "import robotic_rs as ry; ry.params_add({'k': 1}); ry.params_print(); print(); print(repr(ry.params_get()['opt/stopEvals']))"
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=120, check=True)
    assert r.stdout.splitlines() == ['message: "from rai.cfg"', "opt/stopEvals: 7", "k: 1", "7.0"]  # robotic: 7.0


def test_params_file_errors_name_the_place(tmp_path: Path) -> None:
    bad = tmp_path / "bad.g"
    bad.write_text("x: [1, 2\n")
    with pytest.raises(ry.ParseError, match="bad.g:"):
        ry.params_file(str(bad))
    with pytest.raises((FileNotFoundError, ry.RyError, OSError)):
        ry.params_file(str(tmp_path / "missing.g"))
    with pytest.raises(TypeError, match="dict"):
        ry.params_add([("a", 1)])  # type: ignore[arg-type]


def test_solver_reads_the_opt_parameters_the_user_set() -> None:
    def solve():
        C = ry.Config()
        C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
        komo = ry.KOMO(C, 1, 1, 0, False)
        komo.addObjective([], ry.FS.positionDiff, ["l_gripper", "table"], ry.OT.eq, [1e1], [0.3, 0.2, 0.4])
        komo.addObjective([], ry.FS.jointState, [], ry.OT.sos, [1e-1], C.getJointState())
        return ry.NLP_Solver(komo.nlp(), verbose=0).solve()

    free = solve()
    assert free.feasible and free.evals > 4
    ry.params_add({"opt/stopEvals": 3})
    try:
        assert solve().evals <= 4
    finally:
        ry.params_add({"opt/stopEvals": 1000})
    ry.params_add({"opt/method": "noMethod"})
    try:
        with pytest.raises(ValueError, match="opt/method"):
            solve()
    finally:
        ry.params_add({"opt/method": ""})


def test_params_get_and_clear() -> None:
    ry.params_add({"test/value": 2.5})
    assert ry.params_get("test/value") == 2.5
    assert ry.params_get()["test/value"] == 2.5
    assert ry.get_params("test/missing", 7) == 7
    ry.params_clear()
    assert ry.params_get("test/value") is None
