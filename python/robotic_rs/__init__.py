"""robotic_rs: RAI's `robotic` Python API on a Rust core.

Use it as the reference is used::

    import robotic_rs as ry
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))

The native module `robotic_rs._native` holds `Config`, `Frame` and the optimization
classes; this package adds the enums, the model path, and display calls that never abort
a headless session.
"""

from __future__ import annotations

import os as _os

from . import _native
from ._enums import FS, JT, OT, ST, ArgWord, ControlMode, OptMethod, SimulationEngine, _left, _right
from ._config import Config
from ._native import FrameNotFoundError, ParseError, RyError, SolverError

Frame = _native.Frame
KOMO = _native.KOMO
NLP = _native.NLP
NLP_Factory = _native.NLP_Factory
NLP_Solver = _native.NLP_Solver
SolverReturn = _native.SolverReturn
rnd_seed = _native.rnd_seed
rnd_seed_random = _native.rnd_seed_random

__version__: str = _native.__version__

__all__ = [
    "FS",
    "JT",
    "OT",
    "ST",
    "ArgWord",
    "Config",
    "ControlMode",
    "Frame",
    "FrameNotFoundError",
    "OptMethod",
    "ParseError",
    "RyError",
    "SimulationEngine",
    "SolverError",
    "compiled",
    "raiPath",
    "setRaiPath",
    "version",
]

_PACKAGE_DIR = _os.path.dirname(_os.path.abspath(__file__))
_rai_path = _os.path.join(_PACKAGE_DIR, "rai-robotModels") + _os.sep


def raiPath(rel: str = "") -> str:
    """The model directory (with a trailing separator) joined with `rel` by plain string
    concatenation, as the reference does: `raiPath('panda/panda.g')`, and also the
    tutorial's `raiPath('../rai-robotModels/scenarios/pandaSingle.g')`."""
    return _rai_path + rel


def setRaiPath(path: str) -> None:
    """Redefines the model directory used by `raiPath`."""
    global _rai_path
    _rai_path = _os.path.join(_os.path.abspath(path), "")


def version() -> str:
    """The package version."""
    return __version__


def compiled() -> str:
    """Version and build information of the native module."""
    return f"robotic_rs {__version__} (Rust core, abi3 extension {_native.__file__})"
