"""`Config.animate`, `Config.animateSpline` and `Config.watchFile`: motion and editing
shown in the web viewer.

As in robotic 0.4.2:

- `animate()` swings every degree of freedom, the last first, through its joint range
  (half a cosine period each way from the current value, 50 steps of 10 ms), showing
  "DOF = i : name [lo, hi]", then restores the joint state.
- `animateSpline(T)` follows a random degree-2 B-spline through T random joint states
  within the limits, from and back to the current state, over T + 1 seconds in steps of
  20 ms; it ends where it started.
- `watchFile(file)` loads the file into the configuration and shows it; in an
  interactive session it then watches the file and re-loads it whenever it changes. A
  file that fails to load (a parse error names file:line:column) is reported in the
  viewer and on stderr, and the last configuration that loaded stays shown. It returns
  when 'Stop watching' is pressed in the viewer or on Ctrl-C (in Jupyter: interrupt the
  kernel); without an interactive session it returns after the first load. A file
  that does not exist, or fails to load when no one can fix it (not interactive),
  raises.

Waits are skipped when no browser watches (a script or test runs through at once).
"""

from __future__ import annotations

import os
import sys
import threading
import time
from typing import Any

import numpy as np

from . import _viewer


def _watched() -> bool:
    server = _viewer._SERVER
    return server is not None and server.clients() > 0


def _limits(C: Any, x0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Joint limits, with unlimited or empty ranges replaced by x0 ± 1."""
    lim = np.asarray(C.getJointLimits(), dtype=float).reshape(2, -1) if x0.size else np.zeros((2, 0))
    lo, hi = lim[0].copy(), lim[1].copy()
    bad = ~(np.isfinite(lo) & np.isfinite(hi) & (hi > lo))
    lo[bad], hi[bad] = x0[bad] - 1.0, x0[bad] + 1.0
    return lo, hi


def _dof_names(C: Any, n: int) -> list[str]:
    names = list(C.getJointNames())
    return names if len(names) == n else [f"dof {i}" for i in range(n)]


def animate(C: Any) -> int:
    """See the module doc. Returns 0."""
    x0 = np.asarray(C.getJointState(), dtype=float)
    lo, hi = _limits(C, x0)
    names = _dof_names(C, x0.size)
    steps = 50
    for i in reversed(range(x0.size)):
        delta = hi[i] - lo[i]
        center = lo[i] + 0.5 * delta
        offset = float(np.arccos(np.clip(2.0 * (x0[i] - center) / delta, -1.0, 1.0)))
        x = x0.copy()
        for t in range(steps):
            x[i] = center + 0.5 * delta * np.cos(2.0 * np.pi * t / steps + offset)
            C.setJointState(x)
            _viewer.view(C, False, f"DOF = {i} : {names[i]} [{lo[i]:g}, {hi[i]:g}]")
            if _watched():
                time.sleep(0.01)
    C.setJointState(x0)
    _viewer.view(C, False, None)
    return 0


def animate_spline(C: Any, T: int = 3) -> None:
    """See the module doc."""
    from ._native import BSpline

    T = max(int(T), 1)
    x0 = np.asarray(C.getJointState(), dtype=float)
    if x0.size == 0:
        return
    lo, hi = _limits(C, x0)
    X = np.random.default_rng().uniform(lo, hi, size=(T + 2, x0.size))
    X[0] = x0
    X[-1] = x0
    spline = BSpline().set(2, X, np.linspace(0.0, T + 1.0, T + 2))
    tau = 0.02
    start = time.monotonic()
    for k in range(int(round((T + 1) / tau)) + 1):
        C.setJointState(np.asarray(spline.eval(min(k * tau, T + 1.0))).ravel())
        _viewer.view(C, False, None)
        if _watched():
            wait = start + (k + 1) * tau - time.monotonic()
            if wait > 0:
                time.sleep(wait)
    C.setJointState(x0)
    _viewer.view(C, False, None)


# ---------------------------------------------------------------------------- watchFile


def _stamp(path: str) -> tuple | None:
    try:
        s = os.stat(path)
    except OSError:
        return None
    return (s.st_ino, s.st_mtime_ns, s.st_size)


def _load_into(C: Any, filename: str) -> Exception | None:
    """Replaces C's frames by the file's; returns None, or the error (C unchanged)."""
    from ._config import Config

    fresh = Config()
    try:
        fresh.addFile(filename)
    except Exception as e:
        return e
    C.clear()
    C.addConfigurationCopy(fresh)
    return None


def _text(e: Exception) -> str:
    return f"{type(e).__name__}: {e}"


def _report(C: Any, filename: str) -> None:
    print(f"-- watchFile: loaded '{filename}'\n   {C.report()}\n   q: {np.asarray(C.getJointState())}\n   joints: {list(C.getJointNames())}", flush=True)


WATCHING = "waiting for the file to change ('Stop watching' or Ctrl-C to end)"


def watch_file(C: Any, filename: str, interactive: bool | None = None, stop: threading.Event | None = None, poll: float = 0.2) -> None:
    """See the module doc. `interactive` (default: whether the session is) and `stop`
    (ends the watching when set) are for tests and tools."""
    filename = os.fspath(filename)
    stamp = _stamp(filename)  # before loading: a change during the load is seen
    error = _load_into(C, filename)
    if error is None:
        _report(C, filename)
        _viewer.view(C, False, f"{os.path.basename(filename)}: {WATCHING}")
    interactive = _viewer._interactive() if interactive is None else interactive
    if error is not None:
        # nothing to watch, or no one to fix the file: the caller gets the error
        if stamp is None or not interactive:
            raise error
        print(f"-- watchFile: loading '{filename}' failed: {_text(error)}", file=sys.stderr, flush=True)
        _viewer.view(C, False, _failed(filename, _text(error)))
    if not interactive:
        return
    stop = stop or threading.Event()
    server = _viewer._SERVER
    button = None
    if server is not None:
        button = server.server.gui.add_button("Stop watching")
        button.on_click(lambda _event: stop.set())
    try:
        while not stop.wait(poll):
            now = _stamp(filename)
            if now is None or now == stamp:
                continue
            # an editor may be writing it still (truncate, then write): load it once it
            # has not changed for one polling period
            while not stop.wait(poll) and _stamp(filename) != now:
                now = _stamp(filename)
            stamp = now
            error = _load_into(C, filename)
            if error is None:
                _report(C, filename)
                _viewer.view(C, False, f"{os.path.basename(filename)} re-loaded: {WATCHING}")
            else:
                print(f"-- watchFile: re-loading '{filename}' failed, showing the last configuration that loaded: {_text(error)}", file=sys.stderr, flush=True)
                _viewer.view(C, False, _failed(filename, _text(error)))
    except KeyboardInterrupt:
        pass
    finally:
        _viewer._remove_handle(button)


def _failed(filename: str, error: str) -> str:
    return f"**{os.path.basename(filename)} failed to load** (the last configuration that loaded stays shown):\n\n```\n{error}\n```\n\n{WATCHING}"
