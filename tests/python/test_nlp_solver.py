"""NLP_Factory, NLP_Solver and SolverReturn against behaviour.md §O2–§O4 and the numbers recorded
from robotic 0.4.2 (tests/reference/komo.json `textbook`, `ik_transX`).

The textbook problem (behaviour.md §O4): min (x−1)² + (y−1)² s.t. x + y − 1 ≤ 0, x − y − 0.2 = 0,
bounds [−2, 2]², start (0, 0); exact optimum (0.6, 0.4) with multipliers (ineq 1, eq −0.2)
(stationarity: 2(x−1) + μ + λ = 0, 2(y−1) + μ − λ = 0).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import robotic_rs as ry
from conftest import assert_close, load_reference

# README.md: textbook NLP x within 2e-3 of the recorded x; eq/ineq below 1e-2.
X_TOL = 2e-3
TYPES = [ry.OT.sos, ry.OT.sos, ry.OT.ineq, ry.OT.eq]
STR_RE = re.compile(
    r"^\{ time: (?P<time>\S+), evals: (?P<evals>\d+), done: (?P<done>[01]), feasible: (?P<feasible>[01]), "
    r"eq: (?P<eq>\S+), ineq: (?P<ineq>\S+), sos: (?P<sos>\S+), f: (?P<f>\S+), x-dim: \[(?P<xdim>\d+)\] \}$"
)


@pytest.fixture(scope="module")
def ref() -> dict[str, Any]:
    return load_reference("komo")


def textbook_eval(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    phi = np.array([x[0] - 1.0, x[1] - 1.0, x[0] + x[1] - 1.0, x[0] - x[1] - 0.2])
    J = np.array([[1.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, -1.0]])
    return phi, J


def textbook_factory() -> ry.NLP_Factory:
    p = ry.NLP_Factory()
    p.setDimension(2)
    p.setBounds([-2.0, -2.0], [2.0, 2.0])
    p.setTypes(TYPES)
    p.setEvalCallback(textbook_eval)
    return p


class Textbook:
    """A plain Python problem for setPyProblem (behaviour.md §O2)."""

    dimension = 2
    types = TYPES
    bounds = np.array([[-2.0, -2.0], [2.0, 2.0]])

    def __init__(self) -> None:
        self.calls = 0

    def evaluate(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        self.calls += 1
        return textbook_eval(x)


def check_optimum(ret: ry.SolverReturn, tol: float = 1e-3) -> None:
    assert ret.feasible, str(ret)
    assert_close(ret.x, [0.6, 0.4], tol, "x")
    assert ret.eq <= 1e-3 and ret.ineq <= 1e-3, str(ret)
    # sos at the optimum: 0.4² + 0.6² = 0.52
    assert ret.sos == pytest.approx(0.52, abs=5e-3)


# --- textbook problem ----------------------------------------------------------------------


def test_textbook_through_nlp_factory_default_method() -> None:
    s = ry.NLP_Solver().setProblem(textbook_factory()).setOptions(verbose=0)
    ret = s.setInitialization([0.0, 0.0]).solve()
    check_optimum(ret)
    assert_close(s.x, ret.x, 0.0)
    # multipliers: inequality 1, equality −0.2, none for the cost entries; the default's
    # augmented Lagrangian stops (by RAI's rules) with them to about 2 %
    assert_close(s.dual, [0.0, 0.0, 1.0, -0.2], 2e-2, "dual")


def test_textbook_sqp_reaches_exact_multipliers() -> None:
    # OptMethod has robotic's members only; our SQP is value 100
    s = ry.NLP_Solver().setProblem(textbook_factory()).setOptions(verbose=0).setSolver(100)
    ret = s.setInitialization([0.0, 0.0]).solve()
    check_optimum(ret, 1e-6)
    assert ret.eq <= 1e-6 and ret.ineq <= 1e-6, str(ret)
    assert_close(s.dual, [0.0, 0.0, 1.0, -0.2], 1e-6, "dual")


def test_textbook_through_set_py_problem() -> None:
    prob = Textbook()
    s = ry.NLP_Solver()
    s.setPyProblem(prob)
    s.setOptions(verbose=0)
    ret = s.setInitialization([0.0, 0.0]).solve()
    check_optimum(ret)
    assert prob.calls == ret.evals > 0


def test_textbook_constructor_with_problem() -> None:
    ret = ry.NLP_Solver(textbook_factory(), verbose=0).setInitialization([0.0, 0.0]).solve()
    check_optimum(ret)


@pytest.mark.parametrize("method", ["AugmentedLag", "SquaredPenalty", "LogBarrier"])
def test_textbook_rai_methods_match_reference(ref: dict[str, Any], method: str) -> None:
    want = ref["textbook"][method]
    s = ry.NLP_Solver().setProblem(textbook_factory()).setOptions(verbose=0)
    s.setSolver(getattr(ry.OptMethod, method))
    ret = s.setInitialization([0.0, 0.0]).solve()
    assert ret.feasible == want["ret"]["feasible"]
    assert ret.eq < 1e-2 and ret.ineq < 1e-2, str(ret)
    # The penalty methods stop by robotic's rules, so they end where robotic ends (its
    # LogBarrier 5e-3 away from the optimum).
    assert_close(ret.x, want["ret"]["x"], X_TOL, "x")
    assert ret.sos == pytest.approx(want["ret"]["sos"], rel=0.05)
    if method == "AugmentedLag":
        assert_close(s.dual, want["dual"], 1e-2, "dual")


def test_infeasible_problem_is_reported_infeasible() -> None:
    # x = 0 and x = 1 at once: the least violation is Σ|h| = 1.
    def f(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return np.array([x[0], x[0] - 1.0, 0.1 * x[1]]), np.array([[1.0, 0.0], [1.0, 0.0], [0.0, 0.1]])

    p = ry.NLP_Factory()
    p.setDimension(2)
    p.setBounds([-2.0, -2.0], [2.0, 2.0])
    p.setTypes([ry.OT.eq, ry.OT.eq, ry.OT.sos])
    p.setEvalCallback(f)
    ret = ry.NLP_Solver(p, verbose=0).setInitialization([0.3, 0.3]).solve()
    assert not ret.feasible, str(ret)
    assert ret.eq == pytest.approx(1.0, abs=1e-2)
    assert 0.0 - 1e-6 <= ret.x[0] <= 1.0 + 1e-6
    # An inequality outside the bounds: x ≥ 3 with x ≤ 2.
    p2 = ry.NLP_Factory()
    p2.setDimension(1)
    p2.setBounds([-2.0], [2.0])
    p2.setTypes([ry.OT.ineq])
    p2.setEvalCallback(lambda x: (np.array([3.0 - x[0]]), np.array([[-1.0]])))
    ret2 = ry.NLP_Solver(p2, verbose=0).setInitialization([0.0]).solve()
    assert not ret2.feasible, str(ret2)
    assert ret2.x[0] == pytest.approx(2.0, abs=1e-6)
    assert ret2.ineq == pytest.approx(1.0, abs=1e-6)


def test_unconstrained_problem_and_bounds() -> None:
    # min (x − 3)²: the bound x ≤ 2 is active.
    p = ry.NLP_Factory()
    p.setDimension(1)
    p.setBounds([-2.0], [2.0])
    p.setTypes([ry.OT.sos])
    p.setEvalCallback(lambda x: (np.array([x[0] - 3.0]), np.array([[1.0]])))
    ret = ry.NLP_Solver(p, verbose=0).setInitialization([0.0]).solve()
    assert ret.feasible and ret.eq == 0.0 and ret.ineq == 0.0
    assert ret.x[0] == pytest.approx(2.0, abs=1e-6)
    assert ret.sos == pytest.approx(1.0, abs=1e-5)


# --- KOMO IK, warm start --------------------------------------------------------------------


def transx_komo(tmp_path: Path, ref: dict[str, Any]) -> ry.KOMO:
    """komo.json protocol.ik_transX: sos (x−2)² + x² → x = 1."""
    p = tmp_path / "transx.g"
    p.write_text(ref["protocol"]["transX_scene"])
    C = ry.Config()
    C.addFile(str(p))
    C.setJointState([0.5])
    komo = ry.KOMO(C, 1, 1, 0, False)
    komo.addObjective([], ry.FS.position, ["e"], ry.OT.sos, [1.0], [2, 0, 0])
    komo.addObjective([], ry.FS.jointState, [], ry.OT.sos, [1.0])
    return komo


def test_komo_ik_transx_matches_reference(tmp_path: Path, ref: dict[str, Any]) -> None:
    want = ref["ik_transX"]
    komo = transx_komo(tmp_path, ref)
    ret = ry.NLP_Solver(komo.nlp(), verbose=0).solve()
    assert ret.feasible == want["ret"]["feasible"] and ret.done
    assert abs(ret.x[0] - 1.0) < X_TOL and abs(ret.x[0] - want["ret"]["x"][0]) < X_TOL
    assert ret.sos == pytest.approx(want["ret"]["sos"], rel=0.05)
    assert_close(komo.getPath(), [ret.x], 0.0)


def test_second_solve_warm_starts(tmp_path: Path, ref: dict[str, Any]) -> None:
    komo = transx_komo(tmp_path, ref)
    s = ry.NLP_Solver(komo.nlp(), verbose=0)
    first = s.solve()
    second = s.solve()
    # From the previous solution, without new initialization noise (robotic takes 6 and
    # then 7 evaluations here, so only the result is compared).
    assert abs(second.x[0] - first.x[0]) < 1e-3
    assert abs(second.x[0] - 1.0) < X_TOL
    resampled = s.solve(resampleInitialization=1)
    assert abs(resampled.x[0] - 1.0) < X_TOL


# --- options --------------------------------------------------------------------------------


def options(s: ry.NLP_Solver) -> dict[str, Any]:
    o = s.getOptions()
    return o if isinstance(o, dict) else o.dict()


RAI_OPTION_DEFAULTS = {
    "stopTolerance": 0.01,
    "stopFTolerance": 0.0001,
    "stopGTolerance": -1.0,
    "stopEvals": 1000,
    "stopInners": 1000,
    "stopOuters": 1000,
    "stepMax": 0.2,
    "damping": 1.0,
    "stepInc": 1.5,
    "stepDec": 0.5,
    "wolfe": 0.01,
    "muInit": 1.0,
    "muInc": 5.0,
    "muMax": 10000.0,
    "muLBInit": 0.1,
    "muLBDec": 0.2,
    "lambdaMax": -1.0,
}


def test_set_options_chains_and_resets_to_defaults() -> None:
    s = ry.NLP_Solver()
    o = options(s)
    assert o["verbose"] == 1  # NLP_Solver() has verbose 1
    for k, v in RAI_OPTION_DEFAULTS.items():
        assert o[k] == pytest.approx(v), k
    assert options(ry.NLP_Solver(textbook_factory()))["verbose"] == 0
    r = s.setOptions(damping=2.0, verbose=0)
    assert r is s
    assert options(s)["damping"] == 2.0 and options(s)["verbose"] == 0
    # setOptions sets all options: omitted ones revert to the defaults (verbose to 1).
    s.setOptions(stopTolerance=1e-3)
    o = options(s)
    assert o["stopTolerance"] == 1e-3 and o["damping"] == 1.0 and o["verbose"] == 1
    assert ry.NLP_Solver().setProblem(textbook_factory()).setOptions(stopTolerance=1e-2, verbose=0) is not None
    with pytest.raises(TypeError):
        s.setOptions(noSuchOption=1)


def test_get_options_returns_options_object() -> None:
    o = ry.NLP_Solver().getOptions()
    assert isinstance(o, ry.NLP_SolverOptions)
    assert set(o.dict()) == {"verbose", *RAI_OPTION_DEFAULTS}
    assert o.set_damping(2.0) is o and o.dict()["damping"] == 2.0


def test_set_options_method_and_set_solver() -> None:
    s = ry.NLP_Solver(textbook_factory(), verbose=0)
    s.setOptions(verbose=0, method=ry.OptMethod.SquaredPenalty)
    ret_sp = s.setInitialization([0.0, 0.0]).solve()
    s2 = ry.NLP_Solver(textbook_factory(), verbose=0).setSolver(ry.OptMethod.SquaredPenalty)
    ret_sp2 = s2.setInitialization([0.0, 0.0]).solve()
    assert_close(ret_sp.x, ret_sp2.x, 0.0)
    assert ret_sp.evals == ret_sp2.evals


# --- SolverReturn ---------------------------------------------------------------------------


def test_solver_return_fields_dict_and_str(ref: dict[str, Any]) -> None:
    ret = ry.NLP_Solver(textbook_factory(), verbose=0).setOptions(verbose=0).setInitialization([0.0, 0.0]).solve()
    assert isinstance(ret, ry.SolverReturn)
    assert isinstance(ret.x, np.ndarray) and ret.x.shape == (2,)
    assert isinstance(ret.done, bool) and isinstance(ret.feasible, bool)
    assert isinstance(ret.evals, int) and ret.evals > 0
    for k in ("eq", "ineq", "sos", "f", "time"):
        assert isinstance(getattr(ret, k), float), k
    assert ret.time >= 0.0 and ret.f == 0.0
    d = ret.dict()
    want_dict = ref["textbook"]["AugmentedLag"]["ret"]["dict"]
    assert list(d) == list(want_dict) == ["evals", "time", "done", "feasible", "f", "sos", "ineq", "eq"]
    for k in d:
        assert d[k] == getattr(ret, k), k
    # str(ret): `{ time: ..., evals: ..., done: 1, feasible: 1, eq: ..., ineq: ..., sos: ..., f: ..., x-dim: [n] }`
    s = str(ret)
    for recorded in (ref["textbook"][m]["ret"]["str"] for m in ("AugmentedLag", "LogBarrier", "SquaredPenalty")):
        assert STR_RE.match(recorded), recorded
    m = STR_RE.match(s)
    assert m, s
    assert int(m["evals"]) == ret.evals and m["done"] == "1" and m["feasible"] == "1" and m["xdim"] == "2"
    for k in ("eq", "ineq", "sos", "f"):
        # %g: 6 significant digits
        assert float(m[k]) == pytest.approx(getattr(ret, k), rel=1e-5, abs=1e-300), k
    assert repr(ret) != s


def test_trace_of_errors_and_x() -> None:
    s = ry.NLP_Solver(textbook_factory(), verbose=0)
    s.setTracing(trace_x=True, trace_errs=True)
    ret = s.setInitialization([0.0, 0.0]).solve()
    errs = s.getTrace_errs()
    xs = s.getTrace_x()
    assert errs.shape == (ret.evals, 4) and xs.shape == (ret.evals, 2)
    # the first evaluation is the start point (0, 0): sos 2, ineq 0, eq |−0.2|
    assert_close(xs[0], [0.0, 0.0], 0.0)
    assert_close(errs[0], [0.0, 2.0, 0.0, 0.2], 1e-12)


def test_rnd_seed_reproduces_komo_solves(tmp_path: Path, ref: dict[str, Any]) -> None:
    results = []
    for _ in range(2):
        ry.rnd_seed(3)
        komo = transx_komo(tmp_path, ref)
        results.append(ry.NLP_Solver(komo.nlp(), verbose=0).solve().x)
    assert results[0].tobytes() == results[1].tobytes()
