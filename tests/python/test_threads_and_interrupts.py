"""Concurrent use and Ctrl-C.

A Config being rendered by another thread keeps working for every other call (the render
borrows it only while it collects poses and meshes). A KOMO being solved with the GIL
released raises a RyError naming that solve on every other call (komo.nlp(), a second
solver, getPath). No call ever raises PanicException. Ctrl-C comes out as
KeyboardInterrupt: from a Python problem's evaluate as it was raised, and from a native
solve within about 40 ms plus one solver iteration.
"""

from __future__ import annotations

import os
import signal
import threading
import time
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
import robotic_rs as ry


def panda() -> ry.Config:
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    return C


def not_a_panic(e: BaseException) -> None:
    assert type(e).__name__ != "PanicException", f"{type(e).__name__}: {e}"


def hammer(calls: list[tuple[str, Callable[[], Any]]], seconds: float) -> dict[str, BaseException]:
    """Runs each call repeatedly for `seconds`; returns the first exception of each."""
    errors: dict[str, BaseException] = {}
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        for name, call in calls:
            try:
                call()
            except BaseException as e:  # noqa: BLE001 - PanicException is a BaseException
                errors.setdefault(name, e)
    return errors


def test_config_keeps_working_while_another_thread_renders(tmp_path) -> None:
    C = panda()
    cam = ry.CameraView(C)
    done = threading.Event()
    renders = [0]
    failures: list[BaseException] = []

    def render() -> None:
        try:
            while not done.is_set():
                cam.computeImageAndDepth(C)
                renders[0] += 1
        except BaseException as e:  # noqa: BLE001
            failures.append(e)

    extra = tmp_path / "extra.g"
    extra.write_text("extra_box: { shape: box, size: [.1 .1 .1], X: [0 0 1] }\n")
    counter = iter(range(10**6))
    thread = threading.Thread(target=render)
    thread.start()
    try:
        errors = hammer(
            [
                ("getFrame", lambda: C.getFrame("table")),
                ("addFrame", lambda: C.addFrame(f"x{next(counter)}", "table")),
                ("addFile", lambda: C.addFile(str(extra), f"p{next(counter)}_")),
                ("getJointState", C.getJointState),
                ("setJointState", lambda: C.setJointState(C.getJointState())),
                ("frame pose", lambda: C.getFrame("l_gripper").getPosition()),
            ],
            2.0,
        )
    finally:
        done.set()
        thread.join()
    assert not failures, failures
    assert not errors, {k: f"{type(v).__name__}: {v}" for k, v in errors.items()}
    assert renders[0] > 0


def slow_komo(C: ry.Config, phases: int = 20) -> ry.KOMO:
    komo = ry.KOMO(C, phases, 20, 2, True)
    komo.addControlObjective([], 2, 1.0)
    komo.addObjective([], ry.FS.accumulatedCollisions, [], ry.OT.eq)
    komo.addObjective([phases], ry.FS.positionDiff, ["l_gripper", "table"], ry.OT.eq, [1e1], [0.3, 0.2, 0.4])
    return komo


def endless(s: ry.NLP_Solver) -> ry.NLP_Solver:
    """Options under which the solver keeps iterating until it is stopped."""
    return s.setOptions(
        verbose=0, stopTolerance=0.0, stopFTolerance=-1.0, stopGTolerance=-1.0, stopEvals=10**6,
        stopInners=10**6, stopTinySteps=10**6, stopLineSteps=10**6,
    )


def test_a_komo_being_solved_says_so_to_every_other_call() -> None:
    """The solve runs here; another thread tries the KOMO meanwhile, then stops the solve
    with Ctrl-C (only the main thread receives signals)."""
    komo = slow_komo(panda())
    solver = endless(ry.NLP_Solver(komo.nlp()))
    seen: dict[str, BaseException | None] = {}

    def meanwhile() -> None:
        time.sleep(0.5)
        calls = {
            "nlp": komo.nlp,
            "getPath": komo.getPath,
            "second solver": lambda: ry.NLP_Solver(komo.nlp()).solve(),
            "solveKOMOsParallel": lambda: ry.solveKOMOsParallel([komo]),
        }
        for name, call in calls.items():
            try:
                call()
                seen[name] = None
            except BaseException as e:  # noqa: BLE001 - PanicException is a BaseException
                seen[name] = e
        os.kill(os.getpid(), signal.SIGINT)

    thread = threading.Thread(target=meanwhile)
    thread.start()
    with pytest.raises(KeyboardInterrupt):
        solver.solve()
    thread.join()
    busy = "this KOMO is being solved by another thread (NLP_Solver.solve)"
    for name, e in seen.items():
        assert isinstance(e, ry.RyError) and busy in str(e), f"{name}: {type(e).__name__}: {e}"
    assert len(seen) == 4
    # Back and usable.
    assert komo.getPath().shape == (20 * 20, C_DOFS)


C_DOFS = 7


@pytest.fixture(autouse=True)
def no_pending_interrupt() -> Any:
    """A SIGINT sent by a test must not leak into the next one."""
    yield
    try:
        time.sleep(0.01)
    except KeyboardInterrupt:
        pass


class InterruptedProblem:
    dimension = 2
    types = [ry.OT.sos, ry.OT.sos]
    bounds = np.array([[-1.0, -1.0], [1.0, 1.0]])

    def evaluate(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        raise KeyboardInterrupt


class FailingProblem(InterruptedProblem):
    def evaluate(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        raise ZeroDivisionError("my problem's own error")


def test_keyboard_interrupt_in_a_python_evaluate_comes_out_as_keyboard_interrupt() -> None:
    s = ry.NLP_Solver()
    s.setPyProblem(InterruptedProblem())
    s.setOptions(verbose=0)
    with pytest.raises(KeyboardInterrupt):
        s.solve()
    s.setPyProblem(FailingProblem())
    with pytest.raises(ZeroDivisionError, match="my problem's own error"):
        s.solve()


def interrupt_after(seconds: float) -> threading.Timer:
    timer = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    return timer


def test_ctrl_c_stops_a_native_komo_solve_promptly() -> None:
    komo = slow_komo(panda())
    solver = endless(ry.NLP_Solver(komo.nlp()))
    started = time.monotonic()
    timer = interrupt_after(0.5)
    with pytest.raises(KeyboardInterrupt):
        solver.solve()
    stopped = time.monotonic() - started
    timer.cancel()
    # 0.5 s until the signal, then at most one check interval plus one iteration (a debug
    # build of this problem takes well under a second per iteration).
    assert 0.5 <= stopped < 3.0, stopped
    # The KOMO is back and usable.
    assert komo.getPath().shape == (400, C_DOFS)
    assert np.isfinite(komo.getPath()).all()


def test_ctrl_c_stops_solve_komos_parallel_promptly() -> None:
    C = panda()
    # solveKOMOsParallel takes no options: problems large enough to outlast the signal.
    komos = [slow_komo(C, 40) for _ in range(2)]
    started = time.monotonic()
    timer = interrupt_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        ry.solveKOMOsParallel(komos, threads=2, stopTolerance=0.0)
    stopped = time.monotonic() - started
    timer.cancel()
    assert stopped < 3.0, stopped
    for k in komos:
        assert k.getPath().shape == (800, C_DOFS)

