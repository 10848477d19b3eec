"""Records what robotic 0.4.2's viewer does, for the viewer's tests and docs: how many
PNG frames `komo.view_play(..., saveVideoPath)` writes and which files it removes first,
what `setCamera(None)` returns to, and what `report()` counts as proxies.

Each case runs in its own process (robotic's viewer can abort a process on a second
`view_play`). Needs a display: run under `xvfb-run -a` with robotic installed:

    xvfb-run -a /path/to/robotic-venv/bin/python tests/reference/generate_viewer.py

Writes viewer.json next to this file.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile

CASES = {
    "view_play_frames": """
import os, robotic as ry
C = ry.Config(); C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
komo = ry.KOMO(C, 2, 10, 2, False)
komo.addControlObjective([], 2, 1.)
komo.addObjective([1., 2.], ry.FS.positionDiff, ["l_gripper", "table"], ry.OT.eq, [1e1])
ry.NLP_Solver(komo.nlp(), verbose=0).solve()
d = os.environ["OUT"]
open(os.path.join(d, "old.png"), "w").write("x"); open(os.path.join(d, "keep.txt"), "w").write("x")
komo.view_play(False, None, 0.1, d + "/")
print(json.dumps({"T": komo.getT(), "files": sorted(os.listdir(d))}))
""",
    "set_camera_none": """
import robotic as ry
C = ry.Config(); C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
v = C.viewer(); C.view()
default = v.getCamera_pose().tolist()
v.setCameraPose([1, 1, 1, 1, 0, 0, 0])
v.setCamera(None)
print(json.dumps({"default": default, "after_none": v.getCamera_pose().tolist()}))
""",
    "report_proxies": """
import robotic as ry
C = ry.Config(); C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
before = C.report()
C.computeCollisions()
after = C.report()
C.addFrame("box", "table").setShape(ry.ST.ssBox, [.2, .2, .2, .01]).setRelativePosition([0, .3, .1]).setContact(1)
C.addFrame("box2", "table").setShape(ry.ST.ssBox, [.2, .2, .2, .01]).setRelativePosition([0, .35, .1]).setContact(1)
C.computeCollisions()
print(json.dumps({"before": before, "after": after, "two_boxes": C.report(), "collisions": [list(c) for c in C.getCollisions()]}))
""",
}


def main() -> int:
    out = {}
    for name, code in CASES.items():
        with tempfile.TemporaryDirectory() as d:
            # robotic writes z.log.global into its working directory: a temporary one
            frames = os.path.join(d, "frames")
            os.makedirs(frames)
            r = subprocess.run([sys.executable, "-c", "import json\n" + code], capture_output=True, text=True, env={**os.environ, "OUT": frames}, cwd=d, timeout=600)
            line = [x for x in r.stdout.splitlines() if x.startswith("{")]
            out[name] = json.loads(line[-1]) if line else {"error": r.stderr[-2000:]}
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "viewer.json")
    with open(path, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    print(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
