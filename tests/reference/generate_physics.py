"""Records robotic 0.4.2's physx results on our physics scenes -> physics.json.

Run with the Python that has the reference package (nothing here opens a window, but
xvfb-run keeps robotic from needing a display):

    xvfb-run -a python tests/reference/generate_physics.py

The same file defines the scenes for both packages (`build_*` take the module `ry`), so
tests/python/test_physics.py replays exactly these inputs on robotic_rs. Joint paths that
robotic's solvers computed are stored in the JSON and replayed from there, so both
packages see the same commands.
"""

from __future__ import annotations

import json
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "physics.json")

TABLE_TOP = 0.65  # pandaSingle's table: centre z 0.6, thickness 0.1
TAU = 0.001  # the step of the engine-level scenes


def settle_time(t: np.ndarray, z: np.ndarray, tol: float = 1e-3) -> float:
    """The first time after which z stays within `tol` of its final value."""
    far = np.nonzero(np.abs(z - z[-1]) > tol)[0]
    return float(t[far[-1] + 1]) if far.size else float(t[0])


def tilt(quat: np.ndarray) -> float:
    """Angle (rad) between a frame's z axis and the world's, from [w x y z]."""
    w, x, y, z = quat
    zz = 1 - 2 * (x * x + y * y)
    return float(math.acos(max(-1.0, min(1.0, zz))))


# --- scenes ----------------------------------------------------------------------------


def build_drop(ry):
    """A 6 cm box, 0.1 kg, dropped from 0.3 m above its resting height onto the table."""
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    C.addFrame("box").setShape(ry.ST.ssBox, [0.06, 0.06, 0.06, 0.005]).setPosition([0.3, 0.2, TABLE_TOP + 0.03 + 0.3]).setMass(0.1)
    return C


TIP_ANGLE = math.radians(30)
TIP_HALF = 0.05
TIP_R = 0.005


def build_tip(ry):
    """A 10 cm box standing on one edge with its faces 30 degrees from flat."""
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    core = TIP_HALF - TIP_R
    z = TABLE_TOP + core * (math.cos(TIP_ANGLE) + math.sin(TIP_ANGLE)) + TIP_R
    q = [math.cos(TIP_ANGLE / 2), math.sin(TIP_ANGLE / 2), 0.0, 0.0]
    C.addFrame("box").setShape(ry.ST.ssBox, [0.1, 0.1, 0.1, TIP_R]).setPosition([0.3, 0.2, z]).setQuaternion(q).setMass(0.2)
    return C


PUSH_BOX = [0.0, 0.35, TABLE_TOP + 0.03]


def build_push(ry):
    """A 6 cm box on the table in the way of the gripper, which sweeps along +x."""
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    C.addFrame("box").setShape(ry.ST.ssBox, [0.06, 0.06, 0.06, 0.005]).setPosition(PUSH_BOX).setMass(0.1)
    return C


def build_grasp(ry):
    """botop_1_intro's object: a 4 × 20 × 10 cm box, 0.1 kg, standing on the table."""
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    C.addFrame("obj").setPosition([-0.25, 0.1, 0.7]).setShape(ry.ST.ssBox, [0.04, 0.2, 0.1, 0.005]).setColor([1, 0.5, 0]).setMass(0.1).setContact(True)
    return C


def build_clutter(ry):
    """pandaSingle with 10 loose objects (6 cm boxes, balls and cylinders, 0.1 kg) dropped
    onto the table around the gripper: the benchmark's and the determinism test's scene."""
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    for i in range(10):
        x = -0.3 + 0.15 * (i % 5)
        y = 0.25 + 0.12 * (i // 5)
        f = C.addFrame(f"obj{i}").setPosition([x, y, 0.75 + 0.02 * i])
        if i % 3 == 0:
            f.setShape(ry.ST.ssBox, [0.06, 0.06, 0.06, 0.005])
        elif i % 3 == 1:
            f.setShape(ry.ST.sphere, [0.03])
        else:
            f.setShape(ry.ST.ssCylinder, [0.06, 0.03, 0.005])
        # robotic derives the inertia from the shape: the mass comes after it
        f.setMass(0.1)
    return C


# The gripper 3.5 cm above the table, 0.5 m in front of the arm's base, pointing down (IK).
CLUTTER_LOW = [0.0, 0.445, 0.0, -2.369, 0.0, 2.815, -0.5]


def start_clutter(ry, C, S):
    """The arm's sweep through the clutter: down to the table in 1 s, then joint 1 swings
    the gripper on an arc through the front row and back (3 s), while the gripper closes.
    Dense waypoints, so that the reference spline passes close to them."""
    q0, low = np.asarray(C.getJointState()), np.array(CLUTTER_LOW)
    low[0] = 0.8
    t = np.linspace(0.1, 4.0, 40)
    down = np.clip(t, 0, 1)
    swing = 0.8 * np.cos(np.pi * np.clip(t - 1, 0, 3) / 1.5)
    path = q0[None, :] + down[:, None] * (low - q0)[None, :]
    path[:, 0] = down * swing
    S.setSplineRef(path, t.tolist())
    S.moveGripper("l_gripper", 0.0, 0.3)


# --- replays (shared by both packages) -------------------------------------------------


def run_drop(ry, C, S, steps=1000):
    f = C.getFrame("box")
    t, z = [], []
    for k in range(steps):
        S.step([], TAU, ry.ControlMode.none)
        t.append((k + 1) * TAU)
        z.append(float(f.getPosition()[2]))
    t, z = np.array(t), np.array(z)
    return {
        "z_final": z[-1],
        "settle_time": settle_time(t, z),
        "z_every_10ms": z[9::10].tolist(),
        "pose_final": np.asarray(f.getPose()).tolist(),
    }


def run_tip(ry, C, S, steps=1500):
    f = C.getFrame("box")
    t, angle, pos = [], [], []
    for k in range(steps):
        S.step([], TAU, ry.ControlMode.none)
        t.append((k + 1) * TAU)
        angle.append(tilt(np.asarray(f.getQuaternion())))
        pos.append(np.asarray(f.getPosition()).tolist())
    angle = np.array(angle)
    flat = np.nonzero(angle < math.radians(1))[0]
    return {
        "tilt_final": float(angle[-1]),
        "time_flat": float(t[flat[0]]) if flat.size else None,
        "position_final": pos[-1],
        "tilt_every_10ms": angle[9::10].tolist(),
    }


def run_push(ry, C, S, path, tau=0.01):
    """Position control through the joint path (one row per step of tau), then 0.5 s rest."""
    f = C.getFrame("box")
    for q in path:
        S.step(np.asarray(q), tau, ry.ControlMode.position)
    for _ in range(int(0.5 / tau)):
        S.step(np.asarray(path[-1]), tau, ry.ControlMode.position)
    return {"box_final": np.asarray(f.getPose()).tolist(), "q_final": np.asarray(S.get_q()).tolist()}


def run_grasp(ry, C, S, ways, tau=0.01):
    """Approach along the KOMO waypoints, close on the object, lift back up, hold."""
    obj, g = C.getFrame("obj"), C.getFrame("l_gripper")
    S.moveGripper("l_gripper", 0.075, 0.3)
    S.setSplineRef(np.asarray(ways), [2.0, 3.0])
    for _ in range(int(3.5 / tau)):
        S.step([], tau, ry.ControlMode.spline)
    z_before = float(obj.getPosition()[2])
    S.moveGripper("l_gripper", 0.0, 0.3)
    closed_at = None
    for k in range(int(2.0 / tau)):
        S.step([], tau, ry.ControlMode.spline)
        if closed_at is None and S.gripperIsDone("l_gripper"):
            closed_at = (k + 1) * tau
    width = float(S.getGripperWidth("l_gripper"))
    rel0 = np.asarray(obj.getPosition()) - np.asarray(g.getPosition())
    S.setSplineRef(np.asarray(ways[0]).reshape(1, -1), [1.0])
    for _ in range(int(2.0 / tau)):
        S.step([], tau, ry.ControlMode.spline)
    rel1 = np.asarray(obj.getPosition()) - np.asarray(g.getPosition())
    return {
        "z_before": z_before,
        "z_lifted": float(obj.getPosition()[2]),
        "gripper_z_lifted": float(g.getPosition()[2]),
        "finger_when_closed": width,
        "close_time": closed_at,
        "slip": float(np.linalg.norm(rel1 - rel0)),
    }


def run_finger(ry, C, S, tau=TAU):
    """A free gripper closing from open to 0 at speed 0.3: its width every 0.1 s, and when
    it reports done."""
    S.moveGripper("l_gripper", 0.0, 0.3)
    widths, done = [], None
    for k in range(int(2.0 / tau)):
        S.step([], tau, ry.ControlMode.none)
        if done is None and S.gripperIsDone("l_gripper"):
            done = (k + 1) * tau
        if (k + 1) % int(round(0.1 / tau)) == 0:
            widths.append(float(S.getGripperWidth("l_gripper")))
    return {"widths_every_100ms": widths, "done_time": done}


# --- robotic-only: joint paths ---------------------------------------------------------


def ik(ry, C, pos):
    """Joint state with the gripper at pos, pointing down (z of the gripper frame up)."""
    komo = ry.KOMO(C, 1, 1, 0, False)
    komo.addObjective([], ry.FS.jointState, [], ry.OT.sos, [1e-1], C.getJointState())
    komo.addObjective([], ry.FS.position, ["l_gripper"], ry.OT.eq, [1e1], pos)
    komo.addObjective([], ry.FS.vectorZ, ["l_gripper"], ry.OT.eq, [1e1], [0, 0, 1])
    ry.NLP_Solver(komo.nlp(), verbose=0).solve()
    return komo.getPath()[0]


def push_path(ry):
    C = build_push(ry)
    C.delFrame(C.getFrame("box"))
    z = TABLE_TOP + 0.03
    q_start = ik(ry, C, [-0.15, 0.35, z])
    C.setJointState(q_start)
    q_end = ik(ry, C, [0.15, 0.35, z])
    steps = 200
    # a rest-to-rest cubic in joint space, 2 s in steps of 10 ms
    s = np.linspace(0, 1, steps + 1)[1:]
    blend = 3 * s**2 - 2 * s**3
    path = q_start[None, :] + blend[:, None] * (q_end - q_start)[None, :]
    return q_start, path


def grasp_ways(ry):
    C = build_grasp(ry)
    way0 = C.addFrame("way0", "obj").setShape(ry.ST.marker, [0.1]).setRelativePosition([0, 0, 0.2])
    way1 = C.addFrame("way1", "obj").setShape(ry.ST.marker, [0.1]).setRelativePosition([0, 0.0, 0.03])
    del way0, way1
    komo = ry.KOMO()
    komo.setTiming(2.0, 1, 5.0, 0)
    komo.setConfig(C, True)
    komo.addControlObjective([], 0, 1e-0)
    komo.addObjective([], ry.FS.accumulatedCollisions, [], ry.OT.eq)
    komo.addObjective([], ry.FS.jointLimits, [], ry.OT.ineq)
    komo.addObjective([1.0], ry.FS.poseDiff, ["l_gripper", "way0"], ry.OT.eq, [1e1])
    komo.addObjective([2.0], ry.FS.poseDiff, ["l_gripper", "way1"], ry.OT.eq, [1e1])
    ry.NLP_Solver().setProblem(komo.nlp()).setOptions(stopTolerance=1e-2, verbose=0).solve()
    return komo.getPath()


def main() -> None:
    import robotic as ry

    ry.params_add({"physx/verbose": 0})
    out: dict = {"robotic": "0.4.2", "tau": TAU}

    C = build_drop(ry)
    out["drop"] = run_drop(ry, C, ry.Simulation(C, ry.SimulationEngine.physx, 0))

    C = build_tip(ry)
    out["tip"] = run_tip(ry, C, ry.Simulation(C, ry.SimulationEngine.physx, 0))

    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    out["finger"] = run_finger(ry, C, ry.Simulation(C, ry.SimulationEngine.physx, 0))

    q_start, path = push_path(ry)
    C = build_push(ry)
    C.setJointState(q_start)
    res = run_push(ry, C, ry.Simulation(C, ry.SimulationEngine.physx, 0), path)
    out["push"] = {"q_start": q_start.tolist(), "path": path.tolist(), **res}

    ways = grasp_ways(ry)
    C = build_grasp(ry)
    res = run_grasp(ry, C, ry.Simulation(C, ry.SimulationEngine.physx, 0), ways)
    out["grasp"] = {"ways": np.asarray(ways).tolist(), **res}

    sys.path.insert(0, HERE)
    from physics_tutorial import run_tutorial

    out["tutorial"] = run_tutorial(ry)

    with open(OUT, "w") as fh:
        json.dump(out, fh, indent=1)
    print("wrote", OUT)
    for k in ("drop", "tip"):
        print(k, {a: b for a, b in out[k].items() if not isinstance(b, list)})
    print("push", out["push"]["box_final"])
    print("grasp", {a: b for a, b in out["grasp"].items() if a != "ways"})


if __name__ == "__main__":
    main()
