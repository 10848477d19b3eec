"""The parts of robotic 0.4.2's API that robotic_rs does not implement.

Every name robotic has exists here too (`scripts/api_diff.py` checks): using one of these
raises `NotImplementedError` naming the call, never an `AttributeError`. The README's
"Not implemented" section lists them. Methods of the Python classes (`Config`, `KOMO`,
`BotOp`) are made by `method`; the native classes (`Frame`, `CameraView`) answer through
their `__getattr__` (crates/ry_python/src/not_implemented.rs).
"""

from __future__ import annotations

from typing import Any, NoReturn


def error(call: str) -> NotImplementedError:
    """The exception raised for `call` (e.g. `Config.writeURDF`)."""
    return NotImplementedError(f'{call} is not implemented in robotic_rs (README: "Not implemented")')


def method(call: str) -> Any:
    """A method that raises `error(call)` whatever it is given."""

    def unimplemented(*args: Any, **kwargs: Any) -> NoReturn:
        raise error(call)

    unimplemented.__name__ = call.rsplit(".", 1)[-1]
    unimplemented.__qualname__ = call
    unimplemented.__doc__ = f"robotic's `{call}`: not implemented in robotic_rs (raises NotImplementedError)."
    return unimplemented


class _Unimplemented:
    """A robotic class robotic_rs does not implement: constructing it raises."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        raise error(type(self).__name__)


class DataGen(_Unimplemented):
    """robotic's `DataGen`: not implemented."""


class KOMO_Objective(_Unimplemented):
    """robotic's `KOMO_Objective`: not implemented (`KOMO.getObjectives` and
    `KOMO.report()` describe the objectives)."""


class LGP_TAMP_Abstraction(_Unimplemented):
    """robotic's `LGP_TAMP_Abstraction`: not implemented."""


class LGP_Tool(_Unimplemented):
    """robotic's `LGP_Tool`: not implemented."""


class NLP_Sampler(_Unimplemented):
    """robotic's `NLP_Sampler`: not implemented."""


class OptBench_Skeleton_Handover(_Unimplemented):
    """robotic's `OptBench_Skeleton_Handover`: not implemented."""


class OptBench_Skeleton_Pick(_Unimplemented):
    """robotic's `OptBench_Skeleton_Pick`: not implemented."""


class OptBench_Skeleton_StackAndBalance(_Unimplemented):
    """robotic's `OptBench_Skeleton_StackAndBalance`: not implemented."""


class OptBenchmark_InvKin_Endeff(_Unimplemented):
    """robotic's `OptBenchmark_InvKin_Endeff`: not implemented."""


def getArucoImage(id: int) -> NoReturn:
    """robotic's `getArucoImage`: not implemented."""
    raise error("getArucoImage")


def default_LGP_TAMP_Abstraction(C: Any, lgp_config_file: str) -> NoReturn:
    """robotic's `default_LGP_TAMP_Abstraction`: not implemented."""
    raise error("default_LGP_TAMP_Abstraction")
