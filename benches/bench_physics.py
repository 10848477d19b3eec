"""Side-by-side benchmark of physics stepping: `robotic_rs` (rapier) against `robotic`
0.4.2 (PhysX), in one run.

    python benches/bench_physics.py            # both packages
    python benches/bench_physics.py --quick    # fewer steps
    python benches/bench_physics.py --only robotic_rs
    python benches/bench_physics.py --record   # -> tests/reference/physics_timings.json

Build the extension with `maturin develop --release` first. The scene
(`build_clutter` in tests/reference/generate_physics.py, shared with the determinism
test): pandaSingle with 10 loose objects (boxes, balls, cylinders) dropped onto the
table around the gripper; the arm swings through them on a spline while
`Simulation.step([], 0.001, ControlMode.spline)` is called. Each package runs in its
own worker process (`robotic` from this Python if it has it, else from
$RY_REFERENCE_PYTHON or the reference venv), pinned to one CPU (`--core`; both engines
run their solver on the calling thread, robotic's PhysX dispatcher has one worker);
times are the median of several blocks of steps, as wall time and as the process's CPU
time (all its threads; on a machine shared with other work the CPU time is what a step
costs on a core of its own). "x real time" is simulated time per wall (or CPU) time.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests", "reference"))
import generate_physics as scenes  # noqa: E402

MODULES = ["robotic_rs", "robotic"]
REFERENCE_VENV_PYTHON = os.environ.get("RY_REFERENCE_PYTHON", "/opt/rai-venv/bin/python")
RECORD = os.path.join(HERE, "..", "tests", "reference", "physics_timings.json")


def worker(module: str, steps: int, reps: int, core: int | None) -> dict:
    if core is not None:
        # one core for the process, so neither engine's solver can use a second
        os.sched_setaffinity(0, {core})
    ry = __import__(module)
    if module == "robotic":
        ry.params_add({"physx/verbose": 0})
    C = scenes.build_clutter(ry)
    t0 = time.perf_counter()
    S = ry.Simulation(C, ry.SimulationEngine.physx, 0)
    build = time.perf_counter() - t0
    scenes.start_clutter(ry, C, S)
    for _ in range(100):
        S.step([], scenes.TAU, ry.ControlMode.spline)
    blocks, cpu = [], []
    for _ in range(reps):
        t0, c0 = time.perf_counter(), time.process_time()
        for _ in range(steps):
            S.step([], scenes.TAU, ry.ControlMode.spline)
        blocks.append((time.perf_counter() - t0) / steps)
        cpu.append((time.process_time() - c0) / steps)
    blocks.sort()
    cpu.sort()
    per_step = blocks[len(blocks) // 2]
    on_table = sum(1 for f in S.getFreeFrames() if f.getPosition()[2] > scenes.TABLE_TOP)
    return {"build_s": build, "step_s": per_step, "step_min_s": blocks[0], "step_cpu_s": cpu[len(cpu) // 2], "free": len(S.getFreeFrames()), "on_table": on_table}


def run(module: str, steps: int, reps: int, core: int | None) -> dict | None:
    candidates = [sys.executable] + ([REFERENCE_VENV_PYTHON] if module == "robotic" else [])
    for py in candidates:
        if not os.path.exists(py):
            continue
        ok = subprocess.run([py, "-c", f"import {module}"], capture_output=True)
        if ok.returncode != 0:
            continue
        cmd = [py, os.path.abspath(__file__), "--worker", module, "--steps", str(steps), "--reps", str(reps)] + ([] if core is None else ["--core", str(core)])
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
    ap.add_argument("--core", type=int, default=0, help="the one CPU both workers run on (-1: any)")
    ap.add_argument("--record", action="store_true", help=f"write the results to {os.path.relpath(RECORD)}")
    args = ap.parse_args()
    core = None if args.core < 0 else args.core
    if args.worker:
        print("RESULT " + json.dumps(worker(args.worker, args.steps, args.reps, core)))
        return
    steps, reps = (200, 3) if args.quick else (args.steps, args.reps)
    results = {m: run(m, steps, reps, core) for m in MODULES if args.only in (None, m)}
    print(f"pandaSingle + 10 loose objects, 1 ms steps ({steps} steps x {reps}, median)")
    print(f"{'module':<12} {'build':>9} {'per step':>10} {'x real time':>12} {'CPU per step':>13} {'x real time':>12}")
    for m, r in results.items():
        if r is None:
            print(f"{m:<12} {'n/a':>9}")
            continue
        wall, cpu = r["step_s"], r["step_cpu_s"]
        print(f"{m:<12} {r['build_s'] * 1e3:>7.1f}ms {wall * 1e6:>8.1f}µs {1e-3 / wall:>11.1f}x {cpu * 1e6:>11.1f}µs {1e-3 / cpu:>11.1f}x")
    a, b = results.get("robotic_rs"), results.get("robotic")
    if a and b:
        print(f"ratio per step robotic_rs / robotic: wall {a['step_s'] / b['step_s']:.2f}, CPU {a['step_cpu_s'] / b['step_cpu_s']:.2f}")
    if args.record:
        out = {
            "script": "benches/bench_physics.py --record",
            "scene": "tests/reference/generate_physics.py build_clutter + start_clutter, Simulation.step([], 0.001, spline)",
            "machine": f"{platform.machine()}, {os.cpu_count()} cpus (shared), pinned to cpu {core}",
            "steps": steps,
            "reps": reps,
            "results": results,
        }
        with open(RECORD, "w") as fh:
            json.dump(out, fh, indent=1)
        print("wrote", os.path.relpath(RECORD))


if __name__ == "__main__":
    main()
