"""Record how robotic 0.4.2's BotOp times `moveAutoTimed` and what `stepAction` does.

    xvfb-run -a /opt/rai-venv/bin/python tests/reference/generate_botop_steps.py

Writes botop_steps.json next to this script. BotOp runs with the kinematic engine
(`botsim/engine: kinematic`), so the robot is exactly on its reference and only the
reference's timing and end point are measured. Each case starts from a fresh BotOp at
qHome; `duration` is `getTimeToEnd()` right after the call (the control loop runs in real
time, so it is a few milliseconds short of the reference's length), `end` the joint
state once `getTimeToEnd() <= 0`. The paths are analytic (no solver in between), so the
same numbers can be recomputed anywhere.
"""

from __future__ import annotations

import importlib.metadata
import json
import os
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def paths(q0: np.ndarray) -> dict[str, np.ndarray]:
    """Named K × 7 paths starting near q0."""
    d = np.array([0.4, 0.3, -0.2, 0.5, 0.1, -0.3, 0.6])
    out = {}
    for K in (40, 20, 16, 10):
        s = np.arange(1, K + 1) / K
        # smooth rest-to-rest shape in s
        w = s * s * (3 - 2 * s)
        out[f"smooth_K{K}"] = q0[None, :] + w[:, None] * d[None, :]
    s = np.arange(1, 41) / 40
    out["wave_K40"] = q0[None, :] + 0.3 * np.sin(2 * np.pi * s)[:, None] * np.ones(7)[None, :]
    return out


def main() -> None:
    import robotic as ry

    os.chdir(tempfile.mkdtemp())  # RAI's log file lands there
    ry.params_add({"botsim/engine": "kinematic", "botsim/verbose": 0})
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    q0 = C.getJointState()

    def run(call) -> dict:
        C.setJointState(q0)
        bot = ry.BotOp(C, useRealRobot=False)
        bot.sync(C, 0.05)
        call(bot)
        duration = bot.getTimeToEnd()
        while bot.getTimeToEnd() > 0:
            bot.sync(C, 0.05)
        bot.sync(C, 0.1)
        end = bot.get_q().tolist()
        del bot
        time.sleep(0.2)
        return {"duration": duration, "end": end}

    auto = []
    for name, P in paths(q0).items():
        for vel, acc in ((1.0, 1.0), (0.5, 2.0), (2.0, 0.5)):
            try:
                r = run(lambda bot, P=P, vel=vel, acc=acc: bot.moveAutoTimed(P, vel, acc))
            except RuntimeError as e:
                r = {"error": str(e)}
            auto.append({"path": name, "maxVel": vel, "maxAcc": acc, **r})
            print(name, vel, acc, r, file=sys.stderr)

    steps = []
    cases = [
        ([0.1, 0, 0, 0, 0, 0, 0], 0.2, 5.0, 1.0),
        ([0.05, -0.02, 0.03, 0.01, 0, 0.02, -0.04], 0.1, 5.0, 1.0),
        ([0.5, 0, 0, 0, 0, 0, 0], 0.1, 5.0, 1.0),  # clipped by maxAccel·lmbda²
        ([0.1, 0.1, 0, 0, 0, 0, 0], 0.3, 1.0, 1.0),
        ([0.02, 0, 0, 0, 0, 0, 0], 0.2, 5.0, 0.5),
    ]
    for delta, lmbda, max_accel, xi in cases:

        def act(bot, delta=delta, lmbda=lmbda, max_accel=max_accel, xi=xi):
            obs = bot.stepObservation()
            bot.stepAction(np.array(delta), obs, lmbda, max_accel, xi)

        r = run(act)
        steps.append({"delta": delta, "lmbda": lmbda, "maxAccel": max_accel, "xi": xi, **r})
        print(delta, lmbda, r, file=sys.stderr)

    out = {
        "generator": {"script": "tests/reference/generate_botop_steps.py", "robotic": importlib.metadata.version("robotic"), "numpy": np.__version__},
        "description": "BotOp.moveAutoTimed durations and end points; stepAction from rest: duration and end point",
        "protocol": "pandaSingle.g, botsim/engine kinematic, fresh BotOp at qHome per case; paths as in paths() of the script",
        "qHome": q0.tolist(),
        "moveAutoTimed": auto,
        "stepAction": steps,
    }
    with open(os.path.join(HERE, "botop_steps.json"), "w") as f:
        json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
