"""The optimizer problem corpus (benches/corpus/) and its runner: deterministic problems, a
recorded robotic file that matches them, the target checks, and records from robotic_rs."""

import json
import os
import sys

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "benches"))

import bench_corpus  # noqa: E402
import corpus  # noqa: E402
import robotic_rs as ry  # noqa: E402
from corpus import common  # noqa: E402

REFERENCE = os.path.join(ROOT, "benches", "corpus", "reference_robotic.json")


def test_specs_are_deterministic_unique_and_enough():
    total = 0
    for name in corpus.CLASSES:
        a, b = corpus.specs(name), corpus.specs(name)
        assert json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True), name
        ids = [s["id"] for s in a]
        assert len(set(ids)) == len(ids), name
        quick = corpus.specs(name, quick=True)
        assert 0 < len(quick) < len(a) and all(s in a for s in quick), name
        total += len(a)
    assert total >= 200


def test_recorded_robotic_file_matches_the_corpus():
    with open(REFERENCE) as f:
        ref = json.load(f)
    assert ref["generator"]["robotic"].startswith("0.4.2")
    assert set(ref["classes"]) == set(corpus.CLASSES)
    for name, data in ref["classes"].items():
        hashes = {s["id"]: corpus.spec_hash(s) for s in corpus.specs(name)}
        assert data["records"], name
        for iid, rec in data["records"].items():
            assert hashes[rec["spec"]] == rec["spec_hash"], (name, iid)
            for key in ("evals", "eq", "ineq", "sos", "feasible", "rai_rule", "geom_ok", "agree", "solve_s", "build_s"):
                assert key in rec, (name, iid, key)
            assert rec["rai_rule"] == (rec["eq"] < 0.1 and rec["ineq"] < 0.1)
            assert rec["judge"] == "robotic_rs" and "geom_own" in rec, (name, iid)
        # every problem of the class has a record or a recorded error (IK skips low targets)
        seen = {r["spec"] for r in data["records"].values()} | set(data["errors"])
        if name != "ik":
            assert seen == set(hashes), name


def _rec(evals, feasible, geom_ok=None, expect=None, t=1e-3):
    r = {
        "evals": evals,
        "eq": 0.0 if feasible else 1.0,
        "ineq": 0.0,
        "feasible": feasible,
        "rai_rule": feasible,
        "geom_ok": feasible if geom_ok is None else geom_ok,
        "solve_s": t,
        "build_s": 0.0,
    }
    r["agree"] = r["feasible"] == r["geom_ok"]
    if expect is not None:
        r["expect"] = expect
    return r


def test_class_summary_checks_the_issue_targets():
    rai = {"a": _rec(10, True, t=4e-3), "b": _rec(10, True, t=4e-3), "c": _rec(10, False, expect=False, t=4e-3)}
    rs = {"a": _rec(10, True, t=1e-3), "b": _rec(10, True, t=1e-3), "c": _rec(20, False, expect=False, t=1e-3)}
    s = bench_corpus.class_summary("x", rs, rai)
    assert s["checks"] == {"feas": True, "time": True, "evals": True, "infeas": True, "agree": True}
    assert s["time_ratio"] == pytest.approx(0.25)

    rs["a"] = _rec(25, True, t=1e-3)  # more than 2x robotic's evaluations
    rs["b"] = _rec(10, False, geom_ok=True, t=1e-3)  # infeasible where robotic is not, flag != geometry
    rs["c"] = _rec(40, False, expect=False, t=1e-3)  # beyond 3x robotic's evaluations
    s = bench_corpus.class_summary("x", rs, rai)
    assert s["evals_over"] == 2 and s["infeas_bad"] == 1
    assert s["checks"] == {"feas": False, "time": True, "evals": False, "infeas": False, "agree": False}
    assert "rs infeasible where rai is feasible" in bench_corpus.problem_failures(rs["b"], rai["b"])

    del rs["a"]  # a problem the package could not run counts as a failure
    s = bench_corpus.class_summary("x", rs, rai)
    assert s["na_rs"] == 1 and s["rule_rs"] == 0.0


def test_segment_distance_against_sampling():
    rng = np.random.default_rng(0)
    for _ in range(50):
        p0, p1, q0, q1 = rng.normal(size=(4, 3))
        s = np.linspace(0, 1, 401)
        a = p0 + s[:, None] * (p1 - p0)
        b = q0 + s[:, None] * (q1 - q0)
        brute = np.min(np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2))
        d = common.segment_distance(p0, p1, q0, q1)
        assert d <= brute + 1e-12 and d == pytest.approx(brute, abs=5e-3)


@pytest.mark.parametrize("name", ["ik", "infeasible"])
def test_robotic_rs_records_and_checks_a_problem(name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    out = {}
    for spec in corpus.specs(name):
        if name == "infeasible" and spec["kind"] != "limits":
            continue
        corpus.CLASSES[name][1](ry, spec, lambda iid, rec, komo, s=spec: out.setdefault(iid, (s, rec, komo)))
        if out:
            break  # (IK skips targets below z = 0.75)
    ((spec, rec, komo),) = out.values()
    assert rec["evals"] > 0 and rec["solve_s"] > 0
    X, q = common.path_arrays(komo)
    geom, tols = corpus.CLASSES[name][2](ry, spec, rec, X, q)
    common.judge(rec, geom, tols)
    if name == "ik":
        assert rec["feasible"] and rec["geom_ok"] and rec["agree"] and geom["pos"] < 1e-2
        C = common.make_scene(ry, [])
        C.setJointState(q[-1])
        assert np.linalg.norm(C.getFrame("l_gripper").getPosition() - rec["target"]) == pytest.approx(
            geom["pos"], abs=1e-9
        )
    else:
        # a joint target outside the limits: nothing can meet both
        assert rec["expect"] is False and not rec["feasible"] and not rec["geom_ok"] and geom["q_err"] > 0.05
