"""Physics (`ry.Simulation(C, ry.SimulationEngine.physx)`, the simulated BotOp) against
robotic 0.4.2's physx engine on the same scenes and inputs (tests/reference/physics.json,
recorded by tests/reference/generate_physics.py, whose scene builders and replays run
here unchanged on robotic_rs).

Tolerances, and why:
- resting heights: 1 mm (the issue's bound; ours rest within 0.05 mm of the surface);
- settle times: 0.2 s (the issue's bound; rapier keeps the 10 % restitution bounce that
  PhysX's patch contacts swallow for flat faces, a few hundredths of a second);
- chaotic outcomes (pushes, tumbling blocks) are compared by what they do — direction,
  distance to within a few cm, which objects leave the table — because two different
  contact solvers diverge exponentially once boxes tumble or slide on edges.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import robotic_rs as ry
from conftest import load_reference

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "reference"))
import generate_physics as scenes  # noqa: E402
from physics_tutorial import run_tutorial  # noqa: E402


@pytest.fixture(scope="module")
def ref() -> dict[str, Any]:
    return load_reference("physics")


def physx(C: ry.Config) -> ry.Simulation:
    return ry.Simulation(C, ry.SimulationEngine.physx, 0)


def test_dropped_box_rests_on_the_table_like_robotic(ref: dict[str, Any]) -> None:
    C = scenes.build_drop(ry)
    got = scenes.run_drop(ry, C, physx(C))
    want = ref["drop"]
    assert abs(got["z_final"] - want["z_final"]) < 1e-3
    assert abs(got["settle_time"] - want["settle_time"]) < 0.2
    # it falls freely until it meets the table: the first 0.24 s agree closely
    z, zr = np.array(got["z_every_10ms"]), np.array(want["z_every_10ms"])
    assert np.max(np.abs(z[:24] - zr[:24])) < 2e-3
    assert min(z) > scenes.TABLE_TOP + 0.03 - 2e-3


def test_box_on_an_edge_tips_over_flat_like_robotic(ref: dict[str, Any]) -> None:
    C = scenes.build_tip(ry)
    got = scenes.run_tip(ry, C, physx(C))
    want = ref["tip"]
    assert got["tilt_final"] < math.radians(1)
    assert got["time_flat"] is not None and abs(got["time_flat"] - want["time_flat"]) < 0.1
    # it falls towards the side its centre is on, by about half its size
    p, pr = np.array(got["position_final"]), np.array(want["position_final"])
    assert np.linalg.norm(p[:2] - pr[:2]) < 0.02
    assert abs(p[2] - (scenes.TABLE_TOP + 0.05)) < 1e-3


def test_gripper_pushes_a_box_along_its_sweep(ref: dict[str, Any]) -> None:
    want = ref["push"]
    C = scenes.build_push(ry)
    C.setJointState(np.array(want["q_start"]))
    got = scenes.run_push(ry, C, physx(C), np.array(want["path"]))
    box, boxr = np.array(got["box_final"]), np.array(want["box_final"])
    start = np.array(scenes.PUSH_BOX)
    # pushed along +x (the sweep: the gripper goes from x = -0.15 to 0.15), not beyond
    # the gripper's end, left on the table. How far it travels before it turns out of
    # the fingers' way is chaotic: robotic's turned away after 6 cm, ours rides along.
    assert box[0] - start[0] > 0.03 and boxr[0] - start[0] > 0.03
    assert box[0] < 0.15 + 0.03 + 0.01
    assert abs(box[1] - start[1]) < 0.05
    assert abs(box[2] - boxr[2]) < 2e-3
    # the arm followed its path (the box does not stop it)
    assert np.max(np.abs(np.array(got["q_final"]) - np.array(want["q_final"]))) < 0.01


def test_grasped_box_is_lifted_by_friction_like_robotic(ref: dict[str, Any]) -> None:
    want = ref["grasp"]
    C = scenes.build_grasp(ry)
    got = scenes.run_grasp(ry, C, physx(C), np.array(want["ways"]))
    lifted = got["z_lifted"] - got["z_before"]
    assert lifted > 0.15 and abs(got["z_lifted"] - want["z_lifted"]) < 0.01
    assert got["slip"] < 5e-3
    # the fingers stop at the object's 4 cm (robotic's squeeze it by 1.7 mm)
    assert abs(got["finger_when_closed"] - want["finger_when_closed"]) < 3e-3
    # done once the fingers stop: ours meet the object after 0.6 s and stop; robotic's
    # keep sinking into it (its contacts are softer) until 1.35 s
    assert got["close_time"] is not None and 0.5 < got["close_time"] <= want["close_time"]
    # nothing attached it: the object is still a free frame of its own
    assert C.getFrame("obj").getParent() is None


def test_free_fingers_close_at_robotic_speed(ref: dict[str, Any]) -> None:
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    got = scenes.run_finger(ry, C, physx(C))
    want = ref["finger"]
    # the drive's terminal speed kp/kd · 0.01·speed = 3 cm/s: within 1 mm all the way
    assert np.max(np.abs(np.array(got["widths_every_100ms"]) - np.array(want["widths_every_100ms"]))) < 1e-3
    assert abs(got["done_time"] - want["done_time"]) < 0.1


def test_botop_grasps_lifts_and_drops_a_cube() -> None:
    """botop_1_intro's grasp on the physics BotOp: close on the object, lift it fast, it
    stays between the fingers; open, it falls back to the table."""
    want = load_reference("physics")["grasp"]
    C = scenes.build_grasp(ry)
    ways = np.array(want["ways"])
    bot = ry.BotOp(C, useRealRobot=False, timeScale=100.0)
    bot.gripperMove(ry._left, 0.075, 0.1)
    bot.wait(C, forKeyPressed=False, forTimeToEnd=False, forGripper=True)
    bot.move(ways, [2.0, 3.0])
    bot.wait(C, forKeyPressed=False, forTimeToEnd=True)
    z0 = C.getFrame("obj").getPosition()[2]
    bot.gripperMove(ry._left, 0.03, 0.05)
    bot.wait(C, forKeyPressed=False, forTimeToEnd=False, forGripper=True)
    assert abs(bot.getGripperPos(ry._left) - 0.04) < 3e-3
    rel0 = C.getFrame("obj").getPosition() - C.getFrame("l_gripper").getPosition()
    bot.move(np.stack([ways[0], bot.get_qHome()]), [0.1, 0.5])
    bot.wait(C, forKeyPressed=False, forTimeToEnd=True)
    bot.sync(C, 0.5)
    rel1 = C.getFrame("obj").getPosition() - C.getFrame("l_gripper").getPosition()
    assert C.getFrame("obj").getPosition()[2] > z0 + 0.2
    # a 0.1 s jerk upwards: the box may slide a little along its 20 cm, it stays held
    assert np.linalg.norm(rel1 - rel0) < 0.02
    bot.gripperMove(ry._left, 0.075, 0.1)
    bot.wait(C, forKeyPressed=False, forTimeToEnd=False, forGripper=True)
    bot.sync(C, 1.5)
    # dropped: back on the table, lying or standing
    assert C.getFrame("obj").getPosition()[2] < 0.76
    del bot


@pytest.fixture(scope="module")
def tutorial() -> dict[str, Any]:
    return run_tutorial(ry)


def test_tutorial_balls_bounce_as_their_restitution_says(tutorial: dict[str, Any], ref: dict[str, Any]) -> None:
    want = ref["tutorial"]
    g, tau = 9.81, 0.01
    for key in ("ball_default", "ball_bouncy"):
        z, zr = np.array(tutorial[key]), np.array(want[key])
        # free fall onto the ground plane: PhysX integrates a 10 ms step in one go (falls
        # g·τ²·n(n+1)/2), rapier in 4 substeps (g·τ²·(n²/2 + n/8)), nearer the exact
        # g·(τn)²/2; the two differ by g·τ²·3n/8 and agree otherwise
        n = np.arange(1, 39)
        assert np.max(np.abs((z[:38] - zr[:38]) - g * tau**2 * 3 * n / 8)) < 2e-3
        # the first rebound's height (restitution² of the drop) within 2 cm
        first = int(np.argmin(zr[:60]))
        assert abs(z[first:].max() - zr[first:].max()) < 0.02
    assert abs(tutorial["ball_default"][-1] - 0.2) < 1e-3


def test_tutorial_pushing_rules(tutorial: dict[str, Any], ref: dict[str, Any]) -> None:
    want = ref["tutorial"]
    # a box without mass is static: it hangs in the air and blocks the stick
    assert np.allclose(tutorial["push_static_box"]["box"], want["push_static_box"]["box"], atol=1e-6)
    assert tutorial["push_static_box"]["q"][0] > -0.5
    # with mass it falls onto the table and the swinging stick pushes it away (robotic:
    # 31 cm from its start; where exactly depends on how it slides along the stick)
    box, boxr = np.array(tutorial["push_dynamic_box"]["box"]), np.array(want["push_dynamic_box"]["box"])
    start = np.array([0.1, 0.35])
    assert np.linalg.norm(box[:2] - start) > 0.2 and np.linalg.norm(boxr[:2] - start) > 0.2
    assert box[0] > start[0] + 0.2 and boxr[0] > start[0] + 0.2
    # on the table (ours may end leaning on the stick by a few degrees)
    assert abs(box[2] - boxr[2]) < 0.01
    assert abs(tutorial["push_dynamic_box"]["q"][0] - want["push_dynamic_box"]["q"][0]) < 0.02
    # transparent shapes are not simulated at all
    assert np.allclose(tutorial["push_transparent_box"]["box"], want["push_transparent_box"]["box"], atol=1e-6)
    assert abs(tutorial["push_transparent_box"]["q"][0] - want["push_transparent_box"]["q"][0]) < 0.02
    # a box on the table link gives the world frame its mass: the table falls
    assert tutorial["push_box_on_table_link"]["free"] == ["world"]
    assert tutorial["push_box_on_table_link"]["box"][2] < 0.45
    # the kinematic engine moves nothing but the joints
    assert np.allclose(tutorial["push_kinematic"]["box"], want["push_kinematic"]["box"], atol=1e-9)
    assert abs(tutorial["push_kinematic"]["q"][0] + 1.0) < 1e-9


def test_tutorial_friction_and_bouncing_per_object(tutorial: dict[str, Any], ref: dict[str, Any]) -> None:
    want = ref["tutorial"]
    off = lambda poses: {k: v[1] > 0.5 for k, v in poses.items()}  # noqa: E731
    got_off, want_off = off(tutorial["friction_blocks"]), off(want["friction_blocks"])
    assert sum(got_off[k] != want_off[k] for k in got_off) <= 2
    # the balls all roll down the slope and away in +y, the bouncier ones farther
    ys = np.array([tutorial["bouncing_balls"][f"ball_{i}"][1] for i in range(10)])
    assert np.all(ys > 1.0)


def test_tutorial_state_reset(tutorial: dict[str, Any], ref: dict[str, Any]) -> None:
    want = ref["tutorial"]
    assert tutorial["stack_free_frames"] == want["stack_free_frames"]
    # setState puts the swapped blocks exactly where asked
    first = np.array(tutorial["stack_first"]["blocks"])
    swapped = np.array(tutorial["stack_swapped"])
    assert np.allclose(swapped[0], first[4], atol=1e-9) and np.allclose(swapped[4], first[0], atol=1e-9)
    # resetting to the initial state and rerunning repeats the first run
    assert np.allclose(tutorial["stack_rerun"]["blocks"], tutorial["stack_first"]["blocks"], atol=1e-6)
    assert abs(tutorial["stack_first"]["q"][0] - want["stack_first"]["q"][0]) < 0.02
    # the finger pushes the stack: the blocks end near robotic's heights
    z, zr = first[:, 2], np.array(want["stack_first"]["blocks"])[:, 2]
    assert np.max(np.abs(z - zr)) < 0.1


def test_state_round_trip_and_determinism() -> None:
    C = scenes.build_drop(ry)
    S = physx(C)
    for _ in range(150):
        S.step([], 0.002, ry.ControlMode.none)
    st = S.getState()
    assert [f.name for f in S.getFreeFrames()] == ["box"]
    traj = []
    for _ in range(100):
        S.step([], 0.002, ry.ControlMode.none)
        traj.append(S.getState().freePos[0].copy())
    # the same run from the same state on a fresh simulation is identical bit for bit
    C2 = scenes.build_drop(ry)
    S2 = physx(C2)
    for _ in range(150):
        S2.step([], 0.002, ry.ControlMode.none)
    for k in range(100):
        S2.step([], 0.002, ry.ControlMode.none)
        assert np.array_equal(S2.getState().freePos[0], traj[k])
    S.setState(st)
    back = S.getState()
    assert np.allclose(back.freePos, st.freePos, atol=1e-12)
    assert np.allclose(back.freeVel, st.freeVel, atol=1e-12)
    assert back.time == st.time


def clutter_run(tau: float, steps: int) -> list[np.ndarray]:
    C = scenes.build_clutter(ry)
    S = physx(C)
    scenes.start_clutter(ry, C, S)
    out = []
    for _ in range(steps):
        S.step([], tau, ry.ControlMode.spline)
        st = S.getState()
        out.append(np.concatenate([st.q, st.qDot, st.freePos.ravel(), st.freeVel.ravel(), [S.getGripperWidth("l_gripper")]]))
    return out


def test_the_arm_sweeping_through_clutter_runs_the_same_bit_for_bit() -> None:
    """The benchmark's scene (pandaSingle, 10 loose objects, the arm sweeping through
    them while the gripper closes), twice from scratch: every joint, joint velocity, object
    pose and velocity is equal bit for bit at every step. (4 ms steps keep the test short;
    the step size does not change what determinism means.)"""
    tau, steps = 0.004, 1000
    first, second = clutter_run(tau, steps), clutter_run(tau, steps)
    for k in range(steps):
        assert np.array_equal(first[k], second[k]), f"step {k}"
    # contacts happened: the arm pushed objects off their spots
    n_obj = 10
    pos0 = first[0][14 : 14 + 7 * n_obj].reshape(n_obj, 7)
    pos1 = first[-1][14 : 14 + 7 * n_obj].reshape(n_obj, 7)
    assert np.sum(np.linalg.norm(pos1[:, :2] - pos0[:, :2], axis=1) > 0.05) >= 2


def test_bad_input_is_a_clear_error() -> None:
    C = scenes.build_drop(ry)
    S = physx(C)
    with pytest.raises(ValueError, match="u_control"):
        S.step([1.0, 2.0], 0.01, ry.ControlMode.position)
    with pytest.raises(Exception, match="nope"):
        S.moveGripper("nope", 0.02, 0.1)
    with pytest.raises(Exception, match="finger"):
        S.moveGripper("box", 0.02, 0.1)
    C2 = ry.Config()
    C2.addFrame("a")
    C2.addFrame("b", "a").setJoint(ry.JT.quatBall)
    with pytest.raises(Exception, match="quatBall"):
        physx(C2)


def test_physics_botop_threads_end_with_their_botop() -> None:
    import gc
    import os

    before = len(os.listdir("/proc/self/task"))
    bots = [ry.BotOp(scenes.build_drop(ry), useRealRobot=False, timeScale=100.0) for _ in range(2)]
    assert len(os.listdir("/proc/self/task")) == before + 2
    for b in bots:
        b.moveTo(b.get_qHome() + 0.1)
    del bots, b
    gc.collect()
    assert len(os.listdir("/proc/self/task")) == before
