"""Side-by-side benchmark of manipulation planning: `robotic_rs` against `robotic` 0.4.2.

Usage:

    python benches/bench_manipulation.py            # both modules
    python benches/bench_manipulation.py --quick    # fewer repetitions
    python benches/bench_manipulation.py --json out.json

The cases are the komo_3_manipulation tutorial's helper problems and the ext_rrt
tutorial's path finding, each a function of the module object `ry`, so both packages run
the same calls. Each module runs in its own worker subprocess (as benches/bench_python.py
does; the reference lives in /opt/rai-venv). A case's time is the median wall-clock time
of one problem, set-up and solve; its success rate counts the solutions that achieve what
the problem asks for, judged by the same geometric checks in both packages:

* grasps: feasible, gripper within 5 mm of the grasp point, axes aligned;
* pick and place: feasible, and the box, carried kinematically as the tutorial does,
  within 1 cm of its target on the table;
* motions and pushes: feasible, the path ends where asked (motions) or the box within
  1 cm of its target (pushes);
* RRT: a path from start to goal that does not penetrate (summed penetration < 1e-3)
  anywhere on its straight segments re-checked at 1/100 of the step size.

robotic 0.4.2's `KOMO.initWithWaypoints` crashes the process, and its helper calls it for
every motion problem: for robotic that call is replaced by RAI's rule for one waypoint
through `initWithPath` (tests/reference/manipulation_problems.py), the same
initialization robotic_rs's helper uses. robotic's `sub_motion` passes its
`quaternion_norms` argument into the `joint_limits` slot, so its sub-motions have no
joint limits; robotic_rs keeps them.

Inputs are fixed: biases and targets come from `numpy.random.default_rng` with fixed
seeds; RRT runs `rnd_seed(i)` for its i-th repetition in both packages.
"""

import argparse
import atexit
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests", "reference"))
MODULES = ["robotic_rs", "robotic"]
# Where robotic 0.4.2 is installed (tests/reference/README.md): $RY_REFERENCE_PYTHON, else the
# reference venv that README sets up.
REFERENCE_VENV_PYTHON = os.environ.get("RY_REFERENCE_PYTHON", "/opt/rai-venv/bin/python")
GRIPPER, PALM, TABLE = "l_gripper", "l_palm", "table"

# The two-Panda goal of the Rust bench (benches/benches/rrt.rs): both grippers over the
# table centre, arms crossing.
PANDAS_GOAL = [-0.4, 0.9, -0.6, -1.66, -0.15, 2.15, -0.5, 1.16, 0.72, 0.01, -1.76, -0.61, 2.25, -0.5]


def median(xs):
    s = sorted(xs)
    n = len(s)
    if not n:
        return float("nan")
    return s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])


def solve_quiet(M):
    return M.solve(verbose=0)


def grasp_ok(np, C, path_q, box, check_axis):
    D = C
    D.setJointState(path_q)
    pg = np.asarray(D.getFrame(GRIPPER).getPosition())
    pb = np.asarray(D.getFrame(box).getPosition())
    Rg = np.asarray(D.getFrame(GRIPPER).getRotationMatrix())
    Rb = np.asarray(D.getFrame(box).getRotationMatrix())
    return check_axis(pg, pb, Rg, Rb)


def run_trials(trials):
    """trials: list of callables returning (seconds, success)."""
    ts, ok = [], 0
    for trial in trials:
        t, s = trial()
        ts.append(t)
        ok += bool(s)
    return median(ts), ok / len(trials)


def case_top_grasp(ry, np, reps, P):
    C = P.komo3(ry)
    trials = []
    for d in ["xy", "xz", "yx", "yz", "zx", "zy"] * reps["grasp"]:

        def trial(d=d):
            t0 = time.perf_counter()
            M = ry.KOMO_ManipulationHelper()
            M.setup_inverse_kinematics(C)
            M.grasp_top_box(1.0, GRIPPER, "box", d)
            ret = solve_quiet(M)
            dt = time.perf_counter() - t0
            if not ret.feasible:
                return dt, False
            a, b = "xyz".index(d[0]), "xyz".index(d[1])
            D = P.komo3(ry)
            ok = grasp_ok(np, D, M.path[0], "box", lambda pg, pb, Rg, Rb: np.linalg.norm(pg - pb) < 5e-3
                          and abs(abs(Rg[:, 0] @ Rb[:, a]) - 1) < 1e-2 and abs(abs(Rg[:, 2] @ Rb[:, b]) - 1) < 1e-2)
            return dt, ok

        trials.append(trial)
    return run_trials(trials)


def case_box_grasp(ry, np, reps, P):
    rng = np.random.default_rng(1)
    C = P.komo3(ry)
    size = np.asarray(C.getFrame("box").getSize())[:3]
    trials = []
    for d in "xyz" * reps["grasp"] * 2:
        bias = C.getJointState() + rng.normal(0, 0.5, 7)

        def trial(d=d, bias=bias):
            t0 = time.perf_counter()
            M = ry.KOMO_ManipulationHelper()
            M.setup_inverse_kinematics(C)
            M.bias(1.0, bias, 1e0)
            M.grasp_box(1.0, GRIPPER, "box", PALM, d, margin=0.02)
            ret = solve_quiet(M)
            dt = time.perf_counter() - t0
            if not ret.feasible:
                return dt, False
            i = "xyz".index(d)
            other = [j for j in range(3) if j != i]

            def check(pg, pb, Rg, Rb):
                rel = Rb.T @ (pg - pb)
                return abs(rel[i]) < 5e-3 and np.all(np.abs(rel[other]) <= 0.5 * size[other] - 0.02 + 5e-3) and abs(abs(Rg[:, 0] @ Rb[:, i]) - 1) < 1e-2

            return dt, grasp_ok(np, P.komo3(ry), M.path[0], "box", check)

        trials.append(trial)
    return run_trials(trials)


def case_cylinder_grasp(ry, np, reps, P):
    rng = np.random.default_rng(2)
    C = P.komo3(ry)
    trials = []
    for _ in range(6 * reps["grasp"]):
        bias = C.getJointState() + rng.normal(0, 0.5, 7)

        def trial(bias=bias):
            t0 = time.perf_counter()
            M = ry.KOMO_ManipulationHelper()
            M.setup_inverse_kinematics(C)
            M.bias(1.0, bias, 1e0)
            M.grasp_cylinder(1.0, GRIPPER, "capsule", PALM)
            ret = solve_quiet(M)
            dt = time.perf_counter() - t0
            if not ret.feasible:
                return dt, False

            def check(pg, pc, Rg, Rc):
                rel = Rc.T @ (pg - pc)
                return np.linalg.norm(rel[:2]) < 5e-3 and abs(rel[2]) <= 0.08 + 5e-3 and abs(Rg[:, 0] @ Rc[:, 2]) < 1e-2

            return dt, grasp_ok(np, P.komo3(ry), M.path[0], "capsule", check)

        trials.append(trial)
    return run_trials(trials)


def pnp_problem(ry, C, grasp, xy):
    M = ry.KOMO_ManipulationHelper()
    M.setup_pick_and_place_waypoints(C, GRIPPER, "box")
    M.grasp_box(1.0, GRIPPER, "box", PALM, grasp)
    M.place_box(2.0, "box", TABLE, PALM, "z")
    M.target_relative_xy_position(2.0, "box", TABLE, list(xy))
    return M


def placed_ok(np, C, M, xy):
    """The tutorial's kinematic replay on a copy; the box within 1 cm of xy on the table."""
    C.setJointState(M.path[0])
    C.attach(GRIPPER, "box")
    C.setJointState(M.path[1])
    rel = np.asarray(C.getFrame("box").getPosition()) - np.asarray(C.getFrame(TABLE).getPosition())
    top = 0.5 * np.asarray(C.getFrame(TABLE).getSize())[2] + 0.03
    return np.linalg.norm(rel[:2] - np.asarray(xy)) < 1e-2 and abs(rel[2] - top) < 1e-2


def case_pnp_waypoints(ry, np, reps, P):
    C = P.komo3(ry)
    trials = []
    for i in range(5 * reps["pnp"]):
        grasp, xy = "xyy"[i % 3], [(i % 5) * 0.1 - 0.2, 0.2]

        def trial(grasp=grasp, xy=xy):
            t0 = time.perf_counter()
            M = pnp_problem(ry, C, grasp, xy)
            ret = solve_quiet(M)
            dt = time.perf_counter() - t0
            return dt, bool(ret.feasible) and placed_ok(np, P.komo3(ry), M, xy)

        trials.append(trial)
    return run_trials(trials)


def case_pnp_motion(ry, np, reps, P):
    """The two sub-motions between solved pick-and-place waypoints (retract/approach, and
    carrying the box clear of the table); the waypoint solve is not timed."""
    C = P.komo3(ry)
    trials = []
    for i in range(3 * reps["pnp"]):
        xy = [(i % 5) * 0.1 - 0.2, 0.2]
        W = pnp_problem(ry, C, "y", xy)
        if not solve_quiet(W).feasible:
            continue

        def trial(W=W):
            t0 = time.perf_counter()
            M1 = W.sub_motion(0)
            M1.retract([0.0, 0.2], GRIPPER)
            M1.approach([0.8, 1.0], GRIPPER)
            r1 = solve_quiet(M1)
            M2 = W.sub_motion(1)
            M2.no_collisions([], [TABLE, "box"])
            r2 = solve_quiet(M2)
            dt = time.perf_counter() - t0
            ok = bool(r1.feasible and r2.feasible)
            ok = ok and np.linalg.norm(M1.path[-1] - W.path[0]) < 1e-2 and np.linalg.norm(M2.path[-1] - W.path[1]) < 2e-2
            return dt, ok

        trials.append(trial)
    return run_trials(trials)


def case_endless_pnp(ry, np, reps, P):
    """The endless-box demo's waypoints from its start: 2 grasps x 6 placements of the long
    box, most of them infeasible (the time is then the time to give up)."""
    C = P.endless(ry)
    table = np.asarray(C.getFrame(TABLE).getPosition())
    i_box = C.getFrameNames().index("box")
    trials = []
    for grasp, place in [(g, p) for g in "yz" for p in ["x", "y", "z", "xNeg", "yNeg", "zNeg"]] * reps["grasp"]:

        def trial(grasp=grasp, place=place):
            t0 = time.perf_counter()
            M = ry.KOMO_ManipulationHelper()
            M.setup_pick_and_place_waypoints(C, GRIPPER, "box", homing_scale=1e-1)
            M.grasp_box(1.0, GRIPPER, "box", PALM, grasp)
            M.place_box(2.0, "box", TABLE, PALM, place)
            M.no_collisions([], [PALM, TABLE])
            M.target_relative_xy_position(2.0, "box", TABLE, [0.2, 0.3])
            ret = solve_quiet(M)
            dt = time.perf_counter() - t0
            if not ret.feasible:
                return dt, False
            X = M.komo.getPathFrames()
            return dt, np.linalg.norm(X[-1, i_box, :2] - table[:2] - [0.2, 0.3]) < 1e-2

        trials.append(trial)
    return run_trials(trials)


def case_point_to_point(ry, np, reps, P):
    C = P.komo3(ry)
    G = ry.KOMO_ManipulationHelper()
    G.setup_inverse_kinematics(C)
    G.grasp_box(1.0, GRIPPER, "box", PALM, "y")
    solve_quiet(G)
    q1 = G.komo.getPath()[0]
    trials = []
    for _ in range(3 * reps["pnp"]):

        def trial():
            t0 = time.perf_counter()
            M = ry.KOMO_ManipulationHelper()
            M.setup_point_to_point_motion(C, q1)
            M.retract([0.0, 0.2], GRIPPER)
            ret = solve_quiet(M)
            dt = time.perf_counter() - t0
            return dt, bool(ret.feasible) and np.linalg.norm(M.path[-1] - q1) < 1e-2

        trials.append(trial)
    return run_trials(trials)


def case_push(ry, np, reps, P):
    rng = np.random.default_rng(3)
    C = P.endless(ry)
    C.getFrame("l_panda_finger_joint1").setJointState(np.array([0.01]))
    trials = []
    for _ in range(5 * reps["pnp"]):
        goal = np.array([0.1, 0.35]) + rng.uniform(-0.1, 0.1, 2)

        def trial(goal=goal):
            t0 = time.perf_counter()
            M = ry.KOMO_ManipulationHelper()
            M.setup_sequence(C, 2, 1e-1, accumulated_collisions=False)
            M.komo.addFrameDof("obj_trans", TABLE, ry.JT.transXY, False, "box")
            M.komo.addRigidSwitch(1.0, ["obj_trans", "box"])
            M.straight_push([1.0, 2.0], "box", GRIPPER, TABLE)
            M.komo.addObjective([2.0], ry.FS.position, ["box"], ry.OT.eq, 1e1 * np.array([[1, 0, 0], [0, 1, 0]]), [*goal, 0.0])
            ret = solve_quiet(M)
            dt = time.perf_counter() - t0
            if not ret.feasible:
                return dt, False
            X = M.komo.getPathFrames()
            i = C.getFrameNames().index("box")
            return dt, np.linalg.norm(X[-1, i, :2] - goal) < 1e-2

        trials.append(trial)
    return run_trials(trials)


def dense_ok(np, C, path, stepsize):
    if path is None or len(path) < 2:
        return False
    for a, b in zip(path[:-1], path[1:]):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / (stepsize / 100))))
        for s in np.linspace(0.0, 1.0, n + 1):
            C.setJointState((1 - s) * a + s * b)
            C.computeCollisions()
            if C.coll_totalViolation() >= 1e-3:
                return False
    return True


def rrt_case(ry, np, reps, C, q0, qT):
    ts, ok = [], 0
    n = reps["rrt"]
    for i in range(n):
        ry.rnd_seed(i)
        rrt = ry.RRT_PathFinder()
        rrt.setProblem(C)
        rrt.setStartGoal([q0], [qT])
        t0 = time.perf_counter()
        ret = rrt.solve(0)
        ts.append(time.perf_counter() - t0)
        path = np.asarray(ret.x) if ret.feasible else None
        good = path is not None and np.allclose(path[0], q0) and np.allclose(path[-1], qT)
        ok += bool(good and dense_ok(np, C, path, 0.1))
    return median(ts), ok / n


def case_rrt_toy(ry, np, reps, P):
    C = ry.Config()
    C.addFrame("base").setPosition([0, 0, 0.5])
    C.addFrame("ego", "base").setJoint(ry.JT.transXYPhi, [-1.0, -1.0, -3.0, 1.0, 1.0, 3.0]).setRelativePosition(
        [0.2, 0.0, 0.0]
    ).setShape(ry.ST.ssBox, size=[0.05, 0.3, 0.05, 0.01]).setContact(1)
    C.addFrame("obstacle").setPosition([0.0, 0.0, 0.5]).setShape(ry.ST.ssBox, size=[0.05, 0.3, 0.05, 0.01]).setContact(1)
    return rrt_case(ry, np, reps, C, np.array([-0.2, 0.0, 0.0]), np.array([0.2, 0.0, 0.0]))


def case_rrt_pandas(ry, np, reps, P):
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandasTable.g"))
    return rrt_case(ry, np, reps, C, C.getJointState(), np.array(PANDAS_GOAL))


CASES = [
    ("top grasp (6 orientations)", case_top_grasp, 1 / 2),
    ("box grasp with bias", case_box_grasp, 1 / 2),
    ("cylinder grasp with bias", case_cylinder_grasp, 1 / 2),
    ("pick-and-place waypoints", case_pnp_waypoints, 1 / 2),
    ("pick-and-place sub-motions", case_pnp_motion, 1 / 2),
    ("endless-box pnp, 12 placements", case_endless_pnp, 1 / 2),
    ("point-to-point motion", case_point_to_point, 1 / 2),
    ("straight push waypoints", case_push, 1 / 2),
    ("RRT toy bar (3 dof)", case_rrt_toy, 1 / 3),
    ("RRT two Pandas (14 dof)", case_rrt_pandas, 1 / 3),
]


def repetitions(quick):
    return {"grasp": 1, "pnp": 1, "rrt": 5} if quick else {"grasp": 3, "pnp": 2, "rrt": 20}


def worker(module, quick, out_path):
    import importlib

    import numpy as np

    scratch = tempfile.mkdtemp(prefix="bench_manip_")
    atexit.register(shutil.rmtree, scratch, True)
    os.chdir(scratch)  # robotic writes z.log.global into the working directory
    ry = importlib.import_module(module)
    import manipulation_problems as P

    if module == "robotic":
        P.patch_init_with_waypoints(ry)
    results = {}
    for name, fn, _goal in CASES:
        try:
            t, rate = fn(ry, np, repetitions(quick), P)
            results[name] = {"median_s": t, "success": rate}
        except Exception as e:
            results[name] = {"error": f"{type(e).__name__}: {' '.join(str(e).split())[:200]}"}
        with open(out_path, "w") as f:
            json.dump(results, f)


def pick_python(module):
    for py in [sys.executable] + ([REFERENCE_VENV_PYTHON] if module == "robotic" else []):
        r = subprocess.run([py, "-c", f"import {module}"], capture_output=True, cwd=tempfile.gettempdir())
        if r.returncode == 0:
            return py
    return None


def fmt(t):
    if t is None:
        return "n/a"
    return f"{t * 1e3:.2f} ms" if t < 1 else f"{t:.2f} s"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--json")
    ap.add_argument("--worker", choices=MODULES, help=argparse.SUPPRESS)
    ap.add_argument("--out", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.worker:
        worker(a.worker, a.quick, a.out)
        return
    results = {}
    for m in MODULES:
        py = pick_python(m)
        if py is None:
            results[m] = {}
            continue
        fd, out = tempfile.mkstemp(suffix=".json")
        os.close(fd)
        cmd = [py, os.path.abspath(__file__), "--worker", m, "--out", out] + (["--quick"] if a.quick else [])
        subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with open(out) as f:
            text = f.read()
        os.remove(out)
        results[m] = json.loads(text) if text else {}
    print(f"\n{'case':<32}{'robotic_rs':>12}{'robotic':>12}{'ratio':>8}{'target':>8}{'succ rs':>9}{'succ rai':>9}{'check':>7}")
    for name, _fn, goal in CASES:
        a_, b_ = results["robotic_rs"].get(name, {}), results["robotic"].get(name, {})
        ta, tb = a_.get("median_s"), b_.get("median_s")
        ratio = ta / tb if ta and tb else None
        ra, rb = a_.get("success"), b_.get("success")
        ok = ratio is not None and ratio <= goal and ra is not None and rb is not None and ra >= rb
        print(
            f"{name:<32}{fmt(ta):>12}{fmt(tb):>12}{(f'{ratio:.3g}' if ratio else 'n/a'):>8}{'<=' + format(goal, '.2g'):>8}"
            f"{(f'{ra:.0%}' if ra is not None else ''):>9}{(f'{rb:.0%}' if rb is not None else ''):>9}{('ok' if ok else 'MISS'):>7}"
        )
        for m, r in (("robotic_rs", a_), ("robotic", b_)):
            if "error" in r:
                print(f"    [{m}] {r['error']}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()
