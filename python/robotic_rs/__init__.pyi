"""Type stubs of `robotic_rs` (`import robotic_rs as ry`): RAI's `robotic` API on a
Rust core. The classes are in `_native.pyi`; `Config` adds the headless display calls
(`_config.py`); the enums are in `_enums.py`."""

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _native as _native
from . import test as test
from ._botop import BotOp as BotOp
from ._botop import BSpline as BSpline
from ._botop import Simulation as Simulation
from ._botop import SimulationState as SimulationState
from ._botop import StepObservation as StepObservation
from ._camera import CameraViewSensor as CameraViewSensor
from ._camera import ConfigurationViewer as ConfigurationViewer
from ._config import Config as Config
from ._enums import FS as FS
from ._enums import JT as JT
from ._enums import OT as OT
from ._enums import ST as ST
from ._enums import SY as SY
from ._enums import ArgWord as ArgWord
from ._enums import ControlMode as ControlMode
from ._enums import OptMethod as OptMethod
from ._enums import SimulationEngine as SimulationEngine
from ._enums import _left as _left
from ._enums import _right as _right
from ._image_viewer import ImageViewer as ImageViewer
from ._komo import KOMO as KOMO
from ._native import NLP as NLP
from ._native import CameraView as CameraView
from ._native import Frame as Frame
from ._native import FrameNotFoundError as FrameNotFoundError
from ._native import NLP_Factory as NLP_Factory
from ._native import NLP_Solver as NLP_Solver
from ._native import ParseError as ParseError
from ._native import Quaternion as Quaternion
from ._native import RRT_PathFinder as RRT_PathFinder
from ._native import RyError as RyError
from ._native import SolverError as SolverError
from ._native import SolverReturn as SolverReturn
from ._native import rnd_seed as rnd_seed
from ._native import rnd_seed_random as rnd_seed_random
from ._native import solveKOMOsParallel as solveKOMOsParallel
from ._not_implemented import DataGen as DataGen
from ._not_implemented import KOMO_Objective as KOMO_Objective
from ._not_implemented import LGP_TAMP_Abstraction as LGP_TAMP_Abstraction
from ._not_implemented import LGP_Tool as LGP_Tool
from ._not_implemented import NLP_Sampler as NLP_Sampler
from ._not_implemented import OptBench_Skeleton_Handover as OptBench_Skeleton_Handover
from ._not_implemented import OptBench_Skeleton_Pick as OptBench_Skeleton_Pick
from ._not_implemented import OptBench_Skeleton_StackAndBalance as OptBench_Skeleton_StackAndBalance
from ._not_implemented import OptBenchmark_InvKin_Endeff as OptBenchmark_InvKin_Endeff
from ._not_implemented import default_LGP_TAMP_Abstraction as default_LGP_TAMP_Abstraction
from ._not_implemented import getArucoImage as getArucoImage
from ._options import NLP_SolverOptions as NLP_SolverOptions
from ._skeleton import Skeleton as Skeleton
from .manipulation import KOMO_ManipulationHelper as KOMO_ManipulationHelper

__version__: str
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

def raiPath(rel: str = "") -> str:
    """The model directory (trailing separator) + `rel`, by plain concatenation."""

def setRaiPath(path: str) -> None:
    """Redefines the model directory used by `raiPath` (not `$RAI_PATH`, as in robotic)."""

rai_path: str

def params_add(params: dict[str, Any]) -> None: ...
def set_params(params: dict[str, Any]) -> None: ...
def params_file(filename: str) -> None: ...
def params_get(key: str | None = None, default: Any = None) -> Any: ...
def params_print() -> None: ...
def params_clear() -> None: ...
def get_params(key: str | None = None, default: Any = None) -> Any: ...
def clear_params() -> None: ...
def depthImage2PointCloud(depth: ArrayLike, fxycxy: ArrayLike) -> NDArray[np.float64]:
    """H × W depth (metres) → H × W × 3 points: ((u − cx)/fx·d, (v − cy)/fy·d, d)."""

def get_NLP_Problem_names() -> list[str]: ...
def make_NLP_Problem(problem_name: str) -> NLP: ...
def version() -> str: ...
def compiled() -> str: ...
