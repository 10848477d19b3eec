"""Record the smaller parts of robotic 0.4.2's API (quaternions, parameters, NLP tooling,
output formats, configuration and frame utilities) from the real package.

How to run (from the repository root, in the reference venv; see README.md):

    /opt/rai-venv/bin/python tests/reference/generate_api.py [section ...]

Writes `api.json` next to this script; with section names, re-records only those and keeps
the others. Each section records its inputs next to the outputs, so the tests replay
exactly the recorded calls. Sections:

* `quaternion`: `ry.Quaternion` on fixed inputs: set/normalize/str/asArr, getMatrix,
  getRad, getLog, getRollPitchYaw, getJacobian, setMatrix (incl. the ties of its branch
  choice), setRollPitchYaw (both orders), setEuler, setDiff (incl. opposite directions),
  setRad, setExp, both interpolations, products, inverse, append, multiply(f), sqrNorm.
* `nlp`: the benchmark problems of `make_NLP_Problem` with closed forms (φ, J and the
  f-Hessian at fixed points, types, bounds), the problem names, `NLP_SolverOptions()`'s
  defaults, and `reportLagrangeGradients` of komo_2_reporting's IK and of a factory
  problem (their keys, types and order; `err` of the factory problem at its solution).
* `nlp_tools`: `report()` texts (factory and Wedge, verbose 0 and 2), robotic's Newton
  solve of Rosenbrock from a fixed start (x, f, evals), the trace shapes of a traced
  factory solve, `getMesh()`'s colors of primitive shapes, and komo_2_reporting's IK
  `reportLagrangeGradients` over several solves, and of its
  four-waypoint path (robotic starts each from a noisy
  initialization, so its numbers spread: the test checks ours within that spread).
* `formats`: how robotic prints a configuration's frames: `getAttributes()` and
  `asDict()` of every frame of a small `.g` scene of our own (recorded with it: poses
  with and without rotation or translation, joints at zero and away from it, a mimic, diagonal and full inertia,
  a mesh file, contact, friction), of frames built by calls, `JT.__members__`' order and
  the form of `compiled()`, what the physics engine reports building pandaSingle with a
  box, and `params_print()` after `setMass` with and without an inertia tensor.
* `names`: `dir()` of the module and of every class (public names), which the coverage
  test checks robotic_rs against.
* `config_utils`: `asYaml` (both forms) and `asDict` of a small configuration,
  `selectJointsBySubtree` on two subtrees.

Deterministic (no random calls are recorded); no window is opened.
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
import json  # noqa: E402

import generate as G  # noqa: E402
import numpy as np  # noqa: E402
import robotic as ry  # noqa: E402

G.SCRIPT = "tests/reference/generate_api.py"
OUT = "api.json"

QUATS = [
    [1, 0, 0, 0],
    [1, 1, 0, 0],
    [0.5, 0.5, 0.5, 0.5],
    [-0.5, 0.5, 0.5, 0.5],
    [0.1, 0.9, 0.3, 0.2],
    [-0.9, -0.1, 0.3, 0.2],
    [0.208265, -0.204328, -0.0267409, -0.956117],
    [0, 1, -1, 0],
    [0, 1, 0, -1],
    [0, 0, 1, -1],
    [0, 1, 1, 1],
    [0.5, 0.5, 0.5, -0.5],
    [0.0001, 0, 0, 1],
    [1e-9, 1, 0, 0],
    [0.3, -0.2, 0.8, -0.1],
]
VECTORS = [[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0], [0.3, -0.4, 1.2], [1, 1, 1], [-2, 0.5, 0.1]]
ANGLES = [[0.1, 0.2, 0.3], [1.2, -0.7, 2.9], [0, 0, 0], [-3.0, 1.5, 0.4], [0.5, 1.5707963267948966, 0.2]]


def Q(v, normalize=True):
    q = ry.Quaternion().set(v)
    return q.normalize() if normalize else q


def quat_out(q):
    return {"str": str(q), "arr": q.asArr()}


def gen_quaternion():
    cases = []
    for v in QUATS:
        raw = ry.Quaternion().set(v)
        q = Q(v)
        cases.append(
            {
                "q": v,
                "raw_str": str(raw),
                "raw_sqrNorm": raw.sqrNorm(),
                "normalized": quat_out(q),
                "wxyz": [q.w, q.x, q.y, q.z],
                "matrix": q.getMatrix(),
                "rad": q.getRad(),
                "log": q.getLog(),
                "rpy": q.getRollPitchYaw(),
                "jacobian": q.getJacobian(),
                "from_matrix": quat_out(ry.Quaternion().setMatrix(q.getMatrix())),
                "neg": quat_out(-q),
                "flipSign": quat_out(Q(v).flipSign()),
                "invert": quat_out(Q(v).invert()),
                "raw_matrix": raw.getMatrix(),
            }
        )
    multiply = []
    for v in QUATS:
        for f in [0.5, 2.0, 1.0, -0.3]:
            for normalize in [True, False]:
                q = Q(v, normalize)
                q.multiply(f)
                multiply.append({"q": v, "normalize": normalize, "f": f, "out": quat_out(q)})
    products = []
    for a in QUATS[:8]:
        for b in QUATS[4:12]:
            for normalize in [True, False]:
                p = Q(a, normalize) * Q(b, normalize)
                ap = Q(a, normalize).append(Q(b, normalize))
                products.append({"a": a, "b": b, "normalize": normalize, "mul": quat_out(p), "append": quat_out(ap)})
    euler = []
    for e in ANGLES:
        euler.append(
            {
                "angles": e,
                "rpy": quat_out(ry.Quaternion().setRollPitchYaw(e)),
                "rpy_reverse": quat_out(ry.Quaternion().setRollPitchYaw(e, True)),
                "zxz": quat_out(ry.Quaternion().setEuler(e)),
                "exp": quat_out(ry.Quaternion().setExp(e)),
                "rad_about": [quat_out(ry.Quaternion().setRad(e[0], a)) for a in VECTORS],
            }
        )
    diffs = []
    for a in VECTORS:
        for b in VECTORS:
            diffs.append({"from": a, "to": b, "out": quat_out(ry.Quaternion().setDiff(a, b))})
    interp = []
    for a in QUATS[1:7]:
        for b in QUATS[6:11]:
            for t in [0.0, 0.25, 0.5, 0.9, 1.0]:
                interp.append(
                    {
                        "from": a,
                        "to": b,
                        "t": t,
                        "embedded": quat_out(ry.Quaternion().setInterpolateEmbedded(t, Q(a), Q(b))),
                        "proper": quat_out(ry.Quaternion().setInterpolateProper(t, Q(a), Q(b))),
                    }
                )
    special = {
        "setZero": quat_out(ry.Quaternion().setZero()),
        "setRad_zero_angle": quat_out(ry.Quaternion().setRad(0.0, [1, 0, 0])),
        "setRad_zero_axis": quat_out(ry.Quaternion().setRad(1.0, [0, 0, 0])),
        "setExp_zero": quat_out(ry.Quaternion().setExp([0, 0, 0])),
        "setMatrix_2I": quat_out(ry.Quaternion().setMatrix(2 * np.eye(3))),
        "setMatrix_zero": quat_out(ry.Quaternion().setMatrix(np.zeros((3, 3)))),
        "neg_identity_product": quat_out(Q([-1, 0, 0, 0], False) * Q([0, 1, 0, 0], False)),
        "set_wrong_length": G.try_call(lambda: ry.Quaternion().set([1, 2, 3])),
        "setMatrix_wrong_size": G.try_call(lambda: ry.Quaternion().setMatrix([1, 2, 3])),
    }
    return {
        "description": "ry.Quaternion on fixed inputs (inputs recorded next to outputs)",
        "cases": cases,
        "multiply": multiply,
        "products": products,
        "euler": euler,
        "diffs": diffs,
        "interpolation": interp,
        "special": special,
    }


CLOSED_FORM = ["Rastrigin", "Rosenbrock", "Ackley", "Himmelblau", "Box", "Wedge", "HalfCircle"]
POINTS = [[0.0, 0.0], [1.0, 0.0], [-0.3, 0.4], [0.7, -1.1], [1.3, 0.25]]


def lagrange_ik():
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    C.addFrame("box").setPosition([-0.25, 0.1, 1.0]).setShape(ry.ST.ssBox, size=[0.06, 0.06, 0.06, 0.005])
    komo = ry.KOMO(C, 1, 1, 0, False)
    komo.addControlObjective([], 0, 1e-1)
    komo.addObjective([], ry.FS.positionDiff, ["l_gripper", "box"], ry.OT.eq, [1e1])
    solver = ry.NLP_Solver(komo.nlp(), verbose=0)
    solver.solve()
    r = solver.reportLagrangeGradients(komo.getFeatureNames())
    return {"keys": list(r), "types": [v["type"] for v in r.values()], "values": r}


def gen_nlp():
    problems = {}
    for name in CLOSED_FORM:
        p = ry.make_NLP_Problem(name)
        evals = []
        for x in POINTS:
            phi, J = p.evaluate(np.array(x))
            fh = p.getFHessian(np.array(x))
            evals.append({"x": x, "phi": phi.tolist(), "J": np.asarray(J).tolist(), "fhessian": np.asarray(fh).tolist()})
        problems[name] = {
            "types": [int(t) for t in p.getTypes()],
            "bounds": p.getBounds().tolist(),
            "dimension": p.getDimension(),
            "evals": evals,
        }

    def sqr_pot(x):
        y = np.array(x, dtype=float)
        y[0] -= 1.0
        return y, np.eye(y.size)

    f = ry.NLP_Factory()
    f.setDimension(3)
    f.setBounds([-2, -2, -2], [2, 2, 2])
    f.setTypes([ry.OT.sos] * 3)
    f.setEvalCallback(sqr_pot)
    x = [0.1, 0.2, 0.3]
    factory = {
        "x": x,
        "eval_scalar": [v if isinstance(v, float) else np.asarray(v).tolist() for v in f.eval_scalar(np.array(x))],
        "summarizeErrors": f.summarizeErrors(f.evaluate(np.array(x))[0]).tolist(),
        "bounds": f.getBounds().tolist(),
        "dimension": f.getDimension(),
    }
    s = ry.NLP_Solver(f, verbose=0)
    s.solve()
    factory["lagrange_default_names"] = list(s.reportLagrangeGradients())
    return {
        "description": "make_NLP_Problem's closed-form problems, NLP tooling outputs",
        "names": list(ry.get_NLP_Problem_names()),
        "options_defaults": ry.NLP_SolverOptions().dict(),
        "problems": problems,
        "factory": factory,
        "lagrange_ik": lagrange_ik(),
    }


def sqr_factory():
    def sqr_pot(x):
        y = np.array(x, dtype=float)
        y[0] -= 1.0
        return y, np.eye(y.size)

    f = ry.NLP_Factory()
    f.setDimension(3)
    f.setBounds([-2, -2, -2], [2, 2, 2])
    f.setTypes([ry.OT.sos] * 3)
    f.setEvalCallback(sqr_pot)
    return f


LAGRANGE_RUNS = 12


def lagrange_path():
    """komo_2_reporting's four-waypoint path (its cells 10, 11 and 13)."""
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    for name, pos in [("way1", [0.4, 0.2, 1.0]), ("way2", [0.4, 0.2, 1.4]), ("way3", [-0.4, 0.2, 1.0]), ("way4", [-0.4, 0.2, 1.4])]:
        C.addFrame(name).setShape(ry.ST.marker, [0.1]).setPosition(pos)
    komo = ry.KOMO(C, 4, 10, 2, False)
    komo.addControlObjective([], 0, 1e-1)
    komo.addControlObjective([], 2, 1e0)
    for k in range(1, 5):
        komo.addObjective([k], ry.FS.positionDiff, ["l_gripper", f"way{k}"], ry.OT.eq, [1e1])
    komo.addObjective([4], ry.FS.jointState, [], ry.OT.eq, [1e1], [], order=1)
    solver = ry.NLP_Solver(komo.nlp(), verbose=0)
    solver.solve()
    return solver.reportLagrangeGradients(komo.getFeatureNames())


def gen_nlp_tools():
    f = sqr_factory()
    reports = {"factory": {v: f.report(v) for v in (0, 1, 2)}}
    wedge = ry.make_NLP_Problem("Wedge")
    reports["Wedge"] = {v: wedge.report(v) for v in (0, 2)}
    reports["types"] = {n: ry.make_NLP_Problem(n).report(0) for n in CLOSED_FORM + ["square", "LinearProgram"]}
    s = ry.NLP_Solver(ry.make_NLP_Problem("Rosenbrock"), verbose=0)
    s.setInitialization(np.array([-1.0, 1.5]))
    r = s.solve()
    rosenbrock = {"x0": [-1.0, 1.5], "x": r.x.tolist(), "f": r.f, "evals": r.evals}
    s = ry.NLP_Solver(sqr_factory(), verbose=0)
    s.setTracing(True, True, True, True)
    r = s.solve()
    traces = {
        "evals": r.evals,
        "shapes": {n: list(np.asarray(getattr(s, n)()).shape) for n in
                   ["getTrace_x", "getTrace_errs", "getTrace_phi", "getTrace_J", "getTrace_best"]},
    }
    runs = [lagrange_ik()["values"] for _ in range(LAGRANGE_RUNS)]
    path_runs = [lagrange_path() for _ in range(4)]
    C = ry.Config()
    C.addFrame("box").setShape(ry.ST.box, [0.1, 0.2, 0.3]).setColor([0.3, 0.6, 0.9])
    C.addFrame("capsule").setShape(ry.ST.capsule, [0.2, 0.05]).setColor([1.0, 0.5, 0.0, 0.4])
    C.addFrame("nocolor").setShape(ry.ST.sphere, [0.1])
    C.addFrame("marker").setShape(ry.ST.marker, [0.1])
    mesh_colors = {n: np.asarray(C.getFrame(n).getMesh()[2]).tolist() for n in ["box", "capsule", "nocolor", "marker"]}
    return {
        "description": "NLP report texts, a Rosenbrock solve, trace shapes, getMesh colors, "
        f"reportLagrangeGradients of the IK over {LAGRANGE_RUNS} solves",
        "reports": reports,
        "rosenbrock": rosenbrock,
        "traces": traces,
        "lagrange_ik_runs": runs,
        "lagrange_path_runs": path_runs,
        "mesh_colors": mesh_colors,
    }


FORMATS_G = """world {}
table (world) { Q: [0 0 .6], shape: ssBox, size: [2 2 .1 .02], color: [.3 .3 .3], contact: 1, friction: .1 }
tilted (world) { Q: [.1 .2 .3 0.8 0 0 0.6], shape: box, size: [.1 .2 .3] }
base (table) { Q: "t(0 -.2 .05) d(90 0 0 1)", joint: rigid, multibody: true }
j1 (base) { joint: hingeZ, limits: [-2 2], q: 0, shape: capsule, size: [.2 .05], mass: 1 }
j2 (j1) { Q: [0 0 .2], joint: hingeY, limits: [-1 1], q: -.5, mass: .5, inertia: [.01 .001 0 .02 0 .03] }
finger (j2) { joint: transX, limits: [0 .04], q: .04, joint_active: false, mesh: <tetra.ply>, color: [1 1 1 1] }
obj (world) { X: [.5 .5 1], shape: sphere, size: [.05], mass: .2, contact: -2, logical: { object: true } }
spun (world) { Q: [0 0 0 0.6 0 0.8 0], shape: marker, size: [.1] }
finger2 (j2) { joint: transX, joint_scale: -1, limits: [0 .04], mimic: finger, shape: box, size: [.01 .02 .03] }
"""

TETRA_PLY = """ply
format ascii 1.0
element vertex 4
property float x
property float y
property float z
element face 4
property list uchar int vertex_indices
end_header
0 0 0
.02 0 0
0 .02 0
0 0 .02
3 0 2 1
3 0 1 3
3 0 3 2
3 1 2 3
"""


PHYSICS_SCENE = """import robotic as ry
C = ry.Config()
C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
C.addFrame("box").setShape(ry.ST.box, [.1, .1, .1]).setPosition([.3, .3, .8]).setMass(.2).setContact(1)
S = ry.Simulation(C, ry.SimulationEngine.physx, verbose=VERBOSE)
"""


def physics_log(verbose):
    """What robotic's physx engine reports building pandaSingle plus a box: its static
    and dynamic links (with their shapes), the multibody bases and the articulation
    joints, parsed from its log (printed by the C++ code to stdout, so in a child)."""
    import re
    import subprocess

    out = subprocess.run([sys.executable, "-c", PHYSICS_SCENE.replace("VERBOSE", str(verbose))],
                         capture_output=True, text=True, timeout=120).stdout
    links = {m[0]: {"kind": m[1], "shapes": m[2].split()}
             for m in re.findall(r"adding link '(\w+)' as (static|dynamic) with \d+ shapes \(([^)]*)\)", out)}
    return {
        "lines": len(out.splitlines()),
        "links": links,
        "bases": re.findall(r"adding multibody with base '(\w+)'", out),
        "articulation_joints": re.findall(r"list of articulation joints: \[([^]]*)\]", out)[0].split(", ") if verbose else [],
    }


SETMASS_PARAMS = """import robotic as ry
C = ry.Config()
C.addFrame("a").setShape(ry.ST.box, [.1, .1, .1]).setMass(1, [1, 0, 0, 0, 1, 0, 0, 0, 1])
print("== explicit inertia", flush=True)
ry.params_print()
C.addFrame("ball").setShape(ry.ST.sphere, [.2]).setMass(.1)
print("== default inertia", flush=True)
ry.params_print()
"""


def setmass_params():
    """robotic's params_print after setMass with an explicit tensor, then with a default
    inertia from the shape (printed by C++ to stdout, so in a child)."""
    import subprocess

    out = subprocess.run([sys.executable, "-c", SETMASS_PARAMS], capture_output=True, text=True, timeout=120).stdout
    explicit, default = out.split("== default inertia\n")
    return {"explicit": explicit.split("== explicit inertia\n")[1].splitlines(), "default": default.splitlines()}


def _mask_dir(obj, d):
    """`obj` with the recording's temporary directory `d` written as `<dir>` (the mesh
    file tokens robotic prints are absolute): no path of the recording machine is kept."""
    if isinstance(obj, str):
        return obj.replace(d, "<dir>")
    if isinstance(obj, list):
        return [_mask_dir(v, d) for v in obj]
    if isinstance(obj, dict):
        return {k: _mask_dir(v, d) for k, v in obj.items()}
    return obj


def gen_formats():
    with open("formats.g", "w") as f:
        f.write(FORMATS_G)
    with open("tetra.ply", "w") as f:
        f.write(TETRA_PLY)
    C = ry.Config()
    C.addFile(os.path.abspath("formats.g"))
    frames = {}
    for name in C.getFrameNames():
        fr = C.getFrame(name)
        frames[name] = {"getAttributes": fr.getAttributes(), "asDict": fr.asDict()}
    D = ry.Config()
    D.addFrame("plain").setPosition([1, 2, 3])
    D.addFrame("turned").setPosition([1, 2, 3]).setQuaternion([0.8, 0.6, 0, 0])
    D.addFrame("massive").setShape(ry.ST.box, [0.1, 0.2, 0.3]).setMass(2.0)
    D.addFrame("hinge", "plain").setJoint(ry.JT.hingeX).setShape(ry.ST.sphere, [0.1]).setContact(1)
    built = {name: {"getAttributes": D.getFrame(name).getAttributes(), "asDict": D.getFrame(name).asDict()}
             for name in D.getFrameNames()}
    return _mask_dir({
        "description": "getAttributes/asDict of the frames of g_text (with tetra.ply next to it) and of "
        "frames built by calls; JT's member order; compiled(); the directory of the files as <dir>",
        "g_text": FORMATS_G,
        "tetra_ply": TETRA_PLY,
        "frames": frames,
        "asYaml": C.asYaml(),
        "built": built,
        "jt_members": list(ry.JT.__members__),
        "physics_log": {"verbose0": physics_log(0), "verbose1": physics_log(1)},
        "setmass_params": setmass_params(),
        "compiled": ry.compiled(),
    }, os.getcwd())


def gen_names():
    out = {"": [n for n in dir(ry) if not n.startswith("_")]}
    for n in out[""]:
        o = getattr(ry, n)
        if isinstance(o, type):
            out[n] = [a for a in dir(o) if not a.startswith("_")]
    return {"description": "public names of the module and its classes (dir())", "dir": out}


def small_config():
    C = ry.Config()
    C.addFrame("a").setShape(ry.ST.box, [0.1, 0.2, 0.3]).setPosition([0, 0, 1]).setMass(1.0)
    C.addFrame("b", "a").setShape(ry.ST.sphere, [0.1]).setRelativePosition([0.1, 0, 0]).setJoint(ry.JT.hingeX)
    C.addFrame("c", "b").setShape(ry.ST.sphere, [0.1]).setRelativePosition([0.1, 0, 0]).setJoint(ry.JT.hingeY)
    return C


def gen_config_utils():
    C = small_config()
    out = {"asDict": C.asDict(), "asYaml": C.asYaml(), "asYaml_serial": C.asYaml(True)}
    for root in ["a", "b", "c"]:
        C.selectJointsBySubtree(C.getFrame(root))
        out[f"subtree_{root}"] = C.getJointNames()
    return out


SECTIONS = {
    "quaternion": gen_quaternion,
    "nlp": gen_nlp,
    "nlp_tools": gen_nlp_tools,
    "formats": gen_formats,
    "names": gen_names,
    "config_utils": gen_config_utils,
}


def main(argv):
    path = os.path.join(HERE, OUT)
    data = {}
    if argv and os.path.exists(path):
        with open(path) as f:
            data = json.load(f)
    data.update(G.header("smaller parts of robotic's API, by section", "see generate_api.py"))
    for name, fn in SECTIONS.items():
        if not argv or name in argv:
            data[name] = fn()
    G.write_json(OUT, data)


if __name__ == "__main__":
    main(sys.argv[1:])
