"""`NLP_SolverOptions`: the options object `NLP_Solver.getOptions()` returns, as robotic's.

`dict()` gives RAI's option names; `set_<name>(value)` changes one and returns the object.
Pass it back with `solver.setOptions(**opts.dict())`. `NLP_SolverOptions()` holds RAI's
defaults.
"""

from __future__ import annotations

from typing import Any

# RAI's defaults, in the order robotic's dict() lists them.
DEFAULTS: dict[str, Any] = {
    "verbose": 1,
    "stopTolerance": 0.01,
    "stopFTolerance": 0.0001,
    "stopGTolerance": -1.0,
    "stopEvals": 1000,
    "stopInners": 1000,
    "stopOuters": 1000,
    "stepMax": 0.2,
    "damping": 1.0,
    "stepInc": 1.5,
    "stepDec": 0.5,
    "wolfe": 0.01,
    "muInit": 1.0,
    "muInc": 5.0,
    "muMax": 10000.0,
    "muLBInit": 0.1,
    "muLBDec": 0.2,
    "lambdaMax": -1.0,
}


class NLP_SolverOptions:
    """Solver options (RAI's names: stopTolerance, stopEvals, damping, muInit, ...)."""

    def __init__(self, values: dict[str, Any] | None = None) -> None:
        self._values: dict[str, Any] = dict(DEFAULTS if values is None else values)

    def dict(self) -> dict[str, Any]:
        """The options as a dict (RAI's names)."""
        return {k: v for k, v in self._values.items() if k != "method"}

    def _set(self, key: str, value: Any) -> NLP_SolverOptions:
        self._values[key] = value
        return self

    def __getattr__(self, name: str) -> Any:
        try:
            return self.__dict__["_values"][name]
        except KeyError:
            raise AttributeError(name) from None

    def __repr__(self) -> str:
        return f"NLP_SolverOptions({self.dict()})"

    def set_damping(self, arg0: float) -> NLP_SolverOptions:
        """Sets `damping`; returns the options."""
        return self._set("damping", arg0)

    def set_lambdaMax(self, arg0: float) -> NLP_SolverOptions:
        """Sets `lambdaMax`; returns the options."""
        return self._set("lambdaMax", arg0)

    def set_muInc(self, arg0: float) -> NLP_SolverOptions:
        """Sets `muInc`; returns the options."""
        return self._set("muInc", arg0)

    def set_muInit(self, arg0: float) -> NLP_SolverOptions:
        """Sets `muInit`; returns the options."""
        return self._set("muInit", arg0)

    def set_muLBDec(self, arg0: float) -> NLP_SolverOptions:
        """Sets `muLBDec`; returns the options."""
        return self._set("muLBDec", arg0)

    def set_muLBInit(self, arg0: float) -> NLP_SolverOptions:
        """Sets `muLBInit`; returns the options."""
        return self._set("muLBInit", arg0)

    def set_muMax(self, arg0: float) -> NLP_SolverOptions:
        """Sets `muMax`; returns the options."""
        return self._set("muMax", arg0)

    def set_stepDec(self, arg0: float) -> NLP_SolverOptions:
        """Sets `stepDec`; returns the options."""
        return self._set("stepDec", arg0)

    def set_stepInc(self, arg0: float) -> NLP_SolverOptions:
        """Sets `stepInc`; returns the options."""
        return self._set("stepInc", arg0)

    def set_stepMax(self, arg0: float) -> NLP_SolverOptions:
        """Sets `stepMax`; returns the options."""
        return self._set("stepMax", arg0)

    def set_stopEvals(self, arg0: int) -> NLP_SolverOptions:
        """Sets `stopEvals`; returns the options."""
        return self._set("stopEvals", arg0)

    def set_stopFTolerance(self, arg0: float) -> NLP_SolverOptions:
        """Sets `stopFTolerance`; returns the options."""
        return self._set("stopFTolerance", arg0)

    def set_stopGTolerance(self, arg0: float) -> NLP_SolverOptions:
        """Sets `stopGTolerance`; returns the options."""
        return self._set("stopGTolerance", arg0)

    def set_stopInners(self, arg0: int) -> NLP_SolverOptions:
        """Sets `stopInners`; returns the options."""
        return self._set("stopInners", arg0)

    def set_stopOuters(self, arg0: int) -> NLP_SolverOptions:
        """Sets `stopOuters`; returns the options."""
        return self._set("stopOuters", arg0)

    def set_stopTolerance(self, arg0: float) -> NLP_SolverOptions:
        """Sets `stopTolerance`; returns the options."""
        return self._set("stopTolerance", arg0)

    def set_verbose(self, arg0: int) -> NLP_SolverOptions:
        """Sets `verbose`; returns the options."""
        return self._set("verbose", arg0)

    def set_wolfe(self, arg0: float) -> NLP_SolverOptions:
        """Sets `wolfe`; returns the options."""
        return self._set("wolfe", arg0)
