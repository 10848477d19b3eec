"""URDF import from Python: `C.addFile("robot.urdf")`, the `ry-urdf2g` converter, the
shipped Panda meshes, and a UR5 from the `example-robot-data` package checked against
Pinocchio (`pin`) and against forward kinematics composed here from the URDF's numbers.

The fixture tests/fixtures/urdf/all_joints.urdf holds every joint type, mimic joints and
each mesh format. Forward kinematics "by hand" reads the URDF with ElementTree and
composes origin (xyz, rpy) and joint motion with numpy, independently of the loader.
"""

from __future__ import annotations

import importlib.metadata
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
import robotic_rs as ry
from conftest import FIXTURES_DIR, assert_close, get_frame
from robotic_rs import _cli

ALL_JOINTS = FIXTURES_DIR / "urdf" / "all_joints.urdf"
UR5 = "robots/ur_description/urdf/ur5_robot.urdf"
UR5_LINKS = ["base_link", "shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link", "wrist_2_link", "wrist_3_link", "ee_link"]


# ---------------------------------------------------------------- FK from the URDF text


def rot_rpy(r: float, p: float, y: float) -> np.ndarray:
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry_ = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry_ @ rx


def rot_axis(axis: np.ndarray, a: float) -> np.ndarray:
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(a) * k + (1 - np.cos(a)) * k @ k


def transform(R: np.ndarray, t: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    return T


def urdf_fk(path: Path, values: dict[str, float]) -> dict[str, np.ndarray]:
    """World transforms (4×4) of every link for 1-dof joint values (mimics from their source)."""
    root = ET.parse(path).getroot()
    joints = root.findall("joint")
    child_links = {j.find("child").get("link") for j in joints}
    world = {link.get("name"): np.eye(4) for link in root.findall("link") if link.get("name") not in child_links}
    while len(world) < len(root.findall("link")):
        for j in joints:
            parent, child = j.find("parent").get("link"), j.find("child").get("link")
            if child in world or parent not in world:
                continue
            o = j.find("origin")
            xyz = np.array((o.get("xyz", "0 0 0") if o is not None else "0 0 0").split(), float)
            rpy = np.array((o.get("rpy", "0 0 0") if o is not None else "0 0 0").split(), float)
            a = j.find("axis")
            axis = np.array((a.get("xyz") if a is not None else "1 0 0").split(), float)
            axis /= np.linalg.norm(axis)
            m = j.find("mimic")
            if m is not None:
                v = float(m.get("multiplier", "1")) * values[m.get("joint")] + float(m.get("offset", "0"))
            else:
                v = values.get(j.get("name"), 0.0)
            kind = j.get("type")
            if kind in ("revolute", "continuous"):
                motion = transform(rot_axis(axis, v), np.zeros(3))
            elif kind == "prismatic":
                motion = transform(np.eye(3), axis * v)
            else:
                # fixed; planar and floating joints are only evaluated at zero coordinates
                assert kind in ("fixed", "planar", "floating"), kind
                motion = np.eye(4)
            world[child] = world[parent] @ transform(rot_rpy(*rpy), xyz) @ motion
    return world


def example_robot_data() -> Path:
    """The share folder of the installed example-robot-data, or skip."""
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        pytest.skip("example-robot-data is not installed (pip install example-robot-data)")
    share = Path(str(dist.locate_file("cmeel.prefix/share/example-robot-data")))
    if not (share / UR5).is_file():
        pytest.skip(f"example-robot-data {dist.version} has no {UR5}")
    return share


# ---------------------------------------------------------------- the fixture


def test_addfile_picks_urdf_by_extension() -> None:
    C = ry.Config()
    first = C.addFile(str(ALL_JOINTS))
    assert first is not None and first.name == "base_link"
    names = C.getFrameNames()
    for n in ["base_link", "j_rev_origin", "j_rev", "l_rev", "j_fixed", "l_fixed", "l_mimic", "l_float"]:
        assert n in names
    assert C.getJointNames()[:7] == ["j_rev", "j_cont", "j_pri", "j_pri_skew", "j_rev_skew", "j_mimic", "j_mimic_pri"]
    assert C.getJointDimension() == 15
    assert get_frame(C, "j_rev").getJointType() == ry.JT.hingeZ
    assert get_frame(C, "j_planar").getJointType() == ry.JT.transXYPhi
    assert get_frame(C, "j_float").getJointType() == ry.JT.free
    assert_close(C.getJointLimits()[:, 0], [-1.5, 1.5], 0.0, "j_rev limits")


def test_fixture_fk_matches_the_urdf_by_hand() -> None:
    C = ry.Config()
    C.addFile(str(ALL_JOINTS))
    rng = np.random.default_rng(5)
    one_dof = ["j_rev", "j_cont", "j_pri", "j_pri_skew", "j_rev_skew"]
    for k in range(20):
        v = rng.uniform(-1, 1, size=len(one_dof))
        # planar and floating joints stay at their zero (identity) coordinates here
        q = np.concatenate([v, [0, 0, 0], [0, 0, 0, 1, 0, 0, 0]])
        C.setJointState(q)
        expected = urdf_fk(ALL_JOINTS, dict(zip(one_dof, v, strict=True)))
        for link, T in expected.items():
            assert_close(get_frame(C, link).getTransform(), T, 1e-12, f"sample {k}: {link}")


def test_fixture_shapes_and_each_mesh_format() -> None:
    C = ry.Config()
    C.addFile(str(ALL_JOINTS))
    assert get_frame(C, "base_link_vis0").getShapeType() == ry.ST.box
    assert_close(get_frame(C, "base_link_vis0").getColor(), [0, 0, 1, 1], 0.0, "named material")
    assert_close(get_frame(C, "l_rev_vis0").getSize(), [0.4, 0.04], 0.0, "cylinder [length, radius]")
    assert get_frame(C, "l_rev_coll0").getShapeType() == ry.ST.capsule
    # Unit cubes in every format, scaled by the URDF; the DAE one is in cm and lifted 50 cm.
    for frame, fmt, scale, center in [
        ("l_pri_vis0", "ascii STL", [0.1, 0.2, 0.3], [0, 0, 0]),
        ("l_pri_skew_vis0", "binary STL", [0.05] * 3, [0, 0, 0]),
        ("l_rev_skew_vis0", "OBJ", [0.1] * 3, [0, 0, 0]),
        ("l_fixed_vis0", "PLY", [0.02] * 3, [0, 0, 0]),
        ("l_mimic_vis0", "DAE", [0.1] * 3, [0, 0, 0.05]),
    ]:
        f = get_frame(C, frame)
        assert f.getShapeType() == ry.ST.mesh, fmt
        V, T = f.getMeshPoints(), f.getMeshTriangles()
        assert V.shape == (8, 3) and T.shape == (12, 3), fmt
        assert_close(V.max(0) - V.min(0), scale, 1e-7, f"{fmt}: extent")
        assert_close((V.max(0) + V.min(0)) / 2, center, 1e-7, f"{fmt}: center")


def test_round_trip_urdf_to_g_to_config(tmp_path: Path) -> None:
    out = tmp_path / "robot.g"
    assert _cli.ry_urdf2g([str(ALL_JOINTS), "-o", str(out)]) == 0
    A, B = ry.Config(), ry.Config()
    A.addFile(str(ALL_JOINTS))
    B.addFile(str(out))
    assert B.getFrameNames() == A.getFrameNames()
    assert B.getJointNames() == A.getJointNames()
    assert_close(B.getJointLimits(), A.getJointLimits(), 0.0, "limits")
    q = np.random.default_rng(1).uniform(-0.5, 0.5, A.getJointDimension())
    A.setJointState(q)
    B.setJointState(q)
    assert_close(B.getFrameState(), A.getFrameState(), 1e-12, "frame state")
    for fa, fb in zip(A.getFrames(), B.getFrames(), strict=True):
        assert fb.getShapeType() == fa.getShapeType(), fa.name
        if fa.getShapeType() == ry.ST.mesh:
            assert_close(fb.getMeshPoints(), fa.getMeshPoints(), 0.0, fa.name)


def test_cli_writes_next_to_the_urdf_and_reports_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.urdf"
    bad.write_text('<robot name="r">\n<link name="a"/>\n<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>\n</robot>\n')
    assert _cli.ry_urdf2g([str(bad)]) == 1
    err = capsys.readouterr().err
    assert "bad.urdf:3" in err and "child link 'b'" in err
    assert not (tmp_path / "bad.g").exists()
    good = tmp_path / "one.urdf"
    good.write_text('<robot name="r"><link name="a"><visual><geometry><sphere radius="0.5"/></geometry></visual></link></robot>')
    assert _cli.ry_urdf2g([str(good)]) == 0
    C = ry.Config()
    C.addFile(str(tmp_path / "one.g"))
    assert C.getFrameNames() == ["a", "a_vis0"]


def test_errors_name_file_and_element(tmp_path: Path) -> None:
    p = tmp_path / "missing.urdf"
    p.write_text('<robot name="r">\n<link name="a">\n<visual><geometry><mesh filename="package://nowhere/m.stl"/></geometry></visual>\n</link>\n</robot>\n')
    C = ry.Config()
    with pytest.raises(ry.ParseError, match=r"missing\.urdf:3.*<link name=\"a\"> <visual> 0.*package 'nowhere' not found"):
        C.addFile(str(p))
    assert C.getFrameDimension() == 0
    broken = tmp_path / "broken.urdf"
    broken.write_text('<robot name="r"><link name="a">')
    with pytest.raises(ry.ParseError, match=r"broken\.urdf.*not a valid URDF"):
        C.addFile(str(broken))


def test_package_path_from_the_command_line(tmp_path: Path) -> None:
    # The URDF lives away from its package: only -p finds it.
    urdf = tmp_path / "away.urdf"
    urdf.write_text(
        '<robot name="r"><link name="a"><visual><geometry>'
        '<mesh filename="package://fixture_pkg/meshes/cube.obj"/></geometry></visual></link></robot>'
    )
    assert _cli.ry_urdf2g([str(urdf), "-o", str(tmp_path / "away.g"), "-p", str(FIXTURES_DIR / "urdf")]) == 0
    C = ry.Config()
    C.addFile(str(tmp_path / "away.g"))
    assert get_frame(C, "a_vis0").getMeshPoints().shape == (8, 3)


# ---------------------------------------------------------------- the shipped Panda meshes


def test_shipped_panda_meshes() -> None:
    mesh_dir = Path(ry.raiPath("panda/meshes"))
    files = sorted(p.name for p in mesh_dir.iterdir())
    assert "LICENSE" in files and "NOTICE" in files
    assert "Apache License" in (mesh_dir / "LICENSE").read_text()
    assert "example-robot-data" in (mesh_dir / "NOTICE").read_text()
    model_bytes = sum(p.stat().st_size for p in Path(ry.raiPath("panda")).rglob("*") if p.is_file())
    assert model_bytes < 3_000_000, f"the Panda model takes {model_bytes} bytes"
    C = ry.Config()
    t0 = time.perf_counter()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    load_s = time.perf_counter() - t0
    for frame, mesh in [("l_panda_link0", "link0"), ("l_panda_joint1", "link1"), ("l_panda_joint4", "link4"), ("l_panda_hand_joint", "hand"), ("l_panda_finger_joint1", "finger"), ("l_panda_rightfinger_0", "finger")]:
        f = get_frame(C, frame)
        assert f.getShapeType() == ry.ST.mesh, frame
        assert len(f.getMeshTriangles()) > 500, f"{frame} ({mesh}.ply)"
    # link1 hangs below joint 1 (the 0.333 m column): its mesh spans z in about [-0.19, 0.06].
    V = get_frame(C, "l_panda_joint1").getMeshPoints()
    assert -0.2 < V[:, 2].min() < -0.18 and 0.05 < V[:, 2].max() < 0.06
    # Display only: collisions stay on the capsules, no mesh frame is in a collidable pair.
    mesh_frames = {f.name for f in C.getFrames() if f.getShapeType() == ry.ST.mesh}
    assert len(mesh_frames) == 11
    assert not mesh_frames & set(C.getCollidablePairs())
    assert load_s < 5.0, "a generous bound (debug builds); the benchmark target is in benches/"


# ---------------------------------------------------------------- a UR5 from a registry package


def ur5_config(share: Path) -> ry.Config:
    C = ry.Config()
    C.addFile(str(share / UR5))
    assert C.getJointNames() == ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"]
    return C


def test_ur5_fk_matches_the_urdf_by_hand() -> None:
    share = example_robot_data()
    C = ur5_config(share)
    assert get_frame(C, "base_link_vis0").getShapeType() == ry.ST.mesh
    assert len(get_frame(C, "forearm_link_vis0").getMeshTriangles()) > 1000
    rng = np.random.default_rng(3)
    for k in range(20):
        q = rng.uniform(-np.pi, np.pi, 6)
        C.setJointState(q)
        expected = urdf_fk(share / UR5, dict(zip(C.getJointNames(), q, strict=True)))
        for link in UR5_LINKS:
            assert_close(get_frame(C, link).getTransform(), expected[link], 1e-9, f"sample {k}: {link}")


def test_ur5_fk_matches_pinocchio() -> None:
    pin = pytest.importorskip("pinocchio")
    share = example_robot_data()
    C = ur5_config(share)
    model = pin.buildModelFromUrdf(str(share / UR5))
    data = model.createData()
    assert [model.names[i] for i in range(1, model.njoints)] == C.getJointNames()
    rng = np.random.default_rng(4)
    for k in range(50):
        q = rng.uniform(-np.pi, np.pi, 6)
        C.setJointState(q)
        pin.framesForwardKinematics(model, data, q)
        for link in UR5_LINKS:
            M = data.oMf[model.getFrameId(link)]
            T = get_frame(C, link).getTransform()
            assert_close(T[:3, :3], M.rotation, 1e-9, f"sample {k}: {link} rotation")
            assert_close(T[:3, 3], M.translation, 1e-9, f"sample {k}: {link} translation")


def test_panda_mesh_frames_are_franka_link_frames() -> None:
    # The frames of panda.g that carry the meshes against the link frames of Franka's own
    # URDF (as example-robot-data ships it, loaded by the importer checked above).
    share = example_robot_data()
    urdf = share / "robots/panda_description/urdf/panda.urdf"
    if not urdf.is_file():
        pytest.skip("example-robot-data has no panda_description")
    G, U = ry.Config(), ry.Config()
    G.addFile(ry.raiPath("panda/panda.g"))
    U.addFile(str(urdf))
    pairs = [("panda_link0", "panda_link0"), *[(f"panda_joint{i}", f"panda_link{i}") for i in range(1, 8)]]
    pairs += [("panda_hand_joint", "panda_hand"), ("panda_finger_joint1", "panda_leftfinger"), ("panda_rightfinger_0", "panda_rightfinger_vis0")]
    rng = np.random.default_rng(6)
    lo, hi = G.getJointLimits()
    for k in range(10):
        q = rng.uniform(lo, hi)
        G.setJointState(q)
        U.setJointState(np.concatenate([q, [0.04]]))  # the .g finger joint is inactive at 0.04
        for g, u in pairs:
            assert_close(get_frame(G, g).getTransform(), get_frame(U, u).getTransform(), 1e-9, f"sample {k}: {g} vs {u}")
        # Same mesh file content: the shipped link mesh spans the Franka link mesh's box.
        Vg = get_frame(G, "panda_joint5").getMeshPoints()
        Vu = get_frame(U, "panda_link5_vis0").getMeshPoints()
        assert_close(Vg.min(0), Vu.min(0), 2e-3, "link5 mesh box min")
        assert_close(Vg.max(0), Vu.max(0), 2e-3, "link5 mesh box max")
