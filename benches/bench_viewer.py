"""Benchmark of `C.view()` updates (needs the viewer extra: `pip install robotic-rs[viewer]`).

Times, on pandaSingle, the update after a joint-state change (only poses change) and a call
with nothing changed; prints medians in ms. Usage: python benches/bench_viewer.py [N]
"""

import sys
import time

import numpy as np

import robotic_rs as ry


def main() -> int:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 200
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    C.view()  # starts the server and sends the whole scene once
    lo, hi = C.getJointLimits()
    rng = np.random.default_rng(0)
    qs = rng.uniform(lo, hi, size=(n, len(lo)))
    changed, unchanged = [], []
    for q in qs:
        C.setJointState(q)
        t0 = time.perf_counter()
        C.view()
        changed.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        C.view()
        unchanged.append(time.perf_counter() - t0)
    print(f"view() after setJointState: median {1e3 * np.median(changed):.3f} ms (target < 2 ms)")
    print(f"view() with nothing changed: median {1e3 * np.median(unchanged):.3f} ms")
    C.view_close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
