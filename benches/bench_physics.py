"""Side-by-side benchmark of physics stepping: `robotic_rs` (rapier) against `robotic`
0.4.2 (PhysX), in one run.

    python benches/bench_physics.py            # both packages
    python benches/bench_physics.py --quick    # fewer steps
    python benches/bench_physics.py --only robotic_rs

The scene: pandaSingle with 10 loose objects (boxes, balls, cylinders) dropped onto the
table around the gripper; the arm swings through them on a spline while
`Simulation.step([], 0.001, ControlMode.spline)` is called. Each package runs in its
own worker process (the reference lives in /opt/rai-venv); times are the median of
several repetitions of a block of steps, on one core (both engines run their solver on
the calling thread: robotic's PhysX dispatcher has one worker). "x real time" is
simulated time per wall time.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

MODULES = ["robotic_rs", "robotic"]
REFERENCE_VENV_PYTHON = "/opt/rai-venv/bin/python"


def scene(ry):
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


def worker(module: str, steps: int, reps: int) -> dict:
    import numpy as np

    ry = __import__(module)
    if module == "robotic":
        ry.params_add({"physx/verbose": 0})
    C = scene(ry)
    t0 = time.perf_counter()
    S = ry.Simulation(C, ry.SimulationEngine.physx, 0)
    build = time.perf_counter() - t0
    q0 = np.asarray(C.getJointState())
    sweep = q0.copy()
    sweep[0] += 1.0
    sweep[1] += 0.5
    sweep[3] += 0.6
    S.setSplineRef(np.stack([sweep, q0, sweep, q0]), [1.0, 2.0, 3.0, 4.0])
    for _ in range(100):
        S.step([], 0.001, ry.ControlMode.spline)
    blocks = []
    for _ in range(reps):
        t0 = time.perf_counter()
        for _ in range(steps):
            S.step([], 0.001, ry.ControlMode.spline)
        blocks.append((time.perf_counter() - t0) / steps)
    blocks.sort()
    per_step = blocks[len(blocks) // 2]
    return {"build_s": build, "step_s": per_step, "free": len(S.getFreeFrames())}


def run(module: str, steps: int, reps: int) -> dict | None:
    candidates = [sys.executable] + ([REFERENCE_VENV_PYTHON] if module == "robotic" else [])
    for py in candidates:
        if not os.path.exists(py):
            continue
        ok = subprocess.run([py, "-c", f"import {module}"], capture_output=True)
        if ok.returncode != 0:
            continue
        cmd = [py, os.path.abspath(__file__), "--worker", module, "--steps", str(steps), "--reps", str(reps)]
        env = dict(os.environ, OMP_NUM_THREADS="1")
        out = subprocess.run(cmd, capture_output=True, text=True, env=env)
        for line in out.stdout.splitlines():
            if line.startswith("RESULT "):
                return json.loads(line[len("RESULT ") :])
        print(f"{module}: failed\n{out.stderr[-2000:]}", file=sys.stderr)
        return None
    print(f"{module}: not importable", file=sys.stderr)
    return None


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--worker")
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--only", choices=MODULES)
    args = ap.parse_args()
    if args.worker:
        print("RESULT " + json.dumps(worker(args.worker, args.steps, args.reps)))
        return
    steps, reps = (200, 3) if args.quick else (args.steps, args.reps)
    results = {m: run(m, steps, reps) for m in MODULES if args.only in (None, m)}
    print(f"pandaSingle + 10 loose objects, 1 ms steps ({steps} steps x {reps}, median)")
    print(f"{'module':<12} {'build':>9} {'per step':>10} {'x real time':>12}")
    for m, r in results.items():
        if r is None:
            print(f"{m:<12} {'n/a':>9}")
            continue
        print(f"{m:<12} {r['build_s'] * 1e3:>7.1f}ms {r['step_s'] * 1e6:>8.1f}µs {1e-3 / r['step_s']:>11.1f}x")
    a, b = results.get("robotic_rs"), results.get("robotic")
    if a and b:
        print(f"ratio per step robotic_rs / robotic: {a['step_s'] / b['step_s']:.2f}")


if __name__ == "__main__":
    main()
