"""`NLP_SolverOptions`: the options object `NLP_Solver.getOptions()` returns, as robotic's.

`dict()` gives RAI's option names; `set_<name>(value)` changes one and returns the object.
Pass it back with `solver.setOptions(**opts.dict())`.
"""

from __future__ import annotations

from typing import Any


class NLP_SolverOptions:
    """Solver options (RAI's names: stopTolerance, stopEvals, damping, muInit, ...)."""

    def __init__(self, values: dict[str, Any] | None = None) -> None:
        object.__setattr__(self, "_values", dict(values or {}))

    def dict(self) -> dict[str, Any]:
        """The options as a dict (RAI's names)."""
        return {k: v for k, v in self._values.items() if k != "method"}

    def __getattr__(self, name: str) -> Any:
        if name.startswith("set_"):
            key = name[4:]
            if key not in self._values:
                raise AttributeError(f"NLP_SolverOptions has no option '{key}'")

            def setter(value: Any) -> NLP_SolverOptions:
                self._values[key] = value
                return self

            return setter
        try:
            return self._values[name]
        except KeyError:
            raise AttributeError(name) from None

    def __repr__(self) -> str:
        return f"NLP_SolverOptions({self.dict()})"
