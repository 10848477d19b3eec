"""The ext_physx_simulation tutorial's code cells, in order, as one function of the module
`ry` (robotic or robotic_rs): the same calls, without `C.view()` and `time.sleep` (they
only display), returning the numbers the tutorial shows in its windows. Used by
generate_physics.py (robotic 0.4.2 -> physics.json) and tests/python/test_physics.py.
"""

from __future__ import annotations

import numpy as np


def _pose(f) -> list:
    return np.asarray(f.getPose(), dtype=float).tolist()


def run_tutorial(ry) -> dict:
    out: dict = {}

    # -- minimalistic example: a dropping ball, then a bouncier one ---------------------
    def ball_run(C, S):
        tau = 0.01
        zs = []
        for _ in range(200):
            S.step([], tau, ry.ControlMode.none)
            zs.append(float(C.getFrame("ball").getPosition()[2]))
        return zs

    C = ry.Config()
    C.addFrame("ball").setShape(ry.ST.sphere, [0.2]).setMass(0.1).setPosition([0, 0, 1])
    S = ry.Simulation(C, ry.SimulationEngine.physx, verbose=0)
    out["ball_default"] = ball_run(C, S)

    ry.params_clear()
    ry.params_add({"physx/defaultRestitution": 0.9})
    del S
    C.getFrame("ball").setPosition([0, 0, 1])
    S = ry.Simulation(C, ry.SimulationEngine.physx, verbose=0)
    out["ball_bouncy"] = ball_run(C, S)
    del S
    del C
    ry.params_clear()

    # -- pushing a block with a stick held by the robot ----------------------------------
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    C.addFrame("box").setShape(ry.ST.ssBox, size=[0.1, 0.1, 0.1, 0.005]).setColor([1, 0.5, 0]).setPosition([0.1, 0.35, 0.9])
    C.addFrame("stick", "l_gripper").setShape(ry.ST.capsule, size=[0.3, 0.02]).setColor([0.5, 1, 0]).setRelativePosition([0, 0, -0.13])
    C.setJointState([0.0], ["l_panda_joint2"])
    C.setJointState([0.02], ["l_panda_finger_joint1"])
    q0 = C.getJointState()
    X0 = C.getFrameState()

    def move_a_bit(S, T=100):
        tau = 0.01
        q = q0.copy()
        for _ in range(T):
            q[0] = q[0] - tau * 1.0
            S.step(q, tau, ry.ControlMode.position)

    S = ry.Simulation(C, ry.SimulationEngine.physx, verbose=0)
    move_a_bit(S)
    out["push_static_box"] = {"box": _pose(C.getFrame("box")), "q": np.asarray(S.get_q()).tolist()}

    del S
    C.setFrameState(X0)
    C.getFrame("box").setMass(0.1)
    S = ry.Simulation(C, ry.SimulationEngine.physx, verbose=0)
    move_a_bit(S)
    out["push_dynamic_box"] = {"box": _pose(C.getFrame("box")), "q": np.asarray(S.get_q()).tolist()}

    del S
    C.setFrameState(X0)
    C.getFrame("box").setColor([1, 1, 0, 0.5])
    S = ry.Simulation(C, ry.SimulationEngine.physx, verbose=0)
    move_a_bit(S)
    out["push_transparent_box"] = {"box": _pose(C.getFrame("box")), "q": np.asarray(S.get_q()).tolist()}

    del S
    C.setFrameState(X0)
    C.getFrame("box").setColor([1, 1, 0]).setParent(C.getFrame("table")).setRelativePosition([0.1, 0.35, 0.3])
    S = ry.Simulation(C, ry.SimulationEngine.physx, verbose=0)
    move_a_bit(S)
    out["push_box_on_table_link"] = {"box": _pose(C.getFrame("box")), "free": [f.name for f in S.getFreeFrames()]}

    del S
    C.setFrameState(X0)
    C.getFrame("box").unLink()
    S = ry.Simulation(C, ry.SimulationEngine.kinematic, verbose=0)
    move_a_bit(S)
    out["push_kinematic"] = {"box": _pose(C.getFrame("box")), "q": np.asarray(S.get_q()).tolist()}
    del S
    del C

    # -- friction and bouncing per object ------------------------------------------------
    C = ry.Config()
    C.addFrame("table").setShape(ry.ST.ssBox, [2.0, 1.0, 0.1, 0.02]).setColor([0.3]).setPosition([0, 0, 0.3]).setQuaternion([1, -0.25, 0, 0])
    for i in range(10):
        f = C.addFrame(f"block_{i}")
        f.setShape(ry.ST.ssBox, [0.1, 0.2, 0.1, 0.02]).setColor([1, 0.1 * i, 1 - 0.1 * i])
        f.setPosition([0.7 - 0.15 * i, -0.2, 1.0])
        f.setMass(1.0)
        f.setAttributes({"friction": 0.05 * i})
    for i in range(10):
        f = C.addFrame(f"ball_{i}")
        f.setShape(ry.ST.sphere, [0.05]).setColor([1, 0.1 * i, 1 - 0.1 * i])
        f.setPosition([0.7 - 0.15 * i, 0.2, 1.0])
        f.setMass(0.2)
        f.setAttributes({"restitution": 0.5 + 0.1 * i})
    S = ry.Simulation(C, ry.SimulationEngine.physx, verbose=0)
    tau = 0.01
    peak = {f"ball_{i}": 0.0 for i in range(10)}
    landed = {f"ball_{i}": False for i in range(10)}
    for _ in range(200):
        S.step([], tau, ry.ControlMode.none)
        for i in range(10):
            b = C.getFrame(f"ball_{i}")
            z = float(b.getPosition()[2])
            v = S.get_frameVelocities()
            del v
            if not landed[f"ball_{i}"] and z < 0.6:
                landed[f"ball_{i}"] = True
            if landed[f"ball_{i}"]:
                peak[f"ball_{i}"] = max(peak[f"ball_{i}"], z)
    out["friction_blocks"] = {f"block_{i}": _pose(C.getFrame(f"block_{i}")) for i in range(10)}
    out["bouncing_balls"] = {f"ball_{i}": _pose(C.getFrame(f"ball_{i}")) for i in range(10)}
    out["bouncing_peaks"] = peak
    S = 0
    C = 0

    # -- resetting and messing with state ------------------------------------------------
    C = ry.Config()
    for i in range(5):
        f = C.addFrame(f"block_{i}")
        f.setShape(ry.ST.ssBox, [0.2, 0.3, 0.2, 0.02]).setColor([1, 0.2 * i, 1 - 0.2 * i])
        f.setPosition([0, 0, 0.25 * (i + 1)])
        f.setMass(0.1)
    C.addFrame("base").setPosition([1.0, 0, 0.5]).setAttributes({"multibody": True})
    C.addFrame("finger", "base").setShape(ry.ST.ssBox, [0.3, 0.1, 0.1, 0.02]).setColor([0.9]).setMass(0.1).setJoint(ry.JT.transX)
    q0 = C.getJointState()

    def move_finger(S):
        tau = 0.01
        q = q0.copy()
        for _ in range(100):
            q[0] = q[0] - tau * 1.0
            S.step(q, tau, ry.ControlMode.position)

    def blocks(C=C):
        return [_pose(C.getFrame(f"block_{i}")) for i in range(5)]

    S = ry.Simulation(C, ry.SimulationEngine.physx, verbose=0)
    X0 = S.getState()
    out["stack_free_frames"] = [f.name for f in S.getFreeFrames()]
    move_finger(S)
    out["stack_first"] = {"blocks": blocks(), "q": np.asarray(S.get_q()).tolist()}

    state = S.getState()
    X = state.freePos
    A = X[0].copy()
    X[0] = X[4].copy()
    X[4] = A.copy()
    state.freePos = X
    S.setState(state)
    out["stack_swapped"] = blocks()
    move_finger(S)
    out["stack_after_swap"] = {"blocks": blocks(), "q": np.asarray(S.get_q()).tolist()}

    S.setState(X0)
    out["stack_reset"] = blocks()
    move_finger(S)
    out["stack_rerun"] = {"blocks": blocks(), "q": np.asarray(S.get_q()).tolist()}
    del S
    del C
    return out
