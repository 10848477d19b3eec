"""Frame and structure edits against robotic 0.4.2 (tests/reference/frame_edits.json, made
by tests/reference/generate_frame_edits.py, whose SCRIPT runs here on robotic_rs), plus
the checks the reference cannot give: world poses kept, inertias by the parallel-axis
rule, the URDF round trip, PLY files read back, clear errors."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest
import robotic_rs as ry

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "reference"))
import generate_frame_edits  # noqa: E402

with open(os.path.join(HERE, "..", "reference", "frame_edits.json")) as _f:
    REF = json.load(_f)["results"]


@pytest.fixture(scope="module")
def ours() -> dict:
    return generate_frame_edits.run(sys.executable, "robotic_rs")


def close_poses(a: dict, b: dict, tol: float = 1e-9) -> None:
    assert a.keys() == b.keys()
    for k in a:
        pa, pb = np.array(a[k]), np.array(b[k])
        # q and -q are the same rotation
        if np.dot(pa[3:], pb[3:]) < 0:
            pb[3:] *= -1
        assert np.abs(pa - pb).max() < tol, (k, pa, pb)


@pytest.mark.parametrize("key", ["makeRoot", "makeRoot_partBreak"])
def test_make_root_relinks_as_robotic_and_keeps_world_poses(ours: dict, key: str) -> None:
    o, r = ours[key], REF[key]
    close_poses(o["after"], o["before"])
    close_poses(o["after"], r["after"])
    assert o["parents"] == r["parents"]
    assert o["joints"] == r["joints"]
    assert o["types"] == r["types"]
    assert np.allclose(o["q"], r["q"], atol=1e-12)


def test_make_root_mirrors_limits_and_refuses_mimics() -> None:
    C = ry.Config()
    C.addFrame("a")
    C.addFrame("b", "a").setJoint(ry.JT.hingeZ, [-1.0, 2.0])
    C.addFrame("c", "b").setRelativePosition([0.3, 0, 0])
    C.setJointState([0.5])
    C.getFrame("c").makeRoot(False)
    # the joint moved to 'a' with the inverse coordinate; the same motions stay allowed
    assert C.getJointNames() == ["a"]
    assert np.allclose(C.getJointState(), [-0.5])
    assert np.allclose(C.getJointLimits().ravel(), [-2.0, 1.0])
    D = ry.Config()
    D.addFrame("a")
    D.addFrame("b", "a").setJoint(ry.JT.hingeX)
    D.addFrame("m", "a").setJoint(ry.JT.hingeX, mimic="b")
    D.addFrame("c", "b")
    with pytest.raises(RuntimeError, match="mimic"):
        D.getFrame("c").makeRoot(False)


def test_compound_inertia_is_the_parallel_axis_sum(ours: dict) -> None:
    o, r = ours["computeCompoundInertia"], REF["computeCompoundInertia"]
    assert o["mass"] == r["mass"] and o["child_mass"] == r["child_mass"] == 0
    assert o["moving_mass"] == r["moving_mass"]  # behind a joint: not collected
    assert np.allclose(o["com"], r["com"], atol=1e-15)
    # robotic's sphere inertia comes from a sphere mesh (1.6 % below the exact shell)
    assert np.allclose(o["inertia"], r["inertia"], atol=2e-4)
    # exactly the parallel-axis sum of the parts' own inertias
    C = ry.Config()
    b = C.addFrame("b").setShape(ry.ST.box, [0.2, 0.3, 0.4]).setMass(2.0)
    c = C.addFrame("c", "b").setRelativePosition([0.1, 0, 0]).setShape(ry.ST.sphere, [0.1]).setMass(1.0)
    c.setRelativeQuaternion([np.cos(0.3), np.sin(0.3), 0, 0])
    _, _, Ib = b.getInertia()
    _, _, Ic = c.getInertia()
    b.computeCompoundInertia()
    m, com, inertia = b.getInertia()
    assert m == 3.0 and np.allclose(com, [0.1 / 3, 0, 0])
    R = c.getRotationMatrix()

    def shift(mass: float, d: np.ndarray) -> np.ndarray:
        return mass * (d @ d * np.eye(3) - np.outer(d, d))

    expect = Ib + shift(2.0, -com) + R @ Ic @ R.T + shift(1.0, np.array([0.1, 0, 0]) - com)
    assert np.allclose(inertia, expect, atol=1e-15)
    assert c.getMass() == 0.0


def test_transform_to_diag_inertia(ours: dict) -> None:
    o, r = ours["transformToDiagInertia"], REF["transformToDiagInertia"]
    assert np.allclose(o["inertia"], r["inertia"], atol=1e-12)  # moments, largest first
    close_poses({"e": o["e_after"]}, {"e": r["e_before"]}, 1e-12)  # the child stays
    C = ry.Config()
    d = C.addFrame("d").setPosition([1, 0, 0])
    T0 = np.array([[1, 0.1, 0.2], [0.1, 2, 0], [0.2, 0, 3]])
    d.setMass(2.0, T0.ravel())
    C.addFrame("e", "d").setRelativePosition([0, 1, 0])
    t = d.transformToDiagInertia(False)
    assert t.shape == (7,)
    # the same body: R diag Rᵀ is the tensor before, in the old axes
    R = d.getRotationMatrix()
    _, com, D = d.getInertia()
    assert np.allclose(R @ D @ R.T, T0, atol=1e-12) and np.allclose(np.diag(np.diag(D)), D)
    assert np.isclose(np.linalg.det(R), 1.0)
    assert np.allclose(C.getFrame("e").getPosition(), [1, 1, 0])
    with pytest.raises(RuntimeError, match="shape"):
        C.addFrame("s").setShape(ry.ST.box, [1, 1, 1]).setMass(1.0, [1, 0.1, 0, 0.1, 2, 0, 0, 0, 3]).transformToDiagInertia(False)
    with pytest.raises(RuntimeError, match="no inertia"):
        C.addFrame("n").transformToDiagInertia(False)


def test_convex_mesh_lines_tensor_and_colors_as_robotic(ours: dict) -> None:
    for key in ["setConvexMesh", "setTensorShape", "getMeshColors"]:
        assert ours[key] == REF[key], key
    o, r = ours["setLines"], REF["setLines"]
    for k in ["type", "points", "segments", "colors", "one_color"]:
        assert o[k] == r[k], k


def test_implicit_surface_lies_on_the_level_set(ours: dict) -> None:
    o, r = ours["setImplicitSurface"], REF["setImplicitSurface"]
    assert o["type"] == r["type"] == int(ry.ST.mesh)
    h = 1.0 / 20  # the grid spacing: both interpolate within one cell
    assert abs(o["radius_min"] - r["radius_min"]) < 0.1 * h
    assert abs(o["radius_max"] - r["radius_max"]) < 0.1 * h
    assert np.allclose(o["lo"], r["lo"], atol=0.1 * h) and np.allclose(o["hi"], r["hi"], atol=0.1 * h)


def test_implicit_surface_blur_and_resample() -> None:
    n = 21
    x = np.linspace(-0.5, 0.5, n)
    X, Y, Z = np.meshgrid(x, x, x, indexing="ij")
    plane = (X - 0.1).astype(np.float32)  # linear: the box mean keeps it inside
    C = ry.Config()
    f = C.addFrame("p").setImplicitSurface(plane, [1.0, 1.0, 1.0], 2, 0.1)
    V = f.getMeshPoints()
    assert len(V) > 0 and np.allclose(V[:, 0], 0.1, atol=1e-5)
    tri = f.getMeshTriangles()
    assert tri.shape[1] == 3 and tri.max() < len(V)


def test_data_shapes_refuse_bad_input() -> None:
    C = ry.Config()
    f = C.addFrame("f")
    with pytest.raises(ValueError, match="even number"):
        f.setLines(np.zeros((3, 3)))
    with pytest.raises(ValueError, match="colors"):
        f.setLines(np.zeros((4, 3)), np.zeros((3, 3)))
    with pytest.raises(ValueError, match="3-D array"):
        f.setTensorShape(np.zeros((4, 3)), [1, 1, 1])
    with pytest.raises(ValueError, match="box size"):
        f.setImplicitSurface(np.zeros((2, 2, 2)), [1, 1], 0)
    with pytest.raises(ValueError, match="finite"):
        f.setImplicitSurface(np.full((2, 2, 2), np.nan), [1, 1, 1], 0)
    with pytest.raises(ValueError, match="points"):
        f.setConvexMesh(np.zeros((0, 3)))
    with pytest.raises(ValueError, match="bytes"):
        f.setConvexMesh(np.eye(3), [300, 0, 0])
    # a connected line repeats the inner vertices
    f.setLines(np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0]]), [0, 0, 255], True)
    assert f.getMeshPoints().shape == (4, 3) and f.getMeshTriangles().tolist() == [[0, 1], [2, 3]]


def test_process_inertias_by_surface_density(ours: dict) -> None:
    o, r = ours["processInertias"], REF["processInertias"]
    assert {k for k, v in o.items() if v} == {k for k, v in r.items() if v} == {"arm"}
    m, com, inertia = o["arm"]
    rm, rcom, rI = r["arm"]
    # robotic measures the cylinder on its mesh: 0.3 % less surface
    assert abs(m - rm) < 0.005 * rm
    assert np.allclose(com, rcom, atol=5e-4) and np.allclose(inertia, rI, rtol=0.01, atol=1e-6)
    # 5 kg/m² of surface: the box 0.18 m², the cylinder 2πrh + 2πr²
    assert np.isclose(m, 5 * (0.18 + 2 * np.pi * 0.05 * 0.2 + 2 * np.pi * 0.05**2))


def test_process_inertias_diagonalizes_link_frames() -> None:
    C = ry.Config()
    C.addFrame("base")
    arm = C.addFrame("arm", "base").setJoint(ry.JT.free)
    C.addFrame("arm_box", "arm").setRelativePosition([0.2, 0.1, 0]).setShape(ry.ST.box, [0.4, 0.1, 0.1])
    C.addFrame("tip", "arm").setRelativePosition([0.4, 0, 0]).setRelativeQuaternion([np.cos(0.2), 0, 0, np.sin(0.2)])
    before = {f.name: f.getPose() for f in C.getFrames() if f.name != "arm"}
    C.processInertias(True, True)
    _, com, inertia = arm.getInertia()
    assert np.allclose(com, 0) and np.allclose(inertia, np.diag(np.diag(inertia)))
    assert np.allclose(arm.getPosition(), [0.2, 0.1, 0], atol=1e-12)
    for f in C.getFrames():
        if f.name in before:
            assert np.allclose(f.getPose(), before[f.name], atol=1e-12) or np.allclose(f.getPose()[3:], -before[f.name][3:])


def test_process_structure_as_robotic(ours: dict) -> None:
    o, r = ours["processStructure"], REF["processStructure"]
    assert o["parents"] == r["parents"]
    assert o["types"] == r["types"] and o["shapes"] == r["shapes"]
    close_poses(o["after"], r["after"])
    close_poses(o["after"], {k: o["before"][k] for k in o["after"]})


def urdf_roundtrip_config() -> ry.Config:
    C = ry.Config()
    C.addFrame("base").setPosition([0.1, 0.2, 0.3]).setShape(ry.ST.box, [0.3, 0.3, 0.1]).setColor([1, 0, 0])
    C.addFrame("j1_origin", "base").setRelativePosition([0, 0, 0.1]).setRelativeQuaternion([np.cos(0.3), 0, np.sin(0.3), 0])
    C.addFrame("j1", "j1_origin").setJoint(ry.JT.hingeZ, [-2.0, 2.0])
    C.addFrame("l1", "j1").setRelativePosition([0.2, 0, 0]).setShape(ry.ST.capsule, [0.3, 0.05]).setMass(1.0)
    C.addFrame("j2", "l1").setJoint(ry.JT.hingeX, [-1.0, 1.0], scale=-1.0)
    C.addFrame("j3", "j2").setJoint(ry.JT.transY, [0.0, 0.3])
    C.addFrame("j4", "j3").setJoint(ry.JT.hinge, axis=[1, 1, 0])
    C.addFrame("mim", "j3").setJoint(ry.JT.hingeY, mimic="j1")
    C.addFrame("tool", "j4").setRelativePosition([0, 0, 0.1]).setShape(ry.ST.sphere, [0.02]).setContact(1)
    C.addFrame("fixed", "tool").setJoint(ry.JT.rigid).setRelativePosition([0.05, 0, 0.1])
    C.addFrame("off", "fixed").setJoint(ry.JT.hingeZ).setJointState([0.7])
    C.selectJoints(["off"], True)
    return C


def test_write_urdf_reloads_to_the_same_forward_kinematics(tmp_path) -> None:
    C = urdf_roundtrip_config()
    path = tmp_path / "robot.urdf"
    path.write_text(C.writeURDF())
    D = ry.Config()
    D.addFile(str(path))
    links = ["base", "j1", "j2", "j3", "j4", "mim", "fixed", "off"]
    rng = np.random.default_rng(3)
    assert C.getJointDimension() == D.getJointDimension() == 4
    assert D.getJointNames() == C.getJointNames()
    lo, hi = C.getJointLimits()
    assert np.allclose(D.getJointLimits(), C.getJointLimits())
    for _ in range(5):
        free = hi < lo  # no limits: RAI reports lo = 0, hi = -1
        q = rng.uniform(np.where(free, -2, lo), np.where(free, 2, hi))
        C.setJointState(q)
        D.setJointState(q)
        for n in links:
            # the URDF link of joint frame n is n_link (exact; the joint frame itself may
            # be turned when the import aligns a mimic's axis with its source's)
            link = D.getFrame(n + "_link", False)
            a = C.getFrame(n).getPose()
            b = (link if link is not None else D.getFrame(n)).getPose()
            assert np.allclose(a[:3], b[:3], atol=1e-9), n
            assert abs(abs(a[3:] @ b[3:]) - 1) < 1e-9, n
    assert np.isclose(D.getFrame("j1_link").getMass(), 1.0)


def test_write_urdf_refuses_what_urdf_cannot_say() -> None:
    C = ry.Config()
    C.addFrame("a")
    C.addFrame("b", "a").setJoint(ry.JT.transXY)
    with pytest.raises(RuntimeError, match="transXY"):
        C.writeURDF()


def test_write_mesh_and_meshes_give_readable_ply(tmp_path) -> None:
    C = ry.Config()
    C.addFile(ry.raiPath("panda/panda.g"))
    C.addFrame("box").setShape(ry.ST.box, [0.1, 0.2, 0.3]).setPosition([1, 0, 0])
    C.writeMesh(str(tmp_path / "all.ply"))
    D = ry.Config()
    whole = D.addFrame("all").setMeshFile(str(tmp_path / "all.ply"))
    V = whole.getMeshPoints()
    # the box's corners are in there, in world coordinates
    assert np.isclose(V[:, 0].max(), 1.05, atol=1e-6)
    before = {f.name: (f.getMeshPoints(), f.getPose()) for f in C.getFrames() if f.getMeshPoints().size and f.getShapeType() == ry.ST.mesh}
    C.writeMeshes(str(tmp_path / "meshes") + "/")
    files = sorted(os.listdir(tmp_path / "meshes"))
    assert files and all(f.endswith(".ply") for f in files)
    text = C.write()
    assert "meshes/" in text
    (tmp_path / "scene.g").write_text(text)
    E = ry.Config()
    E.addFile(str(tmp_path / "scene.g"))
    for name, (pts, pose) in before.items():
        f = E.getFrame(name)
        assert np.allclose(f.getMeshPoints(), pts, atol=1e-6), name
        assert np.allclose(f.getPose(), pose, atol=1e-9), name


def test_the_rendering_tutorial_cell_runs() -> None:
    code = """
import robotic_rs as ry
import numpy as np
X = np.random.rand(3,3,3)
Y = np.random.rand(30,30,30)
Z = np.random.rand(100,3)
col = 255.*np.random.rand(100,3)
C = ry.Config()
C.addFrame('mesh') .setMeshFile(ry.raiPath('g1/meshes/head_link.h5')) .setPosition([0,0,.7])
C.addFrame('tensor') .setTensorShape(0.01*X, [1.,1.,1.]) .setPosition([0,0,.5])
C.addFrame('implicit') .setImplicitSurface(Y-0.5, [1.,1.,1.], 8) .setPosition([1,0,.5])
C.addFrame('lines') .setLines(Z-.5, col) .setPosition([-1,0,.5])
C.addFrame('points') .setPointCloud(Z-.5, col) .setPosition([-1,0,.5])
C.view()
print(len(C.getFrame('implicit').getMeshTriangles()) > 0, C.getFrame('lines').getMeshColors().shape)
"""
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, env={**os.environ, "RY_VIEWER": "off"})
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().splitlines()[-1] == "True (100, 3)"


def test_write_urdf_round_trip_of_the_panda_scene(tmp_path) -> None:
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    path = tmp_path / "panda.urdf"
    path.write_text(C.writeURDF())
    D = ry.Config()
    D.addFile(str(path))
    assert D.getJointNames() == C.getJointNames()
    q = C.getJointState() + 0.1
    C.setJointState(q)
    D.setJointState(q)
    for f in C.getFrames():
        if f.getParent() is None or f.getJointType() != ry.JT.none:
            link = D.getFrame(f.name + "_link", False)
            g = link if link is not None else D.getFrame(f.name)
            assert np.allclose(g.getPosition(), f.getPosition(), atol=1e-9), f.name


def test_the_viewer_draws_lines_as_segments_and_skips_tensors() -> None:
    from robotic_rs import _native, _viewer

    C = ry.Config()
    Z = np.arange(12, dtype=float).reshape(4, 3)
    C.addFrame("lines").setLines(Z, np.full((4, 3), 200))
    C.addFrame("red").setLines(Z, [255, 0, 0])
    C.addFrame("tensor").setTensorShape(np.zeros((2, 2, 2)), [1, 1, 1])
    _, frames = _native._view_frames(C)
    geo = [_viewer.shape_geometry(C, i, f[3]) for i, f in enumerate(frames)]
    kind, segments, colors = geo[0]
    assert kind == "lines" and segments.shape == (2, 2, 3) and np.allclose(segments.reshape(-1, 3), Z)
    assert np.asarray(colors).shape == (2, 2, 3) and np.all(np.asarray(colors) == 200)
    assert geo[1][0] == "lines" and tuple(geo[1][2]) == (255, 0, 0)
    assert geo[2] is None


def test_joint_sample_std_dev_scales_set_random() -> None:
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    C.getFrame("l_panda_joint2").setJointSampleStdDev(0.1)
    q0 = C.getJointState()
    np.random.seed(5)
    D = []
    for _ in range(400):
        C.setJointState(q0)
        C.setRandom()
        D.append(C.getJointState() - q0)
    std = np.std(D, axis=0)
    # robotic over 300 draws: 0.0878 for this joint, 0.0097-0.0103 for the others
    assert abs(std[1] - 0.1) < 0.012 and np.all(np.abs(np.delete(std, 1) - 0.01) < 0.0015), std
    # kept by write() and read back
    text = C.write()
    assert "sampleSdv: 0.1" in text
    E = ry.Config()
    E.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    with pytest.raises(RuntimeError, match="needs a joint"):
        E.getFrame("l_gripper").setJointSampleStdDev(0.1)
    with pytest.raises(ValueError, match=">= 0"):
        E.getFrame("l_panda_joint2").setJointSampleStdDev(-1.0)
