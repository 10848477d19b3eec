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

from . import _native, _viewer, test
from ._botop import BotOp, BSpline, Simulation, SimulationState, StepObservation
from ._config import Config
from ._enums import FS, JT, OT, ST, SY, ArgWord, ControlMode, OptMethod, SimulationEngine, _left, _right
from ._native import FrameNotFoundError, ParseError, RyError, SolverError

Frame = _native.Frame
from ._komo import KOMO  # noqa: E402

CameraView = _native.CameraView
NLP = _native.NLP
NLP_Factory = _native.NLP_Factory
NLP_Solver = _native.NLP_Solver
Quaternion = _native.Quaternion
SolverReturn = _native.SolverReturn
from . import _nlp_problems  # noqa: E402
from ._camera import CameraViewSensor, ConfigurationViewer  # noqa: E402
from ._image_viewer import ImageViewer  # noqa: E402
from ._not_implemented import (  # noqa: E402
    DataGen,
    KOMO_Objective,
    LGP_TAMP_Abstraction,
    LGP_Tool,
    NLP_Sampler,
    OptBench_Skeleton_Handover,
    OptBench_Skeleton_Pick,
    OptBench_Skeleton_StackAndBalance,
    OptBenchmark_InvKin_Endeff,
    default_LGP_TAMP_Abstraction,
    getArucoImage,
)
from ._options import NLP_SolverOptions  # noqa: E402
from ._skeleton import Skeleton  # noqa: E402
from .manipulation import KOMO_ManipulationHelper  # noqa: E402

RRT_PathFinder = _native.RRT_PathFinder

rnd_seed = _native.rnd_seed
solveKOMOsParallel = _native.solveKOMOsParallel
rnd_seed_random = _native.rnd_seed_random

__version__: str = _native.__version__

__all__ = [
    "FS",
    "JT",
    "OT",
    "ST",
    "SY",
    "ArgWord",
    "CameraView",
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
# robotic's module attribute: the model directory without the trailing separator.
rai_path: str = _rai_path.rstrip(_os.sep)
_native._set_rai_path(rai_path)


def raiPath(rel: str = "") -> str:
    """The model directory (with a trailing separator) joined with `rel` by plain string
    concatenation, as the reference does: `raiPath('panda/panda.g')`, and also the
    tutorial's `raiPath('../rai-robotModels/scenarios/pandaSingle.g')`."""
    return _rai_path + rel


def setRaiPath(path: str) -> None:
    """Redefines the model directory used by `raiPath`. As in robotic, `$RAI_PATH` in
    file names and `.g` file tokens, and the `rai_path` attribute, keep naming the
    package's model directory."""
    global _rai_path
    _rai_path = _os.path.join(_os.path.abspath(path), "")


from ._params import params_add, params_clear, params_file, params_get, params_print, set_params  # noqa: E402

get_params = params_get
clear_params = params_clear


def depthImage2PointCloud(depth, fxycxy):
    """Back-projects a depth image (H × W, metres) to an H × W × 3 point array in camera
    coordinates: pixel (row v, column u) with depth d → ((u − cx)/fx·d, (v − cy)/fy·d, d)."""
    import numpy as np

    d = np.asarray(depth, dtype=np.float64)
    if d.ndim != 2:
        raise ValueError(f"depthImage2PointCloud: depth must be H × W, given shape {d.shape}")
    f = np.asarray(fxycxy, dtype=np.float64).ravel()
    if f.shape != (4,):
        raise ValueError(f"depthImage2PointCloud: fxycxy must have 4 values, given {f.size}")
    fx, fy, cx, cy = f
    v, u = np.indices(d.shape, dtype=np.float64)
    return np.stack([(u - cx) / fx * d, (v - cy) / fy * d, d], axis=-1)


def get_NLP_Problem_names() -> list[str]:
    """The names of the benchmark problems `make_NLP_Problem` knows (robotic's list)."""
    return list(_nlp_problems.NAMES)


def make_NLP_Problem(problem_name: str) -> NLP:
    """A benchmark problem as an `NLP` (Rosenbrock, Rastrigin, ...; see
    `robotic_rs._nlp_problems` for which exist and how they compare with robotic's)."""
    return NLP._wrap(_nlp_problems.make(problem_name))


def version() -> str:
    """The package version."""
    return __version__


def compiled() -> str:
    """`compile time: Mmm dd yyyy hh:mm:ss`, as robotic prints it (C's __DATE__ and
    __TIME__): when the native module was built, read from its file (a build stamp
    compiled in would force a rebuild of the extension on every build)."""
    import datetime
    import os

    t = datetime.datetime.fromtimestamp(os.path.getmtime(_native.__file__))
    return f"compile time: {t:%b} {t.day:2d} {t:%Y} {t:%H:%M:%S}"


# What native calls return or call (KOMO.getConfig, NLP_Solver.getOptions, the enum
# getters, RRT_PathFinder's parameters and view): handed to the native module, so that it
# never imports this package back.
_native._register_python_types(
    {
        "Config": Config,
        "NLP_SolverOptions": NLP_SolverOptions,
        "ST": ST,
        "JT": JT,
        "OT": OT,
        "params_get": params_get,
        "path_view": _viewer.path_view,
    }
)
