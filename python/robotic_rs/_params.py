"""The global parameters (RAI's `params_*` registry).

RAI keeps one process-wide list of named parameters. Scripts add to it
(`params_add`, `set_params`, `params_file`), and every component that reads a
parameter registers the default it used when the name is not there yet, so that
`params_print()` shows the parameters in effect, in the order they were first set or
read. The first access also reads `rai.cfg` from the working directory, if there is one.

Here the same: components call `query(name, default)` (or `defaults`) where robotic's
read the same names: `Config.addFile`, `KOMO(...)`, `NLP_Solver(...)`, `view()`,
`BotOp(...)`, the simulation and the cameras. Of those, robotic_rs honours the ones
listed in `HONOURED`; the others are registered so that the printout is robotic's, and
have no effect here (they tune parts robotic_rs does not have, e.g. PhysX).

Printing follows the `.g` syntax robotic uses: `name: value`, `name` for true,
`name!` for false, strings quoted only when they contain spaces or syntax characters,
numbers with 6 significant digits, no newline after the last entry.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping
from typing import Any

from . import _native

# What robotic_rs reads and acts on (the rest only appears in params_print, as robotic's).
HONOURED = (
    "botsim/hyperSpeed",  # BotOp's time scale
    "opt/*",  # NLP_Solver's default options, when set by the user
)

_registry: dict[str, Any] = {}
_user_set: set[str] = set()
_cfg_read = False
# What `solver_params` returns, kept until a parameter is set or the list cleared: every
# NLP_Solver asks, and registering its twenty defaults each time cost more than building
# a one-slice KOMO.
_solver_cache: dict[str, Any] | None = None


def _read_cfg() -> None:
    """Reads `rai.cfg` from the working directory once, before anything else is stored."""
    global _cfg_read
    if _cfg_read:
        return
    _cfg_read = True
    if os.path.isfile("rai.cfg"):
        _add(_native._read_params_file("rai.cfg"))


def _add(params: Mapping[str, Any]) -> None:
    global _solver_cache
    _solver_cache = None
    for key, value in params.items():
        _registry[str(key)] = value
        _user_set.add(str(key))


def params_add(params: dict) -> None:
    """Adds or overwrites parameters (a dict of name → value), e.g.
    `ry.params_add({'botsim/verbose': 2})`."""
    if not isinstance(params, Mapping):
        raise TypeError(f"params_add: expected a dict of parameters, given {type(params).__name__}")
    _read_cfg()
    _add(params)


def set_params(params: dict) -> None:
    """Same as `params_add`."""
    params_add(params)


def params_file(filename: str) -> None:
    """Adds the parameters of a `.g` file (`name: value` lines)."""
    _read_cfg()
    _add(_native._read_params_file(str(filename)))


def params_get(key: str | None = None, default: Any = None) -> Any:
    """All parameters as a dict (robotic's `params_get()`), or the value of one (`default`
    if it is not set)."""
    _read_cfg()
    if key is None:
        return dict(_registry)
    return _registry.get(key, default)


def params_clear() -> None:
    """Removes every parameter (`rai.cfg` is not read again)."""
    global _solver_cache
    _read_cfg()
    _solver_cache = None
    _registry.clear()
    _user_set.clear()


def params_print() -> None:
    """Prints the parameters in effect, one `name: value` per line, as robotic does."""
    _read_cfg()
    print("\n".join(_entry(k, v) for k, v in _registry.items()), end="")


def query(key: str, default: Any) -> Any:
    """The value of a parameter a component reads; registers `default` if it is not set."""
    _read_cfg()
    if key not in _registry:
        _registry[key] = default
    return _registry[key]


def defaults(values: Mapping[str, Any]) -> dict[str, Any]:
    """`query` for several parameters (in order); returns their values."""
    return {k: query(k, v) for k, v in values.items()}


def inertia_defaults() -> None:
    """Registers INERTIA (called by the native `Frame.setMass` when it computes a default
    inertia from the shape)."""
    defaults(INERTIA)


def user_set(prefix: str) -> dict[str, Any]:
    """The parameters under `prefix` that the user set (not only registered defaults),
    without the prefix: what a component overrides its own defaults with."""
    _read_cfg()
    return {k[len(prefix) :]: v for k, v in _registry.items() if k.startswith(prefix) and k in _user_set}


# --- the .g text of a value ---------------------------------------------------------------

_PLAIN = re.compile(r"^[A-Za-z0-9_./+\-]*$")


def _number(x: float) -> str:
    if isinstance(x, bool):
        return "1" if x else "0"
    if isinstance(x, int):
        return str(x)
    x = float(x)
    if math.isnan(x):
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return f"{x:g}"


def _value(v: Any) -> str:
    if isinstance(v, str):
        return v if _PLAIN.match(v) else '"' + v.replace('"', '\\"') + '"'
    if isinstance(v, Mapping):
        if not v:
            return "{}"
        return "{ " + ", ".join(_entry(str(k), x) for k, x in v.items()) + " }"
    if hasattr(v, "tolist") and not isinstance(v, (int, float)):
        v = v.tolist()
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) if isinstance(x, str) else _number(x) for x in v) + "]"
    return _number(v)


def _entry(key: str, v: Any) -> str:
    if isinstance(v, bool):
        return key if v else key + "!"
    return f"{key}: {_value(v)}"


# --- the parameters robotic's components read, with robotic 0.4.2's defaults, in its order --

KOMO = {
    "KOMO/verbose": 1,
    "KOMO/animateOptimization": 0,
    "KOMO/mimicStable": True,
    "KOMO/sampleRate_stable": 0.0,
    "KOMO/sparse": True,
}
OPT = {
    "opt/verbose": 1,
    "opt/stopTolerance": 0.01,
    "opt/stopFTolerance": 0.0001,
    "opt/stopGTolerance": -1.0,
    "opt/stopEvals": 1000,
    "opt/stopInners": 1000,
    "opt/stopOuters": 1000,
    "opt/stopLineSteps": 10,
    "opt/stopTinySteps": 4,
    "opt/stepInit": 1.0,
    "opt/stepMin": -1.0,
    "opt/stepMax": 0.2,
    "opt/stepInc": 1.5,
    "opt/stepDec": 0.5,
    "opt/damping": 1.0,
    "opt/wolfe": 0.01,
    "opt/muInit": 1.0,
    "opt/muInc": 5.0,
    "opt/muMax": 10000.0,
    "opt/muLBInit": 0.1,
    "opt/muLBDec": 0.2,
    "opt/lambdaMax": -1.0,
    "opt/interiorPadding": 0.01,
    "opt/boundedNewton": True,
    "opt/method": "",
    "opt/finiteDifference": -1.0,
    "seed": 0,
}
RENDER = {
    "Render/userShaderFiles": False,
    "Render/flatColors": False,
    "Render/renderShadow": True,
    "Render/renderText": True,
    "Render/renderPolygonLines": False,
    "Render/backgroundColor": [],
    "Render/floorColor": [],
    "Render/lights": [],
    "Render/shadowHeight": 5.0,
}
BOTSIM = {
    "bot/blockRealRobot": False,
    "botsim/verbose": 1,
    "botsim/tau": 0.01,
    "botsim/hyperSpeed": 1.0,
    "botsim/engine": "physx",
}
PHYSX = {
    "physx/verbose": 1,
    "physx/yGravity": False,
    "physx/angularDamping": 0.1,
    "physx/jointFriction": 0.05,
    "physx/defaultFriction": 1.0,
    "physx/defaultRestitution": 0.1,
    "physx/motorKp": 1000.0,
    "physx/motorKd": 100.0,
    "physx/motorLimit": 100000000.0,
    "defaultMassDensity": 5.0,
    "minInertiaDiagonal": 1e-06,
}
# What a default inertia (a mass set without a tensor, on a shape) queries, as robotic's
# `setMass` does: registered then, so they print before later groups (ext_physx_simulation).
INERTIA = {
    "defaultMassDensity": 5.0,
    "minInertiaDiagonal": 1e-06,
}
BOT_AFTER_SIM = {
    "bot/useOptitrack": False,
    "bot/useAudio": False,
}


def solver_params() -> dict[str, Any]:
    """Registers the solver's parameters and returns those the user set (without `opt/`),
    with a method name as its `OptMethod` value; the solver applies them over its own
    defaults."""
    global _solver_cache
    if _solver_cache is not None:
        return dict(_solver_cache)
    defaults(OPT)
    user = user_set("opt/")
    method = user.pop("method", "")
    if method not in ("", None):
        from ._enums import OptMethod

        if isinstance(method, str):
            if method not in OptMethod.__members__:
                raise ValueError(f"parameter opt/method: unknown method '{method}' (see ry.OptMethod)")
            user["method"] = int(OptMethod[method])
        else:
            user["method"] = int(method)
    _solver_cache = dict(user)
    return user
