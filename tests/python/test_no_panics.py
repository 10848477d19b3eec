"""No call of the module panics: every public method of every class, called with hostile
arguments (None, NaN, infinities, empty and huge sequences, negative and huge integers,
unknown names, wrong types), raises an ordinary exception (a subclass of Exception) or
returns. A Rust panic would arrive as PanicException, a BaseException that
`except Exception` does not catch.

Bounded: each class's methods once per argument tuple, on fresh objects (a call may
change its object), a few seconds in all.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
import robotic_rs as ry

NAN = float("nan")
INF = float("inf")

HOSTILE: list[tuple[Any, ...]] = [
    (),
    (None,),
    (NAN,),
    (INF,),
    (-1,),
    (10**12,),
    (1e300,),
    ("no_such_frame",),
    ("",),
    ([],),
    ([NAN, NAN, NAN],),
    (np.full(7, NAN),),
    (np.zeros((0, 3)),),
    (np.ones((3, 3, 3)),),
    ([[1, 2], [3]],),
    (object(),),
    ("world", NAN),
    ([0.0, 1.0], -1),
    (None, None, None),
    (NAN, NAN, NAN, NAN),
    (1e9, 1, 2, False),
]

# Calls that open windows, wait for time to pass or print at length, and what only ends a
# process; their argument checking is covered by the other tests.
SKIP = {"view", "view_play", "view_slice", "view_close", "watchFile", "viewer", "sleep", "wait", "home", "stop"}


def panda() -> ry.Config:
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    return C


def komo() -> ry.KOMO:
    k = ry.KOMO(panda(), 1, 4, 2, False)
    k.addObjective([1], ry.FS.position, ["l_gripper"], ry.OT.eq, [1.0], [0.3, 0.2, 0.5])
    return k


def factory() -> ry.NLP_Factory:
    f = ry.NLP_Factory()
    f.setDimension(2)
    f.setBounds([-1.0, -1.0], [1.0, 1.0])
    f.setTypes([ry.OT.sos, ry.OT.sos])
    f.setEvalCallback(lambda x: (np.array(x, dtype=float), np.eye(2)))
    return f


def bspline() -> ry.BSpline:
    b = ry.BSpline()
    b.set(2, np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]]), np.array([0.0, 0.5, 1.0]))
    return b


MAKERS: dict[str, Callable[[], Any]] = {
    "Config": panda,
    "Frame": lambda: panda().getFrame("l_gripper"),
    "KOMO": komo,
    "NLP": lambda: komo().nlp(),
    "NLP_Solver": lambda: ry.NLP_Solver(komo().nlp(), verbose=0),
    "NLP_Factory": factory,
    "CameraView": lambda: ry.CameraView(panda()),
    "BSpline": bspline,
}


def methods(obj: Any) -> list[str]:
    return [n for n in dir(obj) if not n.startswith("_") and n not in SKIP and callable(getattr(obj, n, None))]


@pytest.fixture(autouse=True)
def in_scratch_dir(tmp_path: Any, monkeypatch: pytest.MonkeyPatch) -> None:
    """Calls such as writeFile("no_such_frame") write where the process runs."""
    monkeypatch.chdir(tmp_path)


@pytest.mark.parametrize("cls", sorted(MAKERS))
def test_no_method_panics_on_hostile_arguments(cls: str) -> None:
    panics: list[str] = []
    slow: list[str] = []
    started = time.monotonic()
    for name in methods(MAKERS[cls]()):
        for args in HOSTILE:
            obj = MAKERS[cls]()
            t0 = time.monotonic()
            try:
                getattr(obj, name)(*args)
            except Exception:  # noqa: BLE001, S110 - any ordinary exception is fine
                pass
            except BaseException as e:  # noqa: BLE001
                panics.append(f"{cls}.{name}{args!r}: {type(e).__name__}: {e}")
            if time.monotonic() - t0 > 5:
                slow.append(f"{cls}.{name}{args!r}")
    assert not panics, "\n".join(panics)
    assert not slow, "hangs or near-hangs:\n" + "\n".join(slow)
    assert time.monotonic() - started < 300


def test_module_functions_do_not_panic() -> None:
    panics = []
    # Not rnd_seed: it would reseed the generator the other tests rely on.
    for name in ("solveKOMOsParallel", "depthImage2PointCloud", "raiPath"):
        fn = getattr(ry, name)
        for args in HOSTILE:
            try:
                fn(*args)
            except Exception:  # noqa: BLE001, S110
                pass
            except BaseException as e:  # noqa: BLE001
                panics.append(f"{name}{args!r}: {type(e).__name__}: {e}")
    assert not panics, "\n".join(panics)
