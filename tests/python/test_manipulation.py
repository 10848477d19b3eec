"""KOMO_ManipulationHelper against robotic 0.4.2 (manipulation.json, recorded by
tests/reference/generate_manipulation.py) and by the quality of its solutions.

Recorded: the helper's public methods and signatures; for the tutorial's and demos'
problems (tests/reference/manipulation_problems.py builds them for either package) the
NLP dimension, the objectives (types, orders, times, slices, scales, targets) and phi at
two fixed decision vectors. Solving starts from noise neither side can reproduce, so
solutions are checked by what they must achieve: grasps centred within 5 mm with the
axes aligned, placed boxes within 1 cm of their target and resting on the table, motions
that start and end where asked, retract along the gripper axis, and do not penetrate
anything when the path is re-checked between its slices.
"""

from __future__ import annotations

import inspect
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import robotic_rs as ry
from conftest import load_reference

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "reference"))
import manipulation_problems as P  # noqa: E402

PROBLEMS, UNUSED = P.problems()
BY_NAME = {p[0]: p for p in PROBLEMS}
LIMITS_DIFFER = {"push_waypoints"}
# Objectives whose reported times differ: RAI poses downUp on its interval shifted by one
# step (deltaFromStep/deltaToStep, which Python's addObjective does not take), ours on the
# shifted times; the grounded rows, and so phi, are the same.
TIMES_DIFFER = {("skeleton_top_path", 12)}

# phi entries are closed-form features except collision distances (GJK/EPA) and the
# accumulated collisions built from them.
PHI_TOL = 1e-6
GRASP_TOL = 5e-3
PLACE_TOL = 1e-2


@pytest.fixture(scope="module")
def ref() -> dict[str, Any]:
    return load_reference("manipulation")


def test_public_methods_and_signatures_are_robotics(ref: dict[str, Any]) -> None:
    H = ry.KOMO_ManipulationHelper
    ours = {n for n, f in inspect.getmembers(H, inspect.isfunction) if not n.startswith("_") or n == "__init__"}
    ours.add("feasible")
    assert ours == set(ref["signatures"])
    for name, params in ref["signatures"].items():
        if params == "property":
            assert isinstance(inspect.getattr_static(H, name), property)
            continue
        got = list(inspect.signature(getattr(H, name)).parameters.values())[1:]
        assert [p.name for p in got] == [p["name"] for p in params], name
        for p, want in zip(got, params):
            have = None if p.default is inspect.Parameter.empty else repr(p.default)
            assert have == want["default"], f"{name}({p.name}): {have} vs {want['default']}"


@pytest.mark.parametrize("name", [p[0] for p in PROBLEMS])
def test_problem_matches_robotic(ref: dict[str, Any], name: str) -> None:
    rec = next(r for r in ref["problems"] if r["name"] == name)
    _, scene, _, build = BY_NAME[name]
    C = scene(ry)
    M = build(ry, C)
    nlp = M.komo.nlp()
    keep = [i for i in range(rec["dimension"]) if i not in rec["unused"]]
    assert nlp.getDimension() == len(keep)
    ours_names = M.komo.getFeatureNames()
    # jointLimits: RAI grounds it on the joints that exist when it is added, so frame dofs
    # added later (push_waypoints) have no limit rows there; ours covers every joint.
    ours_rows = [i for i, f in enumerate(ours_names) if not f.startswith("F_qLimits")]
    ref_rows = [i for i, f in enumerate(rec["feature_names"]) if not f.startswith("F_qLimits")]
    if name not in LIMITS_DIFFER:
        assert len(ours_names) == len(rec["feature_names"])
    assert len(ours_rows) == len(ref_rows)
    report = M.komo.report()
    objs = [report[k] for k in sorted((k for k in report if k.startswith("o")), key=lambda k: int(k[1:]))]
    assert len(objs) == len(rec["objectives"])
    for i, (o, want) in enumerate(zip(objs, rec["objectives"])):
        for key in ("order", "type") if (name, i) in TIMES_DIFFER else ("order", "type", "times", "slices"):
            if key == "slices" and o[key] == [0.0, -1.0] and want[key][0] > want[key][1]:
                continue  # beyond the horizon: empty in both (RAI reports the unclipped steps)
            assert o[key] == want[key], f"objective {i} ({want['name']}) {key}: {o[key]} vs {want[key]}"
        # robotic drops a bare-float scale (bias); ours applies it, which here is 1.
        np.testing.assert_allclose(np.ravel(o.get("scale") or [1.0]), np.ravel(want.get("scale", [1.0])), atol=1e-12, err_msg=f"objective {i} scale")
        if "target" in want:
            np.testing.assert_allclose(o["target"], want["target"], atol=1e-12, err_msg=f"objective {i} target")
    for x_key, phi_key in (("x_a", "phi_a"), ("x_b", "phi_b")):
        x = np.asarray(rec[x_key])[keep]
        phi, _ = nlp.evaluate(x)
        np.testing.assert_allclose(phi[ours_rows], np.asarray(rec[phi_key])[ref_rows], atol=PHI_TOL, err_msg=f"{name} {phi_key}")


# --- quality of solutions -------------------------------------------------------------------


def world(C: ry.Config, frame: str) -> tuple[np.ndarray, np.ndarray]:
    f = C.getFrame(frame)
    assert f is not None
    return f.getPosition(), f.getRotationMatrix()


def penetration(C: ry.Config) -> float:
    C.computeCollisions()
    return float(C.coll_totalViolation())


def test_top_grasps_are_centred_and_aligned() -> None:
    C = P.komo3(ry)
    # "ab": the gripper's x along the box's a, its z along the box's b.
    for d in ["xy", "xz", "yx", "yz", "zx", "zy"]:
        M = ry.KOMO_ManipulationHelper(d)
        M.setup_inverse_kinematics(C)
        M.grasp_top_box(1.0, P.GRIPPER, "box", d)
        ret = M.solve(verbose=0)
        assert ret.feasible, f"{d}: {ret}"
        assert M.path is not None
        D = P.komo3(ry)
        D.setJointState(M.path[0])
        pg, Rg = world(D, P.GRIPPER)
        pb, Rb = world(D, "box")
        assert np.linalg.norm(pg - pb) < GRASP_TOL, d
        a, b = "xyz".index(d[0]), "xyz".index(d[1])
        assert abs(abs(Rg[:, 0] @ Rb[:, a]) - 1) < 1e-2 and abs(abs(Rg[:, 2] @ Rb[:, b]) - 1) < 1e-2, d


@pytest.mark.parametrize("axis", "xyz")
def test_box_grasps_squeeze_along_the_axis_inside_the_margins(axis: str) -> None:
    C = P.komo3(ry)
    size = np.asarray(C.getFrame("box").getSize())[:3]
    k = "xyz".index(axis)
    for trial in range(3):
        q = C.getJointState()
        M = ry.KOMO_ManipulationHelper()
        M.setup_inverse_kinematics(C)
        M.bias(1.0, q + 0.3 * np.sin(np.arange(7) + trial), 1e0)
        M.grasp_box(1.0, P.GRIPPER, "box", P.PALM, axis, margin=0.02)
        ret = M.solve(verbose=0)
        assert ret.feasible, f"{axis}/{trial}: {ret}"
        D = P.komo3(ry)
        D.setJointState(M.path[0])
        pg, Rg = world(D, P.GRIPPER)
        pb, Rb = world(D, "box")
        rel = Rb.T @ (pg - pb)
        assert abs(rel[k]) < GRASP_TOL
        others = [i for i in range(3) if i != k]
        assert np.all(np.abs(rel[others]) <= 0.5 * size[others] - 0.02 + 1e-3)
        assert abs(abs(Rg[:, 0] @ Rb[:, k]) - 1) < 1e-2
        assert penetration(D) < 1e-3
        C.setJointState(M.path[0])


def test_cylinder_grasp_is_on_the_axis_and_across_it() -> None:
    C = P.komo3(ry)
    M = ry.KOMO_ManipulationHelper()
    M.setup_inverse_kinematics(C)
    M.grasp_cylinder(1.0, P.GRIPPER, "capsule", P.PALM)
    ret = M.solve(verbose=0)
    assert ret.feasible, ret
    D = P.komo3(ry)
    D.setJointState(M.path[0])
    pg, Rg = world(D, P.GRIPPER)
    pc, Rc = world(D, "capsule")
    rel = Rc.T @ (pg - pc)
    assert np.linalg.norm(rel[:2]) < GRASP_TOL and abs(rel[2]) <= 0.1 - 0.02 + 1e-3
    assert abs(Rg[:, 0] @ Rc[:, 2]) < 1e-2


def solve_pnp(C: ry.Config, grasp: str, place: str, xy: list[float], homing: float = 1e-2) -> ry.KOMO_ManipulationHelper:
    M = ry.KOMO_ManipulationHelper(f"pnp {grasp} {place}")
    M.setup_pick_and_place_waypoints(C, P.GRIPPER, "box", homing_scale=homing)
    M.grasp_box(1.0, P.GRIPPER, "box", P.PALM, grasp)
    M.place_box(2.0, "box", P.TABLE, P.PALM, place)
    M.target_relative_xy_position(2.0, "box", P.TABLE, xy)
    M.solve(verbose=0)
    return M


def test_pick_and_place_carries_the_box_to_its_target_on_the_table() -> None:
    C = P.komo3(ry)
    qHome = C.getJointState()
    table_top = C.getFrame(P.TABLE).getPosition()[2] + 0.5 * C.getFrame(P.TABLE).getSize()[2]
    placed = 0
    for i, grasp in enumerate("yxy"):
        xy = [(i % 5) * 0.1 - 0.2, 0.2]
        M = solve_pnp(C, grasp, "z", xy)
        assert M.feasible, M.ret
        # The tutorial's kinematic replay: grasp, carry, release.
        box0 = C.getFrame("box").getPosition()
        C.setJointState(M.path[0])
        assert np.linalg.norm(C.getFrame(P.GRIPPER).getPosition() - box0) < 0.5 * 0.06
        C.attach(P.GRIPPER, "box")
        C.setJointState(M.path[1])
        C.attach(P.TABLE, "box")
        p = C.getFrame("box").getPosition()
        rel = p - C.getFrame(P.TABLE).getPosition()
        assert np.linalg.norm(rel[:2] - xy) < PLACE_TOL, (rel, xy)
        assert abs(p[2] - (table_top + 0.03)) < PLACE_TOL
        assert abs(C.getFrame("box").getRotationMatrix()[2, 2] - 1) < 1e-2
        C.setJointState(qHome)
        placed += 1
    assert placed == 3


def dense_max_penetration(C: ry.Config, path: np.ndarray, sub: int = 10) -> float:
    worst = 0.0
    for a, b in zip(path[:-1], path[1:]):
        for s in np.linspace(0.0, 1.0, sub, endpoint=False):
            C.setJointState((1 - s) * a + s * b)
            worst = max(worst, penetration(C))
    return worst


def test_point_to_point_motion_retracts_and_reaches_the_grasp() -> None:
    C = P.komo3(ry)
    M = ry.KOMO_ManipulationHelper()
    M.setup_inverse_kinematics(C)
    M.grasp_box(1.0, P.GRIPPER, "box", P.PALM, "y")
    assert M.solve(verbose=0).feasible
    q_grasp = M.path[0]
    start = C.getJointState()
    motion = ry.KOMO_ManipulationHelper()
    motion.setup_point_to_point_motion(C, q_grasp)
    motion.approach([0.8, 1.0], P.GRIPPER)
    ret = motion.solve(verbose=0)
    assert ret.feasible, ret
    path = motion.path
    assert path.shape == (50, 7)
    np.testing.assert_allclose(path[-1], q_grasp, atol=1e-3)
    # Velocity at the start stays bounded: the path leaves from C's state.
    assert np.linalg.norm(path[0] - start) < 0.1
    # The approach: over [0.8, 1] the gripper stays on its final pose's z axis, coming in.
    D = P.komo3(ry)
    D.setJointState(path[-1])
    pf, Rf = world(D, P.GRIPPER)
    for t in range(39, 50):
        D.setJointState(path[t])
        p, _ = world(D, P.GRIPPER)
        assert abs(Rf[:, 0] @ (p - pf)) < 2e-3
    D.setJointState(path[39])
    assert Rf[:, 2] @ (world(D, P.GRIPPER)[0] - pf) <= -0.03 + 2e-3 or Rf[:, 2] @ (world(D, P.GRIPPER)[0] - pf) >= 0.03 - 2e-3
    assert dense_max_penetration(P.komo3(ry), path) < 1e-3


def test_sub_motions_between_pick_and_place_waypoints() -> None:
    C = P.komo3(ry)
    M = solve_pnp(C, "y", "z", [0.1, 0.2])
    assert M.feasible
    M1 = M.sub_motion(0)
    M1.retract([0.0, 0.2], P.GRIPPER)
    M1.approach([0.8, 1.0], P.GRIPPER)
    r1 = M1.solve(verbose=0)
    assert r1.feasible, r1
    np.testing.assert_allclose(M1.path[-1], M.path[0], atol=1e-3)
    M2 = M.sub_motion(1)
    M2.no_collisions([], [P.TABLE, "box"])
    r2 = M2.solve(verbose=0)
    assert r2.feasible, r2
    # The tutorial's 1 mm margin to the table holds over the whole motion, also at the end
    # where the box rests on it: the end can only approach the waypoint.
    np.testing.assert_allclose(M2.path[-1], M.path[1], atol=1e-2)
    # Played on C with the tutorial's attach: the box ends at the target.
    M1.play(C, 0.0)
    C.attach(P.GRIPPER, "box")
    M2.play(C, 0.0)
    C.attach(P.TABLE, "box")
    rel = C.getFrame("box").getPosition() - C.getFrame(P.TABLE).getPosition()
    assert np.linalg.norm(rel[:2] - [0.1, 0.2]) < PLACE_TOL
    # A path finder between the same waypoints.
    rrt = M.sub_rrt(1)
    ret = rrt.solve(verbose=0)
    assert ret.feasible and np.allclose(ret.x[-1], M.path[1])


def test_straight_push_moves_the_box_to_its_target() -> None:
    C = P.endless(ry)
    C.getFrame("l_panda_finger_joint1").setJointState(np.array([0.01]))
    target = np.array([0.1, 0.35])
    ok = 0
    for trial in range(3):
        goal = target + 0.05 * np.array([np.sin(trial), np.cos(trial)])
        M = ry.KOMO_ManipulationHelper(f"push {trial}")
        M.setup_sequence(C, 2, 1e-1, accumulated_collisions=False)
        M.komo.addFrameDof("obj_trans", P.TABLE, ry.JT.transXY, False, "box")
        M.komo.addRigidSwitch(1.0, ["obj_trans", "box"])
        helper = M.straight_push([1.0, 2.0], "box", P.GRIPPER, P.TABLE)
        assert helper.startswith("_straight_pushStart_")
        M.komo.addObjective([2.0], ry.FS.position, ["box"], ry.OT.eq, 1e1 * np.array([[1, 0, 0], [0, 1, 0]]), [*goal, 0.0])
        ret = M.solve(verbose=0)
        if not ret.feasible:
            continue
        ok += 1
        X = M.komo.getPathFrames()
        i = C.getFrameNames().index("box")
        np.testing.assert_allclose(X[1, i, :2], goal, atol=PLACE_TOL)
        # The gripper touches the box at the push start (2.5 cm between their surfaces).
        Cs = M.komo.getConfig(0)
        d, _ = Cs.eval(ry.FS.negDistance, [P.GRIPPER, "box"])
        assert abs(-d[0] - 0.025) < 1e-3
    assert ok >= 2


def test_pull_is_posed_and_solved() -> None:
    C = P.endless(ry)
    M = ry.KOMO_ManipulationHelper("pull")
    M.setup_sequence(C, 2, 1e-1, accumulated_collisions=False)
    M.pull([1.0, 2.0], "box", P.GRIPPER, P.TABLE)
    names = M.komo.getFeatureNames()
    assert any("_pull_end" in n for n in names)
    assert M.solve(verbose=0) is M.ret


def test_bad_input_raises_clearly() -> None:
    C = P.komo3(ry)
    M = ry.KOMO_ManipulationHelper()
    M.setup_inverse_kinematics(C)
    with pytest.raises(ValueError, match="grasp_direction"):
        M.grasp_top_box(1.0, P.GRIPPER, "box", "ab")
    with pytest.raises(ValueError, match="grasp_direction"):
        M.grasp_box(1.0, P.GRIPPER, "box", P.PALM, "w")
    with pytest.raises(ValueError, match="place_direction"):
        M.place_box(1.0, "box", P.TABLE, P.PALM, "up")
    with pytest.raises(ValueError, match="pairs"):
        M.no_collisions([], [P.PALM])
    with pytest.raises(ValueError, match="nope"):
        M.grasp_box(1.0, P.GRIPPER, "nope", P.PALM)
    with pytest.raises(RuntimeError, match="solve"):
        M.play(C)
    assert not M.feasible
    with pytest.raises(ValueError, match="q1"):
        ry.KOMO_ManipulationHelper().setup_point_to_point_motion(C, [0.0, 1.0])


def test_an_impossible_placement_ends_infeasible_quietly(capfd: pytest.CaptureFixture[str]) -> None:
    # The endless-box demo's long box grasped along y cannot stand on its y axis there:
    # robotic's augmented Lagrangian ends far outside its 0.1 rule (eq about 1.1), which
    # gets no SQP rescue; at verbose=0 neither solver prints.
    C = P.endless(ry)
    M = ry.KOMO_ManipulationHelper()
    M.setup_pick_and_place_waypoints(C, P.GRIPPER, "box", homing_scale=1e-1)
    M.grasp_box(1.0, P.GRIPPER, "box", P.PALM, "y")
    M.place_box(2.0, "box", P.TABLE, P.PALM, "y")
    M.no_collisions([], [P.PALM, P.TABLE])
    M.target_relative_xy_position(2.0, "box", P.TABLE, [0.2, 0.3])
    ret = M.solve(verbose=0)
    assert not ret.feasible and not M.feasible and M.path is None
    assert ret.eq > 0.1
    assert ret.evals <= 200  # the augmented Lagrangian's budget, no rescue on top
    out = capfd.readouterr()
    assert out.out == "" and out.err == ""
