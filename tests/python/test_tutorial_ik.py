"""The seed tutorial's KOMO parts run with robotic_rs, against what robotic 0.4.2 computed
(tests/reference/tutorial.json, komo.json `waypoints`, timings.json `komo_40_*`; the
protocols are in those files).

* Section 7 of rai-tutorial-1 exactly as in examples/tutorial1.py: the IK to a target 0.3 m
  above the table, then the 20-step loop with a randomly moving target (np.random.seed(0)).
* An unreachable target (3 m away): infeasible, the gripper stretched towards it.
* komo_1_intro's waypoint problem (4 phases × 10 slices, order 2).
* 40-slice order-2 paths with collisions: robotic's timing problem, and one with an obstacle
  on the collision-free path.

Tolerances (tests/reference/README.md): solver results are compared in task space (2e-3)
and for q at 5e-2 rad: robotic stops at stopTolerance 0.01 from a noisy start, and the IK
solution is a compromise of two sos terms. Constraint errors are checked against the
solver's feasibility tolerance (EQ_TOL = 1e-2, the `constraint_tolerance` default): the
default method runs robotic's augmented Lagrangian and finishes with SQP steps only where
it stops above that.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
import robotic_rs as ry
from conftest import assert_close, load_reference

Q_TOL = 5e-2
# In the loop each IK is anchored (sos) on the previous solution, so the differences of
# the early-stopped robotic iterates accumulate in the null space of the position task: up
# to 0.083 rad after 16 steps. Started from robotic's own previous q a step differs by at
# most 0.052 rad, and there our result has both the smaller sos and the smaller eq
# (step 16: sos 0.00713 vs 0.00723, eq 2e-7 vs 0.0029).
Q_TOL_LOOP = 0.1
Q_TOL_WAYPOINTS = 0.1
TASK_TOL = 2e-3
EQ_TOL = 1e-2
WAYPOINTS = {"way1": [0.4, 0.2, 1.0], "way2": [0.4, 0.2, 1.4], "way3": [-0.4, 0.2, 1.0], "way4": [-0.4, 0.2, 1.4]}


@pytest.fixture(scope="module")
def tut() -> dict[str, Any]:
    return load_reference("tutorial")["section7_IK"]


def IK(C: ry.Config, target: str, qHome: np.ndarray) -> list[Any]:
    """examples/tutorial1.py, section 7, verbatim."""
    q0 = C.getJointState()
    komo = ry.KOMO(C, 1, 1, 0, True)
    komo.addObjective([], ry.FS.accumulatedCollisions, [], ry.OT.eq)
    komo.addObjective([], ry.FS.jointState, [], ry.OT.sos, [1e-1], q0)
    komo.addObjective([], ry.FS.jointState, [], ry.OT.sos, [1e-1], qHome)
    komo.addObjective([], ry.FS.positionDiff, ["l_gripper", target], ry.OT.eq, [1e1])
    ret = ry.NLP_Solver(komo.nlp(), verbose=0).solve()
    return [komo.getPath()[0], ret]


def tutorial_scene(rel_target: list[float]) -> tuple[ry.Config, ry.Frame]:
    ry.rnd_seed(1)  # as the reference protocol (the tutorial itself does not seed)
    C = ry.Config()
    C.addFile(ry.raiPath("../rai-robotModels/scenarios/pandaSingle.g"))
    target = C.addFrame("target", "table")
    target.setShape(ry.ST.marker, [0.1])
    target.setRelativePosition(rel_target)
    return C, target


def frame_pos(C: ry.Config, name: str) -> np.ndarray:
    f = C.getFrame(name)
    assert f is not None, name
    return f.getPosition()


def assert_collision_free(C: ry.Config, what: str) -> None:
    # Collision-free to the solver's feasibility tolerance: the summed accumulatedCollisions
    # error of a feasible solve is at most EQ_TOL.
    C.computeCollisions()
    penetrating = [c for c in C.getCollisions(0.0) if c[2] < -EQ_TOL]
    assert not penetrating, f"{what}: {penetrating}"
    assert C.coll_totalViolation() < EQ_TOL, what


def check_ik(C: ry.Config, q: np.ndarray, ret: ry.SolverReturn, target: np.ndarray, what: str) -> None:
    assert ret.feasible, f"{what}: {ret}"
    assert ret.eq <= EQ_TOL and ret.ineq <= EQ_TOL, f"{what}: {ret}"
    C.setJointState(q)
    assert_close(frame_pos(C, "l_gripper"), target, TASK_TOL, f"{what}: gripper")
    assert_collision_free(C, what)


def test_section7_ik(tut: dict[str, Any]) -> None:
    C, target = tutorial_scene([0.0, 0.3, 0.3])
    qHome = C.getJointState()
    assert_close(qHome, tut["qHome"], 1e-9)
    pos = target.getPosition()
    assert_close(pos, tut["target_pos"], 1e-9)
    q_target, ret = IK(C, "target", qHome)
    assert q_target.shape == (7,)
    check_ik(C, q_target, ret, pos, "first IK")
    assert_close(q_target, tut["first_IK"]["q_target"], Q_TOL, "q vs robotic")
    assert_close(frame_pos(C, "l_gripper"), tut["first_IK"]["l_gripper_pos_after"], 2e-3)
    # the two sos terms pull towards q0 = qHome: sos ≈ robotic's 0.00675523 (5 %)
    assert ret.sos == pytest.approx(tut["first_IK"]["ret"]["sos"], rel=0.05)
    assert ret.done and ret.f == 0.0


def test_section7_moving_target_loop(tut: dict[str, Any]) -> None:
    C, target = tutorial_scene([0.0, 0.3, 0.3])
    qHome = C.getJointState()
    pos = target.getPosition()
    cen = pos.copy()
    q_target, ret = IK(C, "target", qHome)
    C.setJointState(q_target)
    np.random.seed(0)
    for t, step in enumerate(tut["loop"]):
        pos = cen + 0.98 * (pos - cen) + 0.02 * np.random.randn(3)
        target.setPosition(pos)
        assert_close(pos, step["target_pos"], 1e-12, f"step {t}: target")
        q_target, ret = IK(C, "target", qHome)
        check_ik(C, q_target, ret, pos, f"step {t}")
        assert_close(q_target, step["q_target"], Q_TOL_LOOP, f"step {t}: q vs robotic")
        assert_close(frame_pos(C, "l_gripper"), step["l_gripper_pos_after"], 2e-3, f"step {t}")
        C.setJointState(q_target)


def test_unreachable_target_is_infeasible_and_stretches_towards_it() -> None:
    C, target = tutorial_scene([0.0, 3.0, 0.3])
    qHome = C.getJointState()
    goal = target.getPosition()
    q, ret = IK(C, "target", qHome)
    assert not ret.feasible, str(ret)
    C.setJointState(q)
    g = frame_pos(C, "l_gripper")
    base = frame_pos(C, "l_panda_base")
    shoulder = frame_pos(C, "l_panda_joint2")
    assert np.linalg.norm(g - base) > 0.7
    # stretched out from the shoulder (robotic: 0.9475 m) and pointing at the target
    assert np.linalg.norm(g - shoulder) > 0.9
    d, tdir = g - shoulder, goal - shoulder
    assert d @ tdir / np.linalg.norm(d) / np.linalg.norm(tdir) > 0.99
    # eq = 10·|g − goal|₁ is what is left, and it is at least the unreachable part
    assert ret.eq == pytest.approx(10 * np.abs(g - goal).sum(), rel=1e-3)
    assert ret.eq > 10 * (np.linalg.norm(goal - shoulder) - 1.0)
    assert_collision_free(C, "stretched")


# --- komo_1_intro: waypoints -----------------------------------------------------------------


@pytest.fixture(scope="module")
def waypoints_solved() -> tuple[ry.Config, ry.KOMO, ry.SolverReturn]:
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    for name, p in WAYPOINTS.items():
        C.addFrame(name).setShape(ry.ST.marker, [0.1]).setPosition(p)
    ry.rnd_seed(0)
    komo = ry.KOMO(C, 4, 10, 2, False)
    komo.addControlObjective([], 0, 1e-1)
    komo.addControlObjective([], 2, 1e0)
    for i, name in enumerate(WAYPOINTS):
        komo.addObjective([i + 1], ry.FS.positionDiff, ["l_gripper", name], ry.OT.eq, [1e1])
    komo.addObjective([4], ry.FS.jointState, [], ry.OT.eq, [1e1], [], order=1)
    ret = ry.NLP_Solver(komo.nlp(), verbose=0).solve()
    return C, komo, ret


def test_waypoints_feasible_and_reached(waypoints_solved: tuple[ry.Config, ry.KOMO, ry.SolverReturn]) -> None:
    want = load_reference("komo")["waypoints"]
    C, komo, ret = waypoints_solved
    assert ret.feasible and ret.eq <= EQ_TOL and ret.ineq <= EQ_TOL, str(ret)
    assert komo.nlp().getDimension() == want["nlp_dimension"] == 280
    assert len(komo.getFeatureNames()) == want["n_features"] == 579
    assert komo.getT() == want["T"]
    path = komo.getPath()
    assert path.shape == (40, 7)
    assert_close(path.ravel(), ret.x, 0.0)
    gi = C.getFrameNames().index("l_gripper")
    frames = komo.getPathFrames()
    for (slice_, ref_pos), name in zip(want["l_gripper_at_slice"].items(), WAYPOINTS):
        g = frames[int(slice_), gi, :3]
        assert_close(g, WAYPOINTS[name], TASK_TOL, f"slice {slice_}")
        assert_close(g, ref_pos, 2e-3, f"slice {slice_} vs robotic")
        C.setJointState(path[int(slice_)])
        assert_close(frame_pos(C, "l_gripper"), g, 1e-9)
    # zero final velocity (jointState order 1 eq at [4])
    assert np.abs(path[-1] - path[-2]).max() < 1e-3
    # robotic: sos 16.8524 (README: 5 %). The path agrees to 0.1 rad: the cost is flat in
    # the arm's null space, so ulp-level differences in FK move the optimum along it (we
    # end at sos 16.8464, below robotic's early-stopped 16.8524, 0.051 rad apart at most).
    assert ret.sos == pytest.approx(want["ret"]["sos"], rel=0.05)
    assert ret.sos <= want["ret"]["sos"] * (1 + 1e-3)
    assert_close(path, want["path"], Q_TOL_WAYPOINTS, "path vs robotic")


def test_waypoints_report_after_solve(waypoints_solved: tuple[ry.Config, ry.KOMO, ry.SolverReturn]) -> None:
    want = load_reference("komo")["waypoints"]["report"]["report(False)"]["value"]
    _, komo, ret = waypoints_solved
    rep = komo.report()
    assert list(rep)[-1] == "totals"
    assert rep["totals"]["eq"] == pytest.approx(ret.eq, rel=1e-9, abs=1e-12)
    assert rep["totals"]["sos"] == pytest.approx(ret.sos, rel=1e-9)
    assert rep["totals"]["ineq"] == 0.0 and rep["totals"]["f"] == 0.0
    keys = [k for k in rep if k != "totals"]
    errs = [rep[k]["err"] for k in keys]
    assert errs == sorted(errs)
    # robotic sorts the same way: the five eq objectives first, then the two control costs
    assert keys[-2:] == [k for k in want if k != "totals"][-2:] == ["o0", "o1"]
    for k in keys:
        for field in ("name", "order", "type", "times", "slices"):
            assert rep[k][field] == want[k][field], (k, field)
        if rep[k]["type"] == "sos":
            # The split of the total sos (5 %, checked above) between the two control
            # costs is a compromise; robotic's iterate stops earlier (observed: 6 %).
            assert rep[k]["err"] == pytest.approx(want[k]["err"], rel=0.1), k
        else:
            assert rep[k]["err"] <= EQ_TOL, k


# --- 40 slices, order 2, collisions -----------------------------------------------------------


def path_problem(C: ry.Config, goal: str) -> ry.KOMO:
    """timings.json protocol komo_N_slices_order2_collisions with N = 40."""
    komo = ry.KOMO(C, 1, 40, 2, True)
    komo.addControlObjective([], 0, 1e-1)
    komo.addControlObjective([], 2, 1e0)
    komo.addObjective([], ry.FS.accumulatedCollisions, [], ry.OT.eq)
    komo.addObjective([1], ry.FS.positionDiff, ["l_gripper", goal], ry.OT.eq, [1e1])
    komo.addObjective([1], ry.FS.jointState, [], ry.OT.eq, [1e1], [], order=1)
    return komo


def check_path(C: ry.Config, komo: ry.KOMO, ret: ry.SolverReturn, goal: np.ndarray) -> None:
    assert ret.feasible and ret.eq <= EQ_TOL and ret.ineq <= EQ_TOL, str(ret)
    path = komo.getPath()
    assert path.shape == (40, 7)
    q0 = C.getJointState()
    for t, q in enumerate(path):
        C.setJointState(q)
        assert_collision_free(C, f"slice {t}")
    assert_close(frame_pos(C, "l_gripper"), goal, TASK_TOL, "final gripper")
    C.setJointState(q0)


def test_40_slice_path_with_collisions_matches_reference() -> None:
    want = load_reference("timings")["timings"]["komo_40_slices_order2_collisions"]
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    C.addFrame("goal").setShape(ry.ST.marker, [0.1]).setPosition([0.4, 0.0, 0.9])
    ry.rnd_seed(0)
    komo = path_problem(C, "goal")
    ret = ry.NLP_Solver(komo.nlp(), verbose=0).solve()
    check_path(C, komo, ret, np.array([0.4, 0.0, 0.9]))
    assert ret.sos == pytest.approx(want["ret"]["sos"], rel=0.05)
    assert_close(komo.getPath().ravel(), want["ret"]["x"], Q_TOL, "path vs robotic")


def test_40_slice_path_avoids_an_obstacle() -> None:
    """A sphere (r = 6 cm) placed where the collision-free solution's gripper passes at
    slice 20 (0.409, 0.082, 0.962): with collisions the path goes around it."""
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    goal = np.array([0.4, -0.3, 0.8])
    C.addFrame("goal").setShape(ry.ST.marker, [0.1]).setPosition(goal)
    C.addFrame("obstacle").setShape(ry.ST.sphere, [0.06]).setPosition([0.409, 0.082, 0.962]).setContact(1)
    ry.rnd_seed(0)
    komo = path_problem(C, "goal")
    ret = ry.NLP_Solver(komo.nlp(), verbose=0).solve()
    check_path(C, komo, ret, goal)
    # Without collisions the same problem runs through the obstacle.
    ry.rnd_seed(0)
    free = ry.KOMO(C, 1, 40, 2, False)
    free.addControlObjective([], 0, 1e-1)
    free.addControlObjective([], 2, 1e0)
    free.addObjective([1], ry.FS.positionDiff, ["l_gripper", "goal"], ry.OT.eq, [1e1])
    free.addObjective([1], ry.FS.jointState, [], ry.OT.eq, [1e1], [], order=1)
    assert ry.NLP_Solver(free.nlp(), verbose=0).solve().feasible
    worst = 0.0
    for q in free.getPath():
        C.setJointState(q)
        C.computeCollisions()
        worst = max(worst, C.coll_totalViolation())
    assert worst > 0.05, "the obstacle should block the collision-free path"


# The 50 reachable targets of benches/bench_python.py ("tutorial IK w/ collisions"): the
# l_gripper positions of random joint vectors (numpy default_rng(0)) above the table. Some
# lie where the IK from qHome runs into a self-collision or a joint limit; robotic 0.4.2
# ends several of them with eq 0.05-0.07 (feasible by its rule eq < 0.1). Ours must reach
# the target, feasible by our tolerance, on all but 2 of them, and say so where it does not
# (observed: one, at eq 0.05, where the augmented Lagrangian runs into a self-collision).
PANDA_LIMITS = (
    [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, 0.5, -2.8973],
    [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.0, 2.8973],
)


def test_tutorial_ik_on_the_bench_targets() -> None:
    ry.rnd_seed(0)
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    target = C.addFrame("target", "table")
    qHome = C.getJointState()
    g = C.getFrame("l_gripper")
    rng = np.random.default_rng(0)
    targets: list[np.ndarray] = []
    while len(targets) < 50:
        C.setJointState(rng.uniform(PANDA_LIMITS[0], PANDA_LIMITS[1]))
        p = np.asarray(g.getPosition(), dtype=float)
        if p[2] > 0.75:
            targets.append(p)
    failed = []
    for i, p in enumerate(targets):
        C.setJointState(qHome)
        target.setPosition(list(p))
        q, ret = IK(C, "target", qHome)
        C.setJointState(q)
        err = float(np.linalg.norm(np.asarray(g.getPosition()) - p))
        if ret.feasible:
            assert ret.eq <= EQ_TOL and err < 5e-3, (i, ret.eq, err)
        else:
            assert ret.eq > EQ_TOL or ret.ineq > EQ_TOL, (i, str(ret))
            failed.append((i, ret.eq, err))
    assert len(failed) <= 2, failed
