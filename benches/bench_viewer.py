"""Benchmark of the web viewer with a browser connected (needs the viewer extra and
Debian's chromium; without chromium it measures without a browser and says so).

1. `C.view()` on pandaSingle after a joint-state change (only poses change) and with
   nothing changed: medians and 90th percentiles in ms, in this Python process.
2. `komo.view_play` of a 40-slice path (plus its 2 prefix slices) timed for 25 frames per
   second: the achieved frame rate, the spread of the frame intervals, and the Python
   time each frame costs.
3. A reactive BotOp loop (sync, moveTo with overwrite) with the viewer open: its rate
   when sync hands C to the display thread, against a synchronous view() per iteration.

Usage: python benches/bench_viewer.py [N]  (N view() updates, default 300)
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np
import robotic_rs as ry
from robotic_rs import _komo, _viewer

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "python"))
import browser  # noqa: E402


def ms(x) -> str:
    return f"{1e3 * x:.3f} ms"


def main() -> int:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 300
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    C.view()  # starts the server and sends the whole scene once
    server = _viewer._SERVER
    assert server is not None
    chromium = None
    if browser.find_chromium() is not None:
        chromium = browser.Chromium()
        page = chromium.open(server.url)
        page.wait_for("window.__viserMutable && Object.keys(window.__viserMutable.nodeRefFromName).length > 40", timeout=300)
        print(f"browser: {browser.find_chromium()} connected ({server.clients()} client)")
    else:
        print("browser: none found (apt-get install chromium); measuring without one")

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
        time.sleep(0.005)  # let the server's thread send, as between frames of a real loop
    print(f"view() after setJointState: median {ms(np.median(changed))}, p90 {ms(np.percentile(changed, 90))} (target < 2 ms)")
    print(f"view() with nothing changed: median {ms(np.median(unchanged))}")

    komo = ry.KOMO(C, 1, 40, 2, False)
    q0 = C.getJointState()
    path = np.array([q0 + 0.5 * np.sin(np.pi * s / 40) * np.ones_like(q0) for s in range(1, 41)])
    komo.initWithPath(path)
    stamps: list[float] = []
    costs: list[float] = []
    real_show = _komo.PathScene.show

    def timed(self, t):
        t0 = time.perf_counter()
        r = real_show(self, t)
        stamps.append(t0)
        costs.append(time.perf_counter() - t0)
        return r

    _komo.PathScene.show = timed
    S = 42
    duration = float(np.sum(komo.getPathTau()))
    delay = 0.04 * S / duration  # 40 ms a frame
    komo.view()
    stamps.clear()
    costs.clear()
    t0 = time.perf_counter()
    komo.view_play(False, None, delay)
    total = time.perf_counter() - t0
    _komo.PathScene.show = real_show
    intervals = np.diff(stamps)
    print(
        f"view_play of {S} slices at 25 fps: {len(stamps)} frames in {total:.3f} s = {(len(stamps) - 1) / (stamps[-1] - stamps[0]):.2f} fps; "
        f"interval median {ms(np.median(intervals))}, max {ms(intervals.max())}; Python per frame median {ms(np.median(costs))}, max {ms(max(costs))}"
        + ("" if server.clients() else " (no browser: waits skipped)")
    )
    # 3. a reactive BotOp loop (sync + moveTo overwrite) for 2 s of wall time: with the
    # display thread (what sync does) and with a synchronous C.view() per iteration
    C.view()
    rates = {}
    for mode in ("display thread", "view() each iteration"):
        bot = ry.BotOp(C, False)
        q_home = bot.get_qHome()
        n_loop, t_end = 0, time.perf_counter() + 2.0
        shown0 = _viewer._PUMP.shown
        while time.perf_counter() < t_end:
            bot.sync(C, 0.0)
            if mode != "display thread":
                C.view()
            bot.moveTo(q_home + 0.3 * np.sin(0.5 * n_loop / 100.0), 1.0, True)
            n_loop += 1
        rates[mode] = (n_loop / 2.0, (_viewer._PUMP.shown - shown0) / 2.0)
        del bot
    for mode, (rate, shown) in rates.items():
        print(f"BotOp sync loop, {mode}: {rate:.0f} iterations/s, display thread updates {shown:.1f}/s")
    C.view_close()
    if chromium is not None:
        chromium.close()
    _viewer.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
