"""Batch IK throughput: many tutorial IK problems to random reachable targets, built and
solved with `solveKOMOsParallel` on 1 and 2 threads (robotic_rs), against robotic 0.4.2
building and solving the same problems one after the other (it has no parallel solve).

Usage:

    python benches/bench_batch_ik.py               # 2000 targets
    python benches/bench_batch_ik.py --n 500       # fewer
    python benches/bench_batch_ik.py --json out.json

Targets: joint vectors drawn uniformly within +-0.5 rad of pandaSingle's home (seeded),
the gripper position there is the target, so every target is reachable. The problem is
the seed tutorial's IK (KOMO(C, 1, 1, 0, True): accumulatedCollisions eq, jointState sos
to the start and to home, positionDiff gripper-target eq). Throughput counts build and
solve, wall clock: IK/s = targets / (build time + solve time). Each package runs in its
own subprocess (robotic from the reference interpreter, benches/bench_python.py's rule).
Build the extension in release mode for meaningful numbers.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from typing import Any

HERE = os.path.dirname(os.path.abspath(__file__))


def targets(np: Any, ry: Any, n: int, seed: int) -> tuple[Any, Any, list[Any]]:
    """pandaSingle with a target frame, its home and n reachable target positions."""
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    C.addFrame("target").setPosition([0.3, 0.3, 1.0])
    q_home = C.getJointState()
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        C.setJointState(q_home + rng.uniform(-0.5, 0.5, q_home.size))
        out.append(np.array(C.getFrame("l_gripper").getPosition()))
    C.setJointState(q_home)
    return C, q_home, out


def build(ry: Any, C: Any, q_home: Any, target: Any, collisions: bool = True) -> Any:
    """The seed tutorial's IK to `target` (without the collision objective if not
    `collisions`)."""
    C.getFrame("target").setPosition(target)
    komo = ry.KOMO(C, 1, 1, 0, collisions)
    if collisions:
        komo.addObjective([], ry.FS.accumulatedCollisions, [], ry.OT.eq)
    komo.addObjective([], ry.FS.jointState, [], ry.OT.sos, [1e-1], q_home)
    komo.addObjective([], ry.FS.jointState, [], ry.OT.sos, [1e-1], q_home)
    komo.addObjective([], ry.FS.positionDiff, ["l_gripper", "target"], ry.OT.eq, [1e1])
    return komo


def worker(module: str, n: int) -> dict[str, Any]:
    import importlib

    import numpy as np

    os.chdir(tempfile.mkdtemp(prefix="bench_batch_ik_"))  # robotic writes z.log.global
    ry = importlib.import_module(module)
    C, q_home, goals = targets(np, ry, n, seed=0)
    out: dict[str, Any] = {}
    if module == "robotic_rs":
        for threads in (1, 2):
            t0 = time.perf_counter()
            komos = [build(ry, C, q_home, g) for g in goals]
            t1 = time.perf_counter()
            rets = ry.solveKOMOsParallel(komos, threads)
            t2 = time.perf_counter()
            out[f"parallel_{threads}"] = {
                "build_s": t1 - t0,
                "solve_s": t2 - t1,
                "ik_per_s": n / (t2 - t0),
                "feasible": sum(bool(r.feasible) for r in rets) / n,
            }
    t0 = time.perf_counter()
    feasible = 0
    for g in goals:
        komo = build(ry, C, q_home, g)
        ret = ry.NLP_Solver(komo.nlp(), verbose=0).solve()
        feasible += bool(ret.feasible)
    out["serial"] = {"ik_per_s": n / (time.perf_counter() - t0), "feasible": feasible / n}
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=2000)
    ap.add_argument("--json", help="write the numbers to this file")
    ap.add_argument(
        "--python-robotic", default=os.environ.get("RY_REFERENCE_PYTHON", "/opt/rai-venv/bin/python")
    )
    ap.add_argument("--worker", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        print(json.dumps(worker(args.worker, args.n)))
        return
    results: dict[str, Any] = {}
    for module, python in (("robotic_rs", sys.executable), ("robotic", args.python_robotic)):
        try:
            p = subprocess.run(
                [python, os.path.abspath(__file__), "--worker", module, "--n", str(args.n)],
                capture_output=True,
                text=True,
                check=True,
            )
            results[module] = json.loads(p.stdout.strip().splitlines()[-1])
        except (OSError, subprocess.CalledProcessError, ValueError, IndexError) as e:
            results[module] = {"error": f"{type(e).__name__}: {e}"}
    print(f"{args.n} tutorial IK problems to random reachable targets (build + solve)")
    print(f"{'package / mode':34s} {'IK/s':>9s} {'feasible':>9s}")
    for module, res in results.items():
        if "error" in res:
            print(f"{module:34s} n/a ({res['error'][:80]})")
            continue
        for mode, r in res.items():
            print(f"{module + ' ' + mode:34s} {r['ik_per_s']:9.0f} {100 * r['feasible']:8.0f}%")
    rs, rai = results.get("robotic_rs", {}), results.get("robotic", {})
    if "parallel_2" in rs and "serial" in rai:
        print(
            f"ratio robotic_rs 2 threads / robotic serial: {rs['parallel_2']['ik_per_s'] / rai['serial']['ik_per_s']:.1f}x"
        )
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()
