"""BotOp's step interface (stepObservation/stepAction), moveAutoTimed's timing and
arrival, and BotOp without a robot (useRealRobot=True runs the simulation).

BotOp runs kinematic (`engine="kinematic"`), as in the recording. Reference numbers:
tests/reference/botop_steps.json, recorded from robotic 0.4.2 by
generate_botop_steps.py (kinematic engine, fresh BotOp at qHome per case). robotic's
`duration` is getTimeToEnd() read just after the call, so it can be one 10 ms control tick
short of the reference's length. Our length is bracketed the same way, in real time
(timeScale 1): with t₀ = get_t() before the call and t₁ after getTimeToEnd() = r, it lies
in [r, r + t₁ − t₀]; the two intervals must overlap. Arrival is checked in accelerated
time.
"""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest
import robotic_rs as ry

FAST = 100.0
HERE = Path(__file__).resolve().parent
REF = json.loads((HERE.parent / "reference" / "botop_steps.json").read_text())


def _paths(q0: np.ndarray) -> dict[str, np.ndarray]:
    spec = importlib.util.spec_from_file_location("generate_botop_steps", HERE.parent / "reference" / "generate_botop_steps.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.paths(q0)


def panda_single() -> ry.Config:
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    return C


def check_length(bot: ry.BotOp, call, robotic_duration: float) -> None:
    """`call()` appends a reference whose length must agree with robotic's `duration`."""
    t0 = bot.get_t()
    call()
    r = bot.getTimeToEnd()
    t1 = bot.get_t()
    assert r <= robotic_duration + 0.011 + 1e-9 and r + (t1 - t0) >= robotic_duration - 1e-9, (r, t1 - t0, robotic_duration)


def run_to_end(bot: ry.BotOp, C: ry.Config) -> None:
    while bot.getTimeToEnd() > 0:
        bot.sync(C, 0.05)
    bot.sync(C, 0.0)


@pytest.mark.parametrize("case", [c for c in REF["moveAutoTimed"] if "error" not in c], ids=lambda c: f"{c['path']}-{c['maxVel']}-{c['maxAcc']}")
def test_move_auto_timed_matches_robotic_and_arrives(case: dict) -> None:
    C = panda_single()
    q0 = C.getJointState()
    np.testing.assert_allclose(q0, REF["qHome"], atol=1e-12)
    path = _paths(q0)[case["path"]]
    realtime = ry.BotOp(C, useRealRobot=False, timeScale=1.0, engine="kinematic")
    check_length(realtime, lambda: realtime.moveAutoTimed(path, case["maxVel"], case["maxAcc"]), case["duration"])
    bot = ry.BotOp(C, useRealRobot=False, timeScale=FAST, engine="kinematic")
    bot.moveAutoTimed(path, case["maxVel"], case["maxAcc"])
    run_to_end(bot, C)
    np.testing.assert_allclose(bot.get_q(), case["end"], atol=1e-9)
    np.testing.assert_allclose(C.getJointState(), path[-1], atol=1e-9)


def test_move_auto_timed_refuses_short_paths_as_robotic() -> None:
    refused = [c for c in REF["moveAutoTimed"] if "error" in c]
    assert refused and all("smooth paths" in c["error"] for c in refused)
    C = panda_single()
    q0 = C.getJointState()
    bot = ry.BotOp(C, useRealRobot=False, timeScale=FAST, engine="kinematic")
    with pytest.raises(ValueError, match="at least 16 waypoints, given 10"):
        bot.moveAutoTimed(_paths(q0)["smooth_K10"], 1.0, 1.0)
    with pytest.raises(ValueError, match="maxVel and maxAcc"):
        bot.moveAutoTimed(_paths(q0)["smooth_K20"], 0.0, 1.0)
    with pytest.raises(ValueError):
        bot.moveAutoTimed(np.zeros((20, 6)), 1.0, 1.0)
    assert bot.getTimeToEnd() <= 0


def test_move_auto_timed_back_along_a_komo_path_arrives() -> None:
    # The tutorial's case: a 40-waypoint KOMO path out, then moveAutoTimed back to home.
    C = panda_single()
    q0 = C.getJointState()
    C.addFrame("way").setShape(ry.ST.marker, [0.1]).setPosition([0.4, 0.2, 1.0])
    komo = ry.KOMO(C, 4, 10, 2, False)
    komo.addControlObjective([], 0, 1e-1)
    komo.addControlObjective([], 2, 1e0)
    komo.addObjective([1, 4], ry.FS.positionDiff, ["l_gripper", "way"], ry.OT.eq, [1e1])
    komo.addObjective([4], ry.FS.jointState, [], ry.OT.eq, [1e1], [], 1)
    assert ry.NLP_Solver(komo.nlp(), verbose=0).solve().feasible
    path = komo.getPath()
    assert path.shape == (40, 7)
    bot = ry.BotOp(C, useRealRobot=False, timeScale=FAST, engine="kinematic")
    bot.move(path, [4.0])
    run_to_end(bot, C)
    back = np.vstack([path[::-1][1:], q0[None, :]])
    bot.moveAutoTimed(back, 1.0, 1.0)
    assert 0 < bot.getTimeToEnd() < 15
    run_to_end(bot, C)
    assert np.abs(bot.get_q() - q0).max() < 1e-9


@pytest.mark.parametrize("case", REF["stepAction"], ids=lambda c: f"lmbda{c['lmbda']}-xi{c['xi']}")
def test_step_action_from_rest_matches_robotic(case: dict) -> None:
    C = panda_single()
    bot = ry.BotOp(C, useRealRobot=False, timeScale=FAST, engine="kinematic")
    t_before = bot.get_t()
    obs = bot.stepObservation()
    assert isinstance(obs, ry.StepObservation)
    assert t_before <= obs.ctrlTime <= bot.get_t()
    np.testing.assert_allclose(obs.qpos, REF["qHome"], atol=1e-12)
    np.testing.assert_allclose(obs.qref, REF["qHome"], atol=1e-12)
    np.testing.assert_array_equal(obs.qvel, np.zeros(7))
    realtime = ry.BotOp(C, useRealRobot=False, timeScale=1.0, engine="kinematic")
    obs_rt = realtime.stepObservation()
    check_length(realtime, lambda: realtime.stepAction(np.array(case["delta"]), obs_rt, case["lmbda"], case["maxAccel"], case["xi"]), case["duration"])
    bot.stepAction(np.array(case["delta"]), obs, case["lmbda"], case["maxAccel"], case["xi"])
    run_to_end(bot, C)
    np.testing.assert_allclose(bot.get_q(), case["end"], atol=1e-9)


def test_step_action_in_motion_continues_and_checks_its_input() -> None:
    C = panda_single()
    bot = ry.BotOp(C, useRealRobot=False, timeScale=FAST, engine="kinematic")
    q = bot.get_qHome()
    q[0] += 0.5
    bot.moveTo(q, 1.0)
    bot.sync(C, 0.2)
    obs = bot.stepObservation()
    assert np.abs(obs.qvel).max() > 0  # mid-motion
    bot.stepAction(np.zeros(7), obs, 0.1)
    # position and velocity stay continuous where the new reference starts
    assert np.abs(bot.get_q() - obs.qpos).max() < 0.05
    run_to_end(bot, C)
    np.testing.assert_allclose(bot.get_q(), obs.qref + 2 * (1 - 2) * 0.1 * obs.qvel, atol=1e-9)
    with pytest.raises(ValueError, match="7 finite numbers"):
        bot.stepAction(np.zeros(6), obs, 0.1)
    with pytest.raises(ValueError, match="lmbda"):
        bot.stepAction(np.zeros(7), obs, 0.0)


def test_real_robot_request_runs_the_simulation_with_a_message(capsys: pytest.CaptureFixture[str]) -> None:
    C = panda_single()
    bot = ry.BotOp(C, useRealRobot=True, timeScale=FAST, engine="kinematic")
    assert "no real-robot interface" in capsys.readouterr().out
    q = bot.get_qHome()
    q[1] += 0.2
    bot.moveTo(q)
    run_to_end(bot, C)
    np.testing.assert_allclose(bot.get_q(), q, atol=1e-9)
    del bot
    ry.params_add({"bot/blockRealRobot": True})
    try:
        ry.BotOp(C, useRealRobot=True, timeScale=FAST, engine="kinematic")
        assert capsys.readouterr().out == ""
    finally:
        ry.params_add({"bot/blockRealRobot": False})
