"""The enums of `robotic` (`ST`, `JT`, `FS`, `OT`, ...) with its member names and values.

They behave like the reference's pybind11 enums: members are class attributes with
`.name` and `.value`, `int(e)` works, `str(e)` is `'FS.position'`, `repr(e)` is
`'<FS.position: 0>'`, `__members__` lists every name (aliases included, e.g.
`FS.negDistance is FS.distance`). They are `int` subclasses, so the native layer takes
them as integers.

The names and values of the enums the core crates define come from them
(`_native._enum_tables()`); `ArgWord` and `SimulationEngine`, which only this package
uses, are defined here.
"""

from __future__ import annotations

import enum

from . import _native


class _RaiEnum(enum.IntEnum):
    def __str__(self) -> str:
        return f"{type(self).__name__}.{self.name}"

    def __repr__(self) -> str:
        return f"<{type(self).__name__}.{self.name}: {self.value}>"

    def __format__(self, spec: str) -> str:
        return str(self).__format__(spec)


_TABLES: dict[str, list[tuple[str, int]]] = dict(_native._enum_tables())


def _from_core(name: str, doc: str) -> type[_RaiEnum]:
    """The enum `name` with the members the core crates list (a repeated value is an alias
    of its first name)."""
    members = _TABLES[name]
    made = _RaiEnum(name, members, module=__name__, qualname=name)  # type: ignore[call-overload]
    made.__doc__ = doc
    return made  # type: ignore[no-any-return]


ST = _from_core("ST", "Shape types.")
JT = _from_core("JT", "Joint types.")
FS = _from_core("FS", "Feature symbols.")
OT = _from_core("OT", "Objective types.")
OptMethod = _from_core("OptMethod", "Optimization methods.")
SY = _from_core(
    "SY",
    """Skeleton symbols (modes of `KOMO.addModeSwitch`; the stable family is implemented:
    stable, stableOn, stableZero, stableYPhi, stableOnX, stableOnY).""",
)
ControlMode = _from_core("ControlMode", "Control modes of the robot interface.")


class ArgWord(_RaiEnum):
    """Argument words (gripper selectors for BotOp)."""

    _left = 0
    _right = 1
    _sequence = 2
    _path = 3


class SimulationEngine(_RaiEnum):
    """Simulation engines."""

    physx = 1
    bullet = 2
    kinematic = 3


_left = ArgWord._left
_right = ArgWord._right
