"""Lists the public names of `robotic` that `robotic_rs` lacks: module attributes and the
members of every class (`dir()`), so anyone can repeat the comparison.

    python scripts/api_diff.py [--robotic-python PY]

`robotic` is imported by the interpreter given (its own venv); `robotic_rs` by the
Python running this script. A name counts as present when `getattr` finds it, so a
member that raises `NotImplementedError` when called is present (the README lists
those). Exit status 1 when names are missing.
"""

from __future__ import annotations

import argparse
import enum
import inspect
import json
import subprocess
import sys

# Runs in both interpreters: {"": module names, class name: member names}.
COLLECT = r"""
import inspect, json, sys
m = __import__(sys.argv[1])
out = {"": [n for n in dir(m) if not n.startswith("__")]}
for n in out[""]:
    o = getattr(m, n)
    if inspect.isclass(o):
        out[n] = [a for a in dir(o) if not a.startswith("__") and a != "_pybind11_conduit_v1_"]
print(json.dumps(out))
"""


# Modules robotic's package namespace happens to import (not its API).
STDLIB = {"os"}


def collect(python: str, module: str) -> dict[str, list[str]]:
    r = subprocess.run([python, "-c", COLLECT, module], capture_output=True, text=True, check=True)
    return json.loads(r.stdout.strip().splitlines()[-1])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--robotic-python", default="/opt/rai-venv/bin/python")
    args = ap.parse_args()
    ref = collect(args.robotic_python, "robotic")
    import robotic_rs

    missing: list[str] = []
    for name in ref[""]:
        if name.startswith("_") or name in STDLIB:
            continue
        if not hasattr(robotic_rs, name):
            missing.append(name)
            continue
        ours = getattr(robotic_rs, name)
        if name in ref and inspect.isclass(ours):
            # An enum's `name` and `value` are its members' (pybind11 lists them on the class).
            member = next(iter(ours), None) if issubclass(ours, enum.Enum) else None
            for a in ref[name]:
                if a.startswith("_") or hasattr(ours, a) or (member is not None and hasattr(member, a)):
                    continue
                missing.append(f"{name}.{a}")
    for m in missing:
        print(m)
    print(f"{len(missing)} names of robotic missing in robotic_rs", file=sys.stderr)
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
