"""Record robotic 0.4.2's enums: every member name of `ST`, `JT`, `FS`, `OT`, `OptMethod`,
`SY`, `ArgWord`, `ControlMode` and `SimulationEngine` with its integer value, aliases
included (`__members__` order), and the name each value prints as.

How to run (from the repository root, in the reference venv; see README.md):

    /opt/rai-venv/bin/python tests/reference/generate_enums.py

Writes `enums.json` next to this script. Deterministic; no window is opened.
"""

import atexit
import os
import shutil
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))

if __name__ == "__main__":
    tempfile.tempdir = tempfile.mkdtemp(prefix="ry_reference_")
    atexit.register(shutil.rmtree, tempfile.tempdir, True)
    os.chdir(tempfile.tempdir)

sys.path.insert(0, HERE)
import generate as G  # noqa: E402
import robotic as ry  # noqa: E402

G.SCRIPT = "tests/reference/generate_enums.py"

ENUMS = ["ST", "JT", "FS", "OT", "OptMethod", "SY", "ArgWord", "ControlMode", "SimulationEngine"]


def record(name):
    enum = getattr(ry, name)
    members = {k: int(v) for k, v in enum.__members__.items()}
    # The canonical name of each value (what str() shows; an alias prints as the first name).
    canonical = {str(int(v)): str(v).split(".", 1)[1] for v in enum.__members__.values()}
    return {"members": members, "canonical": canonical}


def main():
    data = G.header(
        "robotic 0.4.2's enums: member names with values (aliases included), canonical names",
        "for each enum E: members = {k: int(v) for k, v in E.__members__.items()}; "
        "canonical[value] = str(E(value)) without the 'E.' prefix",
    )
    data["enums"] = {name: record(name) for name in ENUMS}
    G.write_json("enums.json", data)


if __name__ == "__main__":
    main()
