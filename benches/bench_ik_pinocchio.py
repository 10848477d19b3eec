"""IK without collisions, build + solve, robotic_rs against a damped-least-squares loop in
Pinocchio, in one process on the same machine.

Usage (Pinocchio from PyPI: `pip install pin`, which brings example-robot-data's Panda):

    python benches/bench_ik_pinocchio.py            # 200 targets
    python benches/bench_ik_pinocchio.py --n 50

robotic_rs: the seed tutorial's IK without collisions (KOMO(C, 1, 1, 0, False) on
pandaSingle: jointState sos to the start and to home, positionDiff gripper-target eq),
built and solved with the default solver. Pinocchio: the Panda of example-robot-data, the
classic loop (the hand frame's position Jacobian with one kinematics pass, a damped
least-squares step dq = Jᵀ(JJᵀ + λI)⁻¹e with λ = 1e-6, integrate) from home until the
position error is below 1e-4 (what robotic_rs's solutions reach) or 100 iterations.
Targets for each: the gripper (hand) position at joint vectors drawn uniformly within
±0.5 rad of home (seeded), so every target is reachable. Build the extension in release
mode for meaningful numbers.
"""

from __future__ import annotations

import argparse
import os
import sys
import sysconfig
import time
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # bench_batch_ik

PANDA_URDF = "cmeel.prefix/share/example-robot-data/robots/panda_description/urdf/panda.urdf"


def robotic_rs_ik(n: int) -> tuple[float, float, float]:
    import robotic_rs as ry
    from bench_batch_ik import build, targets

    C, q_home, goals = targets(np, ry, n, seed=0)
    total, ok, errs = 0.0, 0, []
    for g in goals:
        t0 = time.perf_counter()
        komo = build(ry, C, q_home, g, collisions=False)
        ret = ry.NLP_Solver(komo.nlp(), verbose=0).solve()
        total += time.perf_counter() - t0
        ok += bool(ret.feasible)
        C.setJointState(komo.getPath()[0])
        errs.append(np.linalg.norm(C.getFrame("l_gripper").getPosition() - g))
        C.setJointState(q_home)
    return total / n, ok / n, float(np.median(errs))


def pinocchio_ik(n: int) -> tuple[float, float, float] | None:
    try:
        import pinocchio as pin
    except ImportError:
        return None
    urdf = Path(sysconfig.get_paths()["purelib"]) / PANDA_URDF
    if not urdf.exists():
        return None
    model = pin.buildModelFromUrdf(str(urdf))
    data = model.createData()
    hand = model.getFrameId("panda_hand")
    q_home = pin.neutral(model)
    q_home[:7] = [0.0, -0.5, 0.0, -2.0, 0.0, 2.0, -0.5]
    rng = np.random.default_rng(0)
    goals = []
    for _ in range(n):
        q = q_home.copy()
        q[:7] += rng.uniform(-0.5, 0.5, 7)
        pin.framesForwardKinematics(model, data, q)
        goals.append(data.oMf[hand].translation.copy())
    total, ok, errs = 0.0, 0, []
    eye = 1e-6 * np.eye(3)
    for g in goals:
        t0 = time.perf_counter()
        q = q_home.copy()
        err = np.inf
        for _ in range(100):
            # One kinematics pass per iteration: the Jacobian call runs the forward
            # kinematics, the hand's placement is read from it.
            J = pin.computeFrameJacobian(model, data, q, hand, pin.LOCAL_WORLD_ALIGNED)[:3]
            e = g - pin.updateFramePlacement(model, data, hand).translation
            err = float(np.linalg.norm(e))
            if err < 1e-4:
                break
            q = pin.integrate(model, q, J.T @ np.linalg.solve(J @ J.T + eye, e))
        total += time.perf_counter() - t0
        ok += err < 1e-4
        errs.append(err)
    return total / n, ok / n, float(np.median(errs))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=200)
    args = ap.parse_args()
    rows: list[tuple[str, Any]] = [
        ("robotic_rs KOMO IK", robotic_rs_ik(args.n)),
        ("pinocchio DLS loop", pinocchio_ik(args.n)),
    ]
    print(f"IK without collisions to {args.n} random reachable targets, build + solve, per target")
    for name, r in rows:
        if r is None:
            print(f"{name:22s} n/a (pip install pin)")
        else:
            print(
                f"{name:22s} {r[0] * 1e6:8.1f} us   converged {100 * r[1]:5.1f}%   median error {r[2]:.1e} m"
            )
    if rows[1][1] is not None:
        print(f"ratio robotic_rs / pinocchio: {rows[0][1][0] / rows[1][1][0]:.2f}")


if __name__ == "__main__":
    main()
