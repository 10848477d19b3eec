"""Record robotic 0.4.2's parameter registry: what `params_print()` shows after a script
sets parameters and its components read theirs (with their defaults).

    /opt/rai-venv/bin/python tests/reference/generate_params.py

Writes params.json next to this script: SCRIPT (shared with the test, which runs it on
robotic_rs) printed `@@ <step>` before each `params_print()`; the output is split at
those marks. Runs in a temporary directory without a rai.cfg.
"""

from __future__ import annotations

import importlib.metadata
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))

SCRIPT = """
import sys
import {pkg} as ry
def mark(s):
    sys.stdout.flush()
    print("\\n@@", s, flush=True)
ry.params_add({{'a': 1, 'b': 'x y', 'c': [1, 2.5], 'd': True, 'e': False, 'f': 1e-7, 'g': {{'h': 2}}}})
mark('set'); ry.params_print()
C = ry.Config(); C.addFile(ry.raiPath('scenarios/pandaSingle.g'))
mark('addFile'); ry.params_print()
komo = ry.KOMO(C, 1, 1, 0, False)
komo.addObjective([], ry.FS.jointState, [], ry.OT.sos, [1e-1], C.getJointState())
mark('KOMO'); ry.params_print()
ret = ry.NLP_Solver(komo.nlp(), verbose=0).solve()
mark('NLP_Solver'); ry.params_print()
ry.set_params({{'a': 2}})
ry.params_file('extra.g')
mark('set_params+params_file'); ry.params_print()
sys.stdout.flush()
"""

EXTRA_G = "x: 3\nname: 'some text'\nflag\nv: [0.5, 1]\n"


def split(out: str) -> dict[str, str]:
    steps: dict[str, str] = {}
    for part in out.split("\n@@ ")[1:]:
        name, _, text = part.partition("\n")
        steps[name] = text.rstrip("\n")
    return steps


def run(python: str, pkg: str) -> dict[str, str]:
    with tempfile.TemporaryDirectory() as d:
        with open(os.path.join(d, "extra.g"), "w") as f:
            f.write(EXTRA_G)
        r = subprocess.run([python, "-c", SCRIPT.format(pkg=pkg)], cwd=d, capture_output=True, text=True, timeout=120, check=True)
    return split(r.stdout)


def main() -> None:
    out = {
        "generator": {"script": "tests/reference/generate_params.py", "robotic": importlib.metadata.version("robotic")},
        "description": "params_print() after each step of SCRIPT (extra.g holds EXTRA_G)",
        "steps": run(sys.executable, "robotic"),
    }
    with open(os.path.join(HERE, "params.json"), "w") as f:
        json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
