"""Record what robotic 0.4.2 does to a configuration in the frame and structure edits:
`Frame.makeRoot`, `computeCompoundInertia`, `transformToDiagInertia`, `setConvexMesh`,
`setLines`, `setTensorShape`, `setImplicitSurface`, `getMeshColors`,
`Config.processInertias` and `Config.processStructure`.

    /opt/rai-venv/bin/python tests/reference/generate_frame_edits.py

Writes frame_edits.json next to this script. SCRIPT (shared with
tests/python/test_frame_edits.py, which runs it on robotic_rs) prints one JSON object;
each key is one probe. Runs in a temporary directory (RAI's log file stays out of the
repository). Deterministic: no random numbers, no timings.
"""

from __future__ import annotations

import importlib.metadata
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))

SCRIPT = r"""
import json
import numpy as np
import {pkg} as ry

out = {{}}

def poses(C):
    return {{f.name: f.getPose().tolist() for f in C.getFrames()}}

def parents(C):
    return {{f.name: (f.getParent().name if f.getParent() is not None else None) for f in C.getFrames()}}

def jtypes(C):
    return {{f.name: int(f.getJointType()) for f in C.getFrames()}}

# -- makeRoot along a chain with two joints (hinge, prismatic)
C = ry.Config()
C.addFrame('a').setPosition([0, 0, 1])
C.addFrame('b', 'a').setJoint(ry.JT.hingeZ)
C.addFrame('c', 'b').setRelativePosition([0, .3, 0]).setRelativeQuaternion([.9, .1, 0, 0])
C.addFrame('d', 'c').setJoint(ry.JT.transX)
C.addFrame('e', 'd').setRelativePosition([.1, 0, 0]).setShape(ry.ST.box, [.1, .1, .1])
C.setJointState([.3, .2])
before = poses(C)
C.getFrame('c').makeRoot(False)
out['makeRoot'] = {{'before': before, 'after': poses(C), 'parents': parents(C), 'joints': C.getJointNames(),
                   'q': C.getJointState().tolist(), 'types': jtypes(C)}}

# -- makeRoot(untilPartBreak=True) stops at a free joint, which is dropped
C = ry.Config()
C.addFrame('world')
C.addFrame('a', 'world').setJoint(ry.JT.free)
C.addFrame('b', 'a').setJoint(ry.JT.hingeZ).setRelativePosition([.5, 0, 0])
C.addFrame('c', 'b').setRelativePosition([0, .3, 0])
C.addFrame('d', 'c').setJoint(ry.JT.transX)
C.setJointState([0, 0, 1, 1, 0, 0, 0, .3, .2])
before = poses(C)
C.getFrame('c').makeRoot(True)
out['makeRoot_partBreak'] = {{'before': before, 'after': poses(C), 'parents': parents(C), 'joints': C.getJointNames(),
                             'q': C.getJointState().tolist(), 'types': jtypes(C)}}

# -- computeCompoundInertia: a box with a sphere rigidly below it
C = ry.Config()
b = C.addFrame('base').setPosition([0, 0, .5]).setShape(ry.ST.box, [.2, .3, .4]).setMass(2.)
c = C.addFrame('child', 'base').setRelativePosition([.1, 0, 0]).setShape(ry.ST.sphere, [.1]).setMass(1.)
C.addFrame('moving', 'base').setJoint(ry.JT.hingeX).setShape(ry.ST.sphere, [.1]).setMass(5.)
b.computeCompoundInertia()
m, com, I = b.getInertia()
out['computeCompoundInertia'] = {{'mass': m, 'com': com.tolist(), 'inertia': I.tolist(),
                                 'child_mass': C.getFrame('child').getMass(), 'moving_mass': C.getFrame('moving').getMass()}}

# -- transformToDiagInertia: the principal moments (robotic raises on returning the transform)
C = ry.Config()
d = C.addFrame('d').setPosition([1, 0, 0])
d.setMass(1., [1, .1, 0, .1, 2, 0, 0, 0, 3])
C.addFrame('e', 'd').setRelativePosition([0, 1, 0])
e_before = C.getFrame('e').getPose().tolist()
try:
    d.transformToDiagInertia(False)
except TypeError:
    pass
m, com, I = d.getInertia()
out['transformToDiagInertia'] = {{'mass': m, 'com': com.tolist(), 'inertia': I.tolist(), 'e_before': e_before,
                                 'e_after': C.getFrame('e').getPose().tolist(), 'd_position': d.getPosition().tolist()}}

# -- setConvexMesh
C = ry.Config()
pts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [.1, .1, .1], [.5, .5, .5], [-.2, .3, .1]])
f = C.addFrame('cvx').setConvexMesh(pts, [255, 0, 0], 0.)
g = C.addFrame('sscvx').setConvexMesh(pts, [], .05)
out['setConvexMesh'] = {{'type': int(f.getShapeType()), 'points': sorted(f.getMeshPoints().tolist()),
                        'triangles': len(f.getMeshTriangles()), 'colors': f.getMeshColors().tolist(),
                        'size': f.getSize().tolist(), 'ss_type': int(g.getShapeType()), 'ss_size': g.getSize().tolist()}}

# -- setLines, per-vertex and one color
C = ry.Config()
Z = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 1, 1], [1, 1, 1]], dtype=float)
col = np.array([[255, 0, 0], [0, 255, 0], [0, 0, 255], [10, 20, 30], [40, 50, 60], [70, 80, 90]])
l = C.addFrame('lines').setLines(Z, col)
l1 = C.addFrame('lines1').setLines(Z[:4], [255, 0, 0])
out['setLines'] = {{'type': int(l.getShapeType()), 'points': l.getMeshPoints().tolist(), 'segments': l.getMeshTriangles().tolist(),
                   'colors': l.getMeshColors().tolist(), 'one_color': l1.getMeshColors().tolist(),
                   'one_color_dict': l1.asDict()}}

# -- setTensorShape
C = ry.Config()
t = C.addFrame('tensor').setTensorShape(np.zeros((2, 3, 4)), [1., 2., 3.])
out['setTensorShape'] = {{'type': int(t.getShapeType()), 'size': t.getSize().tolist(), 'dict': t.asDict(),
                         'points': len(t.getMeshPoints())}}

# -- setImplicitSurface: a sphere's distance on a 21^3 grid over a 1 m box
n = 21
x = np.linspace(-.5, .5, n)
X, Y, Zg = np.meshgrid(x, x, x, indexing='ij')
D = np.sqrt(X**2 + Y**2 + Zg**2) - .3
s = C.addFrame('implicit').setImplicitSurface(D, [1., 1., 1.], 0)
V = s.getMeshPoints()
out['setImplicitSurface'] = {{'type': int(s.getShapeType()), 'radius_min': float(np.linalg.norm(V, axis=1).min()),
                             'radius_max': float(np.linalg.norm(V, axis=1).max()), 'lo': V.min(0).tolist(), 'hi': V.max(0).tolist()}}

# -- getMeshColors of colored shapes
C = ry.Config()
C.addFrame('box').setShape(ry.ST.box, [.1, .2, .3]).setColor([1, 0, 0])
C.addFrame('sph').setShape(ry.ST.sphere, [.1]).setColor([0, 1, 0, .5])
C.addFrame('plain').setShape(ry.ST.box, [.1, .2, .3])
C.addFrame('mesh').setMesh(np.eye(3), np.array([[0, 1, 2]]), np.array([[255, 0, 0], [0, 255, 0], [0, 0, 255]], dtype=np.uint8))
out['getMeshColors'] = {{n: C.getFrame(n).getMeshColors().tolist() for n in ['box', 'sph', 'plain', 'mesh']}}

# -- processInertias: masses from the shapes' surfaces at RAI's density
C = ry.Config()
C.addFrame('base').setShape(ry.ST.box, [1., 1., .1]).setColor([.5, .5, .5])
arm = C.addFrame('arm', 'base').setJoint(ry.JT.hingeZ).setRelativePosition([0, 0, .1])
C.addFrame('arm_box', 'arm').setRelativePosition([.2, 0, 0]).setShape(ry.ST.box, [.4, .1, .1])
C.addFrame('arm_cyl', 'arm').setRelativePosition([0, 0, .1]).setShape(ry.ST.cylinder, [.2, .05])
C.addFrame('glass', 'arm').setRelativePosition([.4, 0, 0]).setShape(ry.ST.box, [.1, .1, .1]).setColor([1, 1, 1, .3])
C.addFrame('mark', 'arm').setShape(ry.ST.marker, [.1])
C.processInertias(True, False)
out['processInertias'] = {{f.name: (list(map(lambda v: v.tolist() if hasattr(v, 'tolist') else v, f.getInertia())) if f.getMass() > 0 else None)
                          for f in C.getFrames()}}

# -- processStructure: rigid chains re-linked, shapes moved up, empty leaves deleted
C = ry.Config()
C.addFrame('root')
C.addFrame('link', 'root').setJoint(ry.JT.hingeY).setRelativePosition([0, 0, .2])
C.addFrame('mid', 'link').setRelativePosition([.1, 0, 0])
C.addFrame('leaf_shape', 'mid').setRelativePosition([0, .1, 0]).setShape(ry.ST.sphere, [.05])
C.addFrame('on_origin', 'link').setShape(ry.ST.box, [.1, .1, .1])
C.addFrame('empty', 'mid').setRelativePosition([0, 0, .3])
C.addFrame('fix', 'mid').setJoint(ry.JT.rigid).setRelativePosition([.2, 0, 0]).setShape(ry.ST.sphere, [.02])
C.setJointState([.4])
before = poses(C)
C.processStructure(True, True, False, False)
out['processStructure'] = {{'before': before, 'after': poses(C), 'parents': parents(C), 'types': jtypes(C),
                           'shapes': {{f.name: int(f.getShapeType()) for f in C.getFrames()}}}}

print(json.dumps(out))
"""


def run(python: str, pkg: str) -> dict:
    with tempfile.TemporaryDirectory() as d:
        r = subprocess.run([python, "-c", SCRIPT.format(pkg=pkg)], cwd=d, capture_output=True, text=True, timeout=120, check=True)
    return json.loads(r.stdout.strip().splitlines()[-1])


def main() -> None:
    out = {
        "generator": {"script": "tests/reference/generate_frame_edits.py", "robotic": importlib.metadata.version("robotic")},
        "description": "frame and structure edits: each key one probe of SCRIPT",
        "results": run(sys.executable, "robotic"),
    }
    with open(os.path.join(HERE, "frame_edits.json"), "w") as f:
        json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
