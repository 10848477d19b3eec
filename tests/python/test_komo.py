"""KOMO and its NLP view against behaviour.md §O and the numbers recorded from robotic 0.4.2
(tests/reference/komo.json; README there for protocol and tolerances).

Covered: the behaviour.md §O5 phi layout through `komo.nlp()` (dimension, bounds, types, phi, the sparse
(nnz, 3) triplets), the §O1.3 control objectives, the path accessors, feature and objective
names, error traces, `report()` (compared with robotic's report of the komo_1_intro
problem), the deprecated `KOMO()` + `setTiming` + `setConfig` construction, path
initializations, `updateRootObjects`, and the errors for a too large order and an
unknown frame.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
import robotic_rs as ry
from conftest import assert_close, load_reference

# README.md: NLP / KOMO evaluation (phi, J, types) is deterministic → 1e-9.
EVAL_TOL = 1e-9

WAYPOINTS = {"way1": [0.4, 0.2, 1.0], "way2": [0.4, 0.2, 1.4], "way3": [-0.4, 0.2, 1.0], "way4": [-0.4, 0.2, 1.4]}


@pytest.fixture(scope="module")
def ref() -> dict[str, Any]:
    return load_reference("komo")


def scene(tmp_path: Path, text: str) -> ry.Config:
    p = tmp_path / "scene.g"
    p.write_text(text)
    C = ry.Config()
    C.addFile(str(p))
    return C


def transx(tmp_path: Path, ref: dict[str, Any], variant: str) -> ry.Config:
    """The komo.json transX scene; `setJointState` variant: q = .5 set after loading."""
    if variant == "setJointState":
        C = scene(tmp_path, ref["protocol"]["transX_scene"])
        C.setJointState([0.5])
    else:
        C = scene(tmp_path, ref["protocol"]["transX_scene_q_in_file"])
    return C


def phi_layout_komo(C: ry.Config) -> ry.KOMO:
    """komo.json protocol.phi_layout (behaviour.md §O5)."""
    komo = ry.KOMO(C, 2, 2, 2, False)
    komo.addControlObjective([], 0, 1.0)
    komo.addControlObjective([], 2, 1.0)
    komo.addObjective([1], ry.FS.position, ["e"], ry.OT.eq, [1.0], [1, 0, 0])
    komo.addObjective([0.5, 1.5], ry.FS.position, ["e"], ry.OT.ineq, [1.0], [3, 0, 0])
    komo.addObjective([2], ry.FS.position, ["e"], ry.OT.sos, [1.0], [], order=1)
    return komo


def dense_from_triplets(J: np.ndarray, m: int, n: int) -> np.ndarray:
    assert J.ndim == 2 and J.shape[1] == 3, f"triplets expected as (nnz, 3), got {J.shape}"
    D = np.zeros((m, n))
    for r, c, v in J:
        assert float(r).is_integer() and float(c).is_integer()
        assert 0 <= r < m and 0 <= c < n, (r, c)
        D[int(r), int(c)] += v
    return D


def waypoint_komo() -> tuple[ry.Config, ry.KOMO]:
    """komo.json protocol.waypoints (komo_1_intro), not solved."""
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    for name, pos in WAYPOINTS.items():
        C.addFrame(name).setShape(ry.ST.marker, [0.1]).setPosition(pos)
    komo = ry.KOMO(C, 4, 10, 2, False)
    komo.addControlObjective([], 0, 1e-1)
    komo.addControlObjective([], 2, 1e0)
    for i, name in enumerate(WAYPOINTS):
        komo.addObjective([i + 1], ry.FS.positionDiff, ["l_gripper", name], ry.OT.eq, [1e1])
    komo.addObjective([4], ry.FS.jointState, [], ry.OT.eq, [1e1], [], order=1)
    return C, komo


# --- behaviour.md §O5 through komo.nlp() -------------------------------------------------------


@pytest.mark.parametrize("variant", ["setJointState", "q_in_file"])
def test_phi_layout_matches_reference(tmp_path: Path, ref: dict[str, Any], variant: str) -> None:
    want = ref["phi_layout"][variant]
    C = transx(tmp_path, ref, variant)
    assert_close(C.getJointState(), want["q_before"], EVAL_TOL)
    komo = phi_layout_komo(C)
    nlp = komo.nlp()
    assert nlp.getDimension() == want["dimension"] == 4
    assert nlp.dimension == 4
    assert_close(nlp.getBounds(), want["bounds"], 0.0, "bounds")
    assert [t.name for t in nlp.getTypes()] == want["types"]
    assert all(isinstance(t, ry.OT) for t in nlp.getTypes())
    phi, J = nlp.evaluate(want["x"])
    assert_close(phi, want["phi"], EVAL_TOL, "phi")
    # Sparse triplets (row, col, value); robotic also lists structural zeros (34 rows
    # here), so compare the matrix they describe, not the count.
    assert J.shape[1] == 3 and J.shape[0] <= want["J_triplets_shape"][0]
    assert_close(dense_from_triplets(J, len(phi), 4), want["J_dense"], EVAL_TOL, "J")
    assert komo.getT() == want["T"]
    assert_close(komo.getPathTau(), want["tau"], EVAL_TOL)
    assert komo.getFeatureNames() == want["feature_names"]["value"]


def test_nlp_evaluate_sets_the_path(tmp_path: Path, ref: dict[str, Any]) -> None:
    komo = phi_layout_komo(transx(tmp_path, ref, "setJointState"))
    nlp = komo.nlp()
    nlp.evaluate([1, 2, 3, 4])
    assert_close(komo.getPath(), [[1], [2], [3], [4]], 0.0)
    assert komo.getPath().shape == (4, 1)
    # Each nlp() is a new view of the same problem.
    other = komo.nlp()
    assert other is not nlp
    assert other.getDimension() == 4
    phi2, _ = other.evaluate([1, 2, 3, 4])
    phi1, _ = nlp.evaluate([1, 2, 3, 4])
    assert_close(phi1, phi2, 0.0)
    with pytest.raises((RuntimeError, ValueError)):
        nlp.evaluate([1, 2, 3])


def test_summarize_errors_of_phi_layout(tmp_path: Path, ref: dict[str, Any]) -> None:
    komo = phi_layout_komo(transx(tmp_path, ref, "setJointState"))
    nlp = komo.nlp()
    phi, _ = nlp.evaluate([1, 2, 3, 4])
    # behaviour.md §O1.2: [f, sos, ineq, eq]; sos = 1+4+9+16 + 2·2 + 4, eq = |2−1|, ineq = 0.
    assert_close(nlp.summarizeErrors(phi), [0.0, 38.0, 0.0, 1.0], EVAL_TOL)


@pytest.mark.parametrize(
    "case",
    [
        "order0_scale1_setJointState",
        "order1_scale2_setJointState",
        "order0_scale1_q_in_file",
        "order1_scale2_q_in_file",
        "order0_scale1_ctrlH3_q_in_file",
        "order1_scale1_ctrlH3_q_in_file",
    ],
)
def test_control_objectives_match_reference(tmp_path: Path, ref: dict[str, Any], case: str) -> None:
    want = ref["control"][case]
    if "ctrlH3" in case:
        proto = ref["protocol"]["control"]
        text = proto[proto.index('"') + 1 : proto.rindex('"')].encode().decode("unicode_escape")
        assert "ctrl_H: 3" in text
        C = scene(tmp_path, text)
    else:
        C = transx(tmp_path, ref, "setJointState" if case.endswith("setJointState") else "q_in_file")
    komo = ry.KOMO(C, 1, 2, 1, False)
    komo.addControlObjective([], want["order"], want["scale"])
    nlp = komo.nlp()
    assert nlp.getDimension() == want["dimension"]
    assert_close(nlp.getBounds(), want["bounds"], 0.0)
    assert [t.name for t in nlp.getTypes()] == want["types"]
    phi, J = nlp.evaluate(want["x"])
    assert_close(phi, want["phi"], EVAL_TOL, "phi")
    assert_close(dense_from_triplets(J, 2, 2), want["J_dense"], EVAL_TOL, "J")
    assert komo.getFeatureNames() == want["feature_names"]["value"]


# --- path accessors ------------------------------------------------------------------------


def test_path_accessors_shapes_and_consistency() -> None:
    C = ry.Config()
    C.addFile(ry.raiPath("panda/panda.g"))
    n = C.getJointDimension()
    nf = len(C.getFrameNames())
    komo = ry.KOMO(C, 2.5, 3, 2, False)
    assert komo.getT() == 8  # behaviour.md §O1: ceil(2.5·3)
    assert_close(komo.getPathTau(), [1 / 3] * 8, EVAL_TOL)
    rng = np.random.default_rng(0)
    lo, hi = C.getJointLimits()
    path = rng.uniform(lo, hi, size=(8, n))
    komo.initWithPath(path)
    assert_close(komo.getPath(), path, 0.0)
    frames = komo.getPathFrames()
    assert frames.shape == (8, nf, 7)
    for t in (0, 5):
        C.setJointState(path[t])
        assert_close(frames[t], C.getFrameState(), EVAL_TOL, f"getPathFrames[{t}]")
        assert_close(komo.getFrameState(t), C.getFrameState(), EVAL_TOL, f"getFrameState({t})")
    # dofIndices are frame IDs of joints (C.getJointIDs()).
    ids = C.getJointIDs()
    assert_close(komo.getPath([ids[1], ids[3]]), path[:, [1, 3]], 0.0)
    komo.initWithConstant(path[2])
    assert_close(komo.getPath(), np.tile(path[2], (8, 1)), 0.0)


def test_getpath_is_the_solution() -> None:
    C = ry.Config()
    C.addFile(ry.raiPath("panda/panda.g"))
    komo = ry.KOMO(C, 1, 3, 1, False)
    komo.addControlObjective([], 1, 1.0)
    komo.addObjective([1], ry.FS.position, ["gripper"], ry.OT.eq, [1e1], [0.3, 0.2, 0.7])
    ret = ry.NLP_Solver(komo.nlp(), verbose=0).solve()
    assert ret.feasible
    assert_close(komo.getPath(), np.reshape(ret.x, (3, 7)), 0.0)


def test_objective_names_and_error_traces(tmp_path: Path, ref: dict[str, Any]) -> None:
    komo = phi_layout_komo(transx(tmp_path, ref, "setJointState"))
    komo.nlp().evaluate([1, 2, 3, 4])
    # robotic 0.4.2 on this problem: one name per objective, the order suffix before the frames.
    assert komo.info_objectiveNames() == [
        "F_qItself[slider,base]",
        "F_qItself/acc[slider,base]",
        "F_Position[e]",
        "F_Position[e]",
        "F_Position/vel[e]",
    ]
    tr = komo.info_objectiveErrorTraces()
    assert tr.shape == (4, 5)  # (T × O)
    # per slice: sos q², sos acc (√2)², eq |q − 1| at slice 1, ineq max(0, q − 3) = 0, sos vel² at 3
    want = [[1, 2, 0, 0, 0], [4, 2, 1, 0, 0], [9, 0, 0, 0, 0], [16, 0, 0, 0, 4]]
    assert_close(tr, want, EVAL_TOL)


# --- report() -----------------------------------------------------------------------------


def check_report_entry(got: dict[str, Any], want: dict[str, Any], key: str) -> None:
    assert set(want) - {"err"} <= set(got), f"{key}: keys {sorted(got)} vs {sorted(want)}"
    for field in ("name", "order", "type", "times", "slices"):
        assert got[field] == want[field], f"{key}.{field}: {got[field]!r} vs {want[field]!r}"
    assert_close(got["scale"], want["scale"], 0.0, f"{key}.scale")
    if want["name"] != "F_qItself" or got["frames"]:
        assert got["frames"] == want["frames"], f"{key}.frames"


def test_report_structure_matches_reference(ref: dict[str, Any]) -> None:
    want = ref["waypoints"]["report"]["report_before_solve(True)"]["value"]
    _, komo = waypoint_komo()
    rep = komo.report(True)
    objectives = sorted(k for k in want if k.startswith("o"))
    assert sorted(k for k in rep if k.startswith("o")) == objectives == [f"o{i}" for i in range(7)]
    # before the first evaluation robotic lists the objectives in order, without errors
    # and without totals
    assert list(rep) == list(want)
    assert all("err" not in rep[k] and "err" not in want[k] for k in objectives)
    for k in objectives:
        check_report_entry(rep[k], want[k], k)
    spec_want = want["specs"]
    for field in ("x_dim", "T", "k", "phases", "slicesPerPhase", "enableCollisions", "tau", "#slices", "#totalDOF", "#frames"):
        assert rep["specs"][field] == pytest.approx(spec_want[field]), field
    # entries are ordered by ascending err (robotic has no err before the first
    # evaluation; it then keeps the order of addition)
    errs = [rep[k]["err"] for k in rep if k.startswith("o") and "err" in rep[k]]
    assert errs == sorted(errs)


def test_report_totals_and_per_objective_errors(tmp_path: Path, ref: dict[str, Any]) -> None:
    komo = phi_layout_komo(transx(tmp_path, ref, "setJointState"))
    nlp = komo.nlp()
    nlp.evaluate([1, 2, 3, 4])
    rep = komo.report()
    assert "specs" not in rep
    by_index = {int(k[1:]): v for k, v in rep.items() if k.startswith("o")}
    # robotic 0.4.2 report of this problem (same numbers: sos Σφ², eq Σ|φ|, ineq Σmax(0, φ)).
    assert [by_index[i]["err"] for i in range(5)] == pytest.approx([30.0, 4.0, 1.0, 0.0, 4.0])
    assert [by_index[i]["name"] for i in range(5)] == ["F_qItself", "F_qItself", "F_Position", "F_Position", "F_Position"]
    assert by_index[0]["frames"] == ["slider", "base"]
    assert by_index[3]["target"] == [3.0, 0.0, 0.0]
    assert "target" not in by_index[4]
    assert [by_index[i]["type"] for i in range(5)] == ["sos", "sos", "eq", "ineq", "sos"]
    assert by_index[1]["slices"] == [0.0, 3.0] and by_index[4]["slices"] == [3.0, 3.0]
    assert rep["totals"] == pytest.approx({"sos": 38.0, "ineq": 0.0, "eq": 1.0, "f": 0.0})
    unsorted = komo.report(sortByError=False)
    assert [k for k in unsorted if k.startswith("o")] == [f"o{i}" for i in range(5)]
    assert list(komo.report(listObjectives=False)) == ["totals"]


def test_report_frames_of_joint_state_objective(ref: dict[str, Any]) -> None:
    want = ref["waypoints"]["report"]["report_before_solve(True)"]["value"]["o6"]
    _, komo = waypoint_komo()
    assert komo.report()["o6"]["frames"] == want["frames"]
    komo.nlp()
    assert "F_qItself/vel[#14]" in komo.getFeatureNames()


# --- construction, errors ------------------------------------------------------------------


def test_deprecated_construction() -> None:
    C = ry.Config()
    C.addFile(ry.raiPath("panda/panda.g"))
    komo = ry.KOMO()
    komo.setTiming(2, 3, 4.0, 2)
    komo.setConfig(C, False)
    # robotic 0.4.2: T = 6, tau = durationPerPhase / slicesPerPhase = 4/3
    assert komo.getT() == 6
    assert_close(komo.getPathTau(), [4 / 3] * 6, EVAL_TOL)
    komo.addControlObjective([], 2, 1.0)
    assert komo.nlp().getDimension() == 6 * 7


def test_set_config_before_set_timing_builds_on_timing() -> None:
    # robotic 0.4.2 raises here, though its ext_rrt tutorial calls them in this order.
    C = ry.Config()
    C.addFile(ry.raiPath("panda/panda.g"))
    komo = ry.KOMO()
    komo.setConfig(C, False)
    with pytest.raises(RuntimeError, match="setTiming"):
        komo.getT()
    komo.setTiming(2, 3, 4.0, 2)
    assert komo.getT() == 6
    assert_close(komo.getPathTau(), [4 / 3] * 6, EVAL_TOL)


def test_komo_needs_all_five_arguments() -> None:
    C = ry.Config()
    with pytest.raises(TypeError):
        ry.KOMO(C, 1, 1)  # type: ignore[call-arg]


def test_order_above_k_order_raises_naming_the_objective(tmp_path: Path, ref: dict[str, Any]) -> None:
    C = transx(tmp_path, ref, "q_in_file")
    komo = ry.KOMO(C, 1, 2, 1, False)
    # robotic: "CHECK_GE failed: 'k_order'=1 'f->order'=2 -- task requires larger k-order: F_Position/acc[e]"
    with pytest.raises(RuntimeError, match="k-order") as e:
        komo.addObjective([], ry.FS.position, ["e"], ry.OT.sos, [1.0], [], order=2)
    assert "F_Position/acc[e]" in str(e.value)
    # robotic: "CHECK_GE failed: 'k_order'=1 'order'=2 -- " (no name: there is none to give)
    with pytest.raises(RuntimeError, match="order"):
        komo.addControlObjective([], 2, 1.0)
    komo0 = ry.KOMO(C, 1, 1, 0, False)
    with pytest.raises(RuntimeError, match="k-order"):
        komo0.addObjective([], ry.FS.position, ["e"], ry.OT.sos, [1.0], [], order=1)


def test_unknown_frame_raises_naming_it(tmp_path: Path, ref: dict[str, Any]) -> None:
    C = transx(tmp_path, ref, "q_in_file")
    komo = ry.KOMO(C, 1, 2, 1, False)
    # robotic: "frame name 'nope' doesn't exist"
    with pytest.raises(RuntimeError, match="'nope'"):
        komo.addObjective([], ry.FS.position, ["nope"], ry.OT.sos, [1.0])
    with pytest.raises(RuntimeError, match="'nope'"):
        komo.addObjective([], ry.FS.positionDiff, ["e", "nope"], ry.OT.eq)
    assert komo.info_objectiveNames() == []


def test_time_indexing_through_the_api(tmp_path: Path, ref: dict[str, Any]) -> None:
    """behaviour.md §O1.1 (P = 2, S = 4): `[0]` and `[3]` ground no entries, `[0.5, 1.5]` five slices."""
    C = transx(tmp_path, ref, "q_in_file")
    komo = ry.KOMO(C, 2, 4, 2, False)
    komo.addObjective([0.5, 1.5], ry.FS.position, ["e"], ry.OT.sos)
    komo.addObjective([0], ry.FS.position, ["e"], ry.OT.sos)
    komo.addObjective([3], ry.FS.position, ["e"], ry.OT.sos)
    komo.addObjective([-1], ry.FS.position, ["e"], ry.OT.eq)
    nlp = komo.nlp()
    assert len(nlp.getTypes()) == 3 * 5 + 3
    rep = komo.report(sortByError=False)
    slices = [rep[f"o{i}"]["slices"] for i in range(4)]
    # Empty windows report first > last: [0, −1] for `[0]`; for `[3]` robotic reports the
    # clipped window [11, 7], we report [0, −1].
    assert slices[0] == [1, 5] and slices[1] == [0, -1] and slices[3] == [7, 7]
    assert slices[2][0] > slices[2][1]


def test_update_root_objects_moves_the_target(tmp_path: Path) -> None:
    C = ry.Config()
    C.addFile(ry.raiPath("panda/panda.g"))
    target = C.addFrame("target").setShape(ry.ST.marker, [0.1]).setPosition([0.3, 0.2, 0.5])
    komo = ry.KOMO(C, 1, 2, 1, False)
    komo.addObjective([], ry.FS.positionDiff, ["gripper", "target"], ry.OT.eq)
    x = komo.getPath().ravel()
    phi0, _ = komo.nlp().evaluate(x)
    target.setPosition([0.4, 0.0, 0.6])
    phi_stale, _ = komo.nlp().evaluate(x)
    assert_close(phi_stale, phi0, 0.0, "KOMO holds a copy of C")
    komo.updateRootObjects(C)
    phi1, _ = komo.nlp().evaluate(x)
    assert_close(phi1 - phi0, np.tile(-np.array([0.1, -0.2, 0.1]), 2), 1e-12)
    ti = C.getFrameNames().index("target")
    for t in (-1, 0, 1):
        assert_close(komo.getFrameState(t)[ti, :3], [0.4, 0.0, 0.6], 1e-12, f"slice {t}")


def test_init_with_waypoints(tmp_path: Path, ref: dict[str, Any]) -> None:
    C = transx(tmp_path, ref, "setJointState")
    komo = ry.KOMO(C, 2, 4, 1, False)
    komo.initWithWaypoints([[1.0], [2.0]])
    assert_close(komo.getPath().ravel(), [1, 1, 1, 1, 2, 2, 2, 2], 0.0)
    komo.initWithWaypoints([[1.0], [2.0]], 1, True)
    assert_close(komo.getPath().ravel(), [0.625, 0.75, 0.875, 1.0, 1.25, 1.5, 1.75, 2.0], 1e-12)


def _waypoint_problem(y: float) -> ry.KOMO:
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    komo = ry.KOMO(C, 1.0, 8, 2, True)
    komo.addControlObjective([], 2, 1.0)
    komo.addObjective([], ry.FS.accumulatedCollisions, [], ry.OT.eq)
    komo.addObjective([1.0], ry.FS.position, ["l_gripper"], ry.OT.eq, [1e1], [0.3, y, 1.0])
    return komo


def test_threaded_solves_do_not_depend_on_thread_timing() -> None:
    """Each solve draws its initialization noise from a stream keyed by its own problem,
    so solves on Python threads (the GIL is released while solving) give, problem by
    problem, the serial results bit for bit."""
    import threading

    ys = [0.1, 0.2, 0.3, -0.1, -0.2, 0.0]

    def run(y: float) -> np.ndarray:
        ret = ry.NLP_Solver(_waypoint_problem(y).nlp(), verbose=0).solve()
        return np.asarray(ret.x)

    ry.rnd_seed(5)
    serial = [run(y) for y in ys]
    for _ in range(3):
        ry.rnd_seed(5)
        out: dict[int, np.ndarray] = {}
        threads = [threading.Thread(target=lambda i=i: out.__setitem__(i, run(ys[i]))) for i in range(len(ys))]  # noqa: B023 (joined in this iteration)
        for t in reversed(threads):
            t.start()
        for t in threads:
            t.join()
        for i, x in enumerate(serial):
            assert np.array_equal(out[i], x), f"problem {i} differs: {np.abs(out[i] - x).max()}"
    # The noise follows the seed.
    ry.rnd_seed(6)
    assert not np.array_equal(run(ys[0]), serial[0])
