"""Runs a tutorial notebook's code cells unchanged on robotic_rs (or on robotic, to compare)
and reports each cell: ok, or the exception it raised.

    python scripts/run_notebook.py path/to/ext_physx_simulation.ipynb
    xvfb-run -a <python with robotic> scripts/run_notebook.py NB.ipynb --module robotic

The only change to the code is the module behind `import robotic as ry`. Cells run in
order in one namespace, as in Jupyter; a failing cell is reported and the next one runs.
Display-only calls stay as they are, except: `time.sleep` returns at once unless
`--sleep` (the tutorials sleep to show motion in real time), IPython magics (`%…`, `!…`)
are skipped, and if matplotlib is not installed, a stand-in that draws nothing is
imported in its place. Exit status: 1 if a cell fails that `--expect-fail` does not name.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import traceback
import types


def code_cells(path: str) -> list[str]:
    with open(path, encoding="utf-8") as fh:
        nb = json.load(fh)
    cells = []
    for cell in nb.get("cells", []):
        if cell.get("cell_type") != "code":
            continue
        src = cell.get("source", "")
        cells.append("".join(src) if isinstance(src, list) else src)
    return cells


def without_magics(src: str) -> str:
    return "\n".join("" if line.lstrip().startswith(("%", "!")) else line for line in src.splitlines())


class _DrawsNothing(types.ModuleType):
    """matplotlib.pyplot's stand-in: every attribute is a function returning itself."""

    def __getattr__(self, name: str):
        if name.startswith("__"):
            raise AttributeError(name)
        return self

    def __call__(self, *args, **kwargs):
        return self


def stand_in_matplotlib() -> None:
    try:
        import matplotlib.pyplot  # noqa: F401
    except ImportError:
        mpl = _DrawsNothing("matplotlib")
        plt = _DrawsNothing("matplotlib.pyplot")
        mpl.pyplot = plt
        sys.modules["matplotlib"] = mpl
        sys.modules["matplotlib.pyplot"] = plt


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("notebook")
    ap.add_argument("--module", default="robotic_rs", help="the module imported as `robotic` (default robotic_rs)")
    ap.add_argument("--sleep", action="store_true", help="keep time.sleep (real-time display)")
    ap.add_argument("--expect-fail", default="", help="comma-separated cell numbers that are expected to raise")
    args = ap.parse_args()

    module = __import__(args.module)
    sys.modules["robotic"] = module
    if not args.sleep:
        time.sleep = lambda _seconds: None
    stand_in_matplotlib()
    expected = {int(n) for n in args.expect_fail.split(",") if n.strip()}

    namespace: dict = {"__name__": "__main__"}
    unexpected = 0
    for i, src in enumerate(code_cells(args.notebook), start=1):
        t0 = time.perf_counter()
        try:
            exec(compile(without_magics(src), f"<cell {i}>", "exec"), namespace)
        except Exception as e:  # report and go on, as a notebook does
            first = src.strip().splitlines()[0] if src.strip() else ""
            mark = "expected" if i in expected else "FAILED"
            unexpected += i not in expected
            print(f"cell {i:>2}: {mark}: {type(e).__name__}: {e}  [{first[:60]}]")
            if i not in expected:
                traceback.print_exc(limit=-2)
            continue
        print(f"cell {i:>2}: ok ({time.perf_counter() - t0:.2f} s)")
    return 1 if unexpected else 0


if __name__ == "__main__":
    sys.exit(main())
