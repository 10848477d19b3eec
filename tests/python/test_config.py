"""`Config`: building, loading, lookup, the joint vector, frame state, editing, export.

Expected values are the verified numbers of behaviour.md §K and behaviour.md §A (recorded from
robotic 0.4.2) or closed-form consequences of the conventions there.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
import robotic_rs as ry
from conftest import assert_close, get_frame, load_file, load_model, parent_name

PANDA_Q_HOME = [0, -0.5, 0, -2, 0, 2, -0.5]
PANDA_LO = [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, 0.5, -2.8973]
PANDA_HI = [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3, 2.8973]


# ------------------------------------------------------------------ building


def test_empty_config() -> None:
    C = ry.Config()
    assert isinstance(C, ry.Config)
    assert C.getFrameDimension() == 0
    assert C.getJointDimension() == 0
    assert C.getFrameNames() == []
    assert C.getFrames() == []
    assert C.getJointNames() == []
    assert C.getJointState().shape == (0,)
    assert C.getFrameState().shape == (0, 7)
    assert C.getJointLimits().shape == (2, 0)


def test_add_frame_starts_at_parent_pose() -> None:
    C = ry.Config()
    p = C.addFrame("p").setPosition([1, 2, 3]).setQuaternion([1, 0, 0, 1])
    c = C.addFrame("c", "p")
    assert c.getParent() == p
    assert_close(c.getRelativePose(), [0, 0, 0, 1, 0, 0, 0], 0.0, "Q = identity")
    assert_close(c.getPose(), p.getPose(), 1e-15, "X = parent X")
    assert C.getFrameNames() == ["p", "c"]
    assert [f.ID for f in C.getFrames()] == [0, 1]


def test_add_frame_args_are_g_attributes() -> None:
    C = ry.Config()
    C.addFrame("world")
    x = C.addFrame("x", "world", "shape: box, size: [.1 .2 .3], Q: [1 2 3], mass: .5, myvalue: 7")
    assert x.getShapeType() == ry.ST.box
    assert_close(x.getSize(), [0.1, 0.2, 0.3], 0.0)
    assert_close(x.getPosition(), [1, 2, 3], 0.0)
    assert x.getMass() == 0.5
    assert x.getAttributes()["myvalue"] == 7.0


def test_add_frame_existing_name_returns_existing(capfd: pytest.CaptureFixture[str]) -> None:
    C = ry.Config()
    a = C.addFrame("a").setPosition([1, 0, 0])
    again = C.addFrame("a")
    assert again == a
    assert C.getFrameDimension() == 1
    assert "'a'" in capfd.readouterr().err


def test_add_frame_unknown_parent_raises_naming_it() -> None:
    # RAI warns and makes a root; robotic_rs refuses a name it cannot resolve.
    C = ry.Config()
    with pytest.raises(ry.FrameNotFoundError, match="'nope'"):
        C.addFrame("c", "nope")
    assert C.getFrameNames() == []


def test_add_file_returns_first_frame_and_keeps_file_order() -> None:
    C = ry.Config()
    first = C.addFile(ry.raiPath("panda/panda.g"))
    assert first is not None and first.name == "panda_base" and first.ID == 0
    # behaviour.md §K4: 37 frames, joint frames at IDs 3, 5, ..., 15.
    assert C.getFrameDimension() == 37
    assert C.getJointIDs() == [3, 5, 7, 9, 11, 13, 15]
    assert [f.name for f in C.getJoints()] == [f"panda_joint{i}" for i in range(1, 8)]
    second = C.addFile(ry.raiPath("panda/panda.g"), "R_")
    assert second is not None and second.name == "R_panda_base" and second.ID == 37
    assert C.getFrameDimension() == 74 and C.getJointDimension() == 14


def test_add_file_without_frames_returns_none(tmp_path: Path) -> None:
    p = tmp_path / "empty.g"
    p.write_text("# nothing here\n")
    C = ry.Config()
    assert C.addFile(str(p)) is None
    assert C.getFrameDimension() == 0


def test_add_file_accepts_pathlike_and_dotdot_paths() -> None:
    # The tutorial's spelling: raiPath('../rai-robotModels/scenarios/pandaSingle.g').
    C = ry.Config()
    C.addFile(ry.raiPath("../rai-robotModels/scenarios/pandaSingle.g"))
    assert C.getFrameDimension() == 42 and C.getJointDimension() == 7
    C2 = ry.Config()
    C2.addFile(Path(ry.raiPath("scenarios/pandaSingle.g")))
    assert C2.getFrameNames() == C.getFrameNames()


def test_add_file_name_prefix_is_consistent() -> None:
    # behaviour.md §G3.2: the prefix applies to every node and to mimic references.
    C = load_model("panda/panda.g", "L_")
    assert all(n.startswith("L_") for n in C.getFrameNames())
    assert parent_name(get_frame(C, "L_panda_link0")) == "L_panda_base"
    assert get_frame(C, "L_panda_finger_joint2").asDict()["mimic"] == "L_panda_finger_joint1"
    assert C.getJointNames() == [f"L_panda_joint{i}" for i in range(1, 8)]


def test_raipath_is_plain_concatenation() -> None:
    base = ry.raiPath("")
    assert base.endswith("/") and Path(base).is_dir()
    assert ry.raiPath("panda/panda.g") == base + "panda/panda.g"
    assert Path(ry.raiPath("panda/panda.g")).is_file()


def test_module_info_functions() -> None:
    assert ry.version() == ry.__version__
    assert ry.compiled().startswith("compile time: ")  # robotic's form (test_output_formats)


def test_set_rai_path(tmp_path: Path) -> None:
    old = ry.raiPath("")
    try:
        ry.setRaiPath(str(tmp_path))
        assert ry.raiPath("x.g") == str(tmp_path) + "/x.g"
    finally:
        ry.setRaiPath(old)
    assert ry.raiPath("") == old


def test_rai_path_in_file_names_and_g_tokens(tmp_path: Path) -> None:
    C = ry.Config()
    C.addFile("$RAI_PATH/scenarios/pandaSingle.g")
    D = ry.Config()
    D.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    assert C.getFrameNames() == D.getFrameNames()
    assert np.allclose(C.getFrameState(), D.getFrameState())
    assert ry.rai_path == ry.raiPath("").rstrip("/")
    # in .g files: Include and mesh tokens
    scene = tmp_path / "scene.g"
    scene.write_text("Include: <$RAI_PATH/panda/panda.g>\nbox: { shape: ssBox, size: [.1, .1, .1, .01] }\n")
    E = ry.Config()
    E.addFile(str(scene))
    assert "panda_link0" in E.getFrameNames() and "box" in E.getFrameNames()
    # a missing model names the expanded path
    with pytest.raises(Exception, match="rai-robotModels/no/such.g"):
        ry.Config().addFile("$RAI_PATH/no/such.g")


def test_set_rai_path_moves_rai_path_only(tmp_path: Path) -> None:
    # as robotic: setRaiPath redirects raiPath(), `$RAI_PATH` keeps the package's models
    old = ry.raiPath("")
    (tmp_path / "scenarios").mkdir()
    (tmp_path / "scenarios" / "pandaSingle.g").write_text("only: { shape: marker, size: [.1] }\n")
    try:
        ry.setRaiPath(str(tmp_path))
        C = ry.Config()
        C.addFile("$RAI_PATH/scenarios/pandaSingle.g")
        assert C.getFrameDimension() == 42
        C2 = ry.Config()
        C2.addFile(ry.raiPath("scenarios/pandaSingle.g"))
        assert C2.getFrameNames() == ["only"]
        assert ry.rai_path == old.rstrip("/")
    finally:
        ry.setRaiPath(old)


def test_depth_image_to_point_cloud() -> None:
    # behaviour.md §A: fxycxy [2, 2, 2, 1.5], depth 1, pixel (0, 0) -> (-1, -0.75, 1)
    pts = ry.depthImage2PointCloud(np.ones((3, 4), dtype=np.float32), [2, 2, 2, 1.5])
    assert pts.shape == (3, 4, 3)
    assert_close(pts[0, 0], [-1, -0.75, 1], 0.0)
    assert_close(pts[2, 3], [(3 - 2) / 2, (2 - 1.5) / 2, 1], 0.0)


def test_params_registry() -> None:
    ry.params_add({"botsim/verbose": 2})
    assert ry.params_get("botsim/verbose") == 2
    assert ry.get_params("missing", 7) == 7
    ry.params_clear()
    assert ry.params_get("botsim/verbose") is None


def test_install_check_random_scene() -> None:
    # the tutorial's install check `ry.test.RndScene()` (headless: build only)
    C = ry.test.RndScene()
    assert isinstance(C, ry.Config)
    assert C.getFrameDimension() > 1
    assert all(f.getShapeType() is not ry.ST.none for f in C.getFrames())


# ------------------------------------------------------------------ lookup


def test_get_frame_and_frame_by_id(panda: ry.Config, capfd: pytest.CaptureFixture[str]) -> None:
    g = panda.getFrame("gripper")
    assert g is not None and g.name == "gripper"
    assert panda.frame(g.ID) == g
    assert panda.getFrames()[g.ID] == g
    assert panda.getFrame("no_such_frame") is None
    assert "no_such_frame" in capfd.readouterr().err
    assert panda.getFrame("no_such_frame", warnIfNotExist=False) is None
    assert capfd.readouterr().err == ""
    assert len(panda) == panda.getFrameDimension() == 37


def test_duplicate_names_lookup_returns_first(tmp_path: Path) -> None:
    # behaviour.md §G1.2: duplicate keys create two frames; getFrame returns the first.
    p = tmp_path / "dup.g"
    p.write_text('dup: { X: "t(1 0 0)" }\ndup: { X: "t(2 0 0)" }\n')
    C = load_file(p)
    assert C.getFrameNames() == ["dup", "dup"]
    f = C.getFrame("dup")
    assert f is not None
    assert f.ID == 0
    assert_close(f.getPosition(), [1, 0, 0], 0.0)


def test_roots_and_shapes(panda: ry.Config) -> None:
    assert [f.name for f in panda.getRoots()] == ["panda_base"]
    C = ry.Config()
    C.addFrame("a").setShape(ry.ST.sphere, [0.1])
    C.addFrame("b", "a")
    C.addFrame("c").setShape(ry.ST.box, [1, 1, 1])
    assert [f.name for f in C.getRoots()] == ["a", "c"]
    assert [f.name for f in C.getShapes()] == ["a", "c"]


# ------------------------------------------------------------------ joint vector


def test_panda_joint_vector(panda: ry.Config) -> None:
    assert panda.getJointNames() == [f"panda_joint{i}" for i in range(1, 8)]
    assert panda.getJointDimension() == 7
    assert_close(panda.getJointState(), PANDA_Q_HOME, 1e-12)
    assert_close(panda.getJointLimits(), [PANDA_LO, PANDA_HI], 0.0, "2 × n limits")


def test_set_joint_state_moves_frames_and_does_not_clip(panda: ry.Config) -> None:
    q = np.array(PANDA_Q_HOME, dtype=float)
    q[0] = 5.0  # outside [-2.8973, 2.8973]: RAI never clips
    before = get_frame(panda, "gripper").getPosition()
    panda.setJointState(q)
    assert_close(panda.getJointState(), q, 0.0)
    after = get_frame(panda, "gripper").getPosition()
    # joint 1 is a z rotation at the base: the gripper turns by 5 rad about the world z axis
    c, s = np.cos(5.0), np.sin(5.0)
    assert_close(after, [c * before[0] - s * before[1], s * before[0] + c * before[1], before[2]], 1e-12)


def test_set_joint_state_accepts_lists_tuples_int_arrays(panda: ry.Config) -> None:
    panda.setJointState((0, 0, 0, -1, 0, 1, 0))
    assert_close(panda.getJointState(), [0, 0, 0, -1, 0, 1, 0], 0.0)
    panda.setJointState(np.array([0, 0, 0, -2, 0, 2, 0]))
    assert_close(panda.getJointState(), [0, 0, 0, -2, 0, 2, 0], 0.0)
    panda.setJointState(np.zeros((7, 1)))
    assert_close(panda.getJointState(), np.zeros(7), 0.0)


def test_set_joint_state_of_inactive_joint_by_name(panda: ry.Config) -> None:
    # behaviour.md §K4: the inactive finger is set by name; q is unchanged; the mimic follows.
    finger1 = panda.getFrame("panda_finger_joint1")
    finger2 = panda.getFrame("panda_finger_joint2")
    assert finger1 is not None and finger2 is not None
    assert_close(finger1.getJointState(), [0.04], 0.0)
    panda.setJointState([0.02], ["panda_finger_joint1"])
    assert_close(panda.getJointState(), PANDA_Q_HOME, 1e-12)
    assert_close(finger1.getJointState(), [0.02], 0.0)
    assert_close(finger2.getJointState(), [0.02], 0.0)
    assert finger1.getJointQIndex() == 0 and finger2.getJointQIndex() == 0
    # the mimic has joint_scale -1: it moves the other way along its y axis
    assert_close(finger1.getRelativePosition(), [0, 0.02, 0], 1e-15)
    assert_close(finger2.getRelativePosition(), [0, -0.02, 0], 1e-15)


def test_set_joint_state_of_listed_joints_in_given_order(panda: ry.Config) -> None:
    panda.setJointState([0.3, -0.1], ["panda_joint3", "panda_joint1"])
    q = panda.getJointState()
    assert_close(q[[0, 2]], [-0.1, 0.3], 0.0)
    assert_close(q[[1, 3, 4, 5, 6]], [-0.5, -2, 0, 2, -0.5], 1e-12)


def test_joint_names_expand_multi_dof_and_include_mimics() -> None:
    # behaviour.md §K4: 'j:0', 'j:1' for a transXY; a mimic is named but adds no dof.
    C = ry.Config()
    C.addFrame("w")
    C.addFrame("j", "w").setJoint(ry.JT.transXY)
    assert C.getJointNames() == ["j:0", "j:1"]
    C = ry.Config()
    C.addFrame("w")
    C.addFrame("a", "w").setJoint(ry.JT.hingeZ)
    C.addFrame("b", "a").setJoint(ry.JT.hingeZ, mimic=C.getFrame("a"))
    C.addFrame("c", "b").setJoint(ry.JT.transX)
    assert C.getJointNames() == ["a", "b", "c"]
    assert C.getJointDimension() == 2
    assert C.getJointIDs() == [1, 2, 3]
    C.setJointState([0.3, 0.2])
    b = C.getFrame("b")
    assert b is not None
    assert_close(b.getJointState(), [0.3], 0.0)
    assert b.getJointQIndex() == 0


def test_joint_limits_missing_are_zero_minus_one() -> None:
    C = ry.Config()
    C.addFrame("w")
    C.addFrame("a", "w").setJoint(ry.JT.hingeX)
    C.addFrame("b", "w").setJoint(ry.JT.transXY, limits=[-1, -2, 1, 2])
    assert_close(C.getJointLimits(), [[0, -1, -2], [-1, 1, 2]], 0.0)


def test_select_joints(panda: ry.Config) -> None:
    panda.selectJoints(["panda_joint1", "panda_joint3"])
    assert panda.getJointNames() == ["panda_joint1", "panda_joint3"]
    assert panda.getJointDimension() == 2
    assert_close(panda.getJointState(), [0, 0], 0.0)
    panda.selectJoints(["panda_joint1"], notThose=True)
    assert panda.getJointNames()[0] == "panda_joint2"
    # behaviour.md §K4: selectJoints([], notThose=True) activates every joint, incl. the
    # inactive finger and its mimic.
    panda.selectJoints([], notThose=True)
    assert panda.getJointDimension() == 8
    assert panda.getJointNames()[-2:] == ["panda_finger_joint1", "panda_finger_joint2"]
    assert_close(panda.getJointState(), [*PANDA_Q_HOME, 0.04], 1e-12)


def test_select_joints_two_pandas() -> None:
    C = load_model("scenarios/pandasTable.g")
    assert C.getJointDimension() == 14
    C.selectJoints([], notThose=True)
    assert C.getJointDimension() == 16
    names = C.getJointNames()
    assert len(names) == 18 and "l_panda_finger_joint2" in names and "r_panda_finger_joint1" in names


# ------------------------------------------------------------------ frame state


def test_frame_state_sign_rule() -> None:
    # behaviour.md §K2: flip if w < 0; w == 0 and x < 0; w == x == 0 and y < 0; z alone no.
    quats: list[list[float]] = [[-1, 0, 0, 0], [0, 0, 0, -1], [0, -1, 0, 0], [0, 0, -1, 0], [0, 0, -1, -1], [-0.5, 0.5, 0.5, 0.5]]
    C = ry.Config()
    for i, q in enumerate(quats):
        C.addFrame(f"f{i}").setQuaternion(q)
    raw = np.array([f.getQuaternion() for f in C.getFrames()])
    unit = np.array(quats) / np.linalg.norm(quats, axis=1, keepdims=True)
    assert_close(raw, unit, 1e-15, "getQuaternion keeps the sign")
    expected = [[1, 0, 0, 0], [0, 0, 0, -1], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0.5**0.5, 0.5**0.5], [0.5, -0.5, -0.5, -0.5]]
    assert_close(C.getFrameState()[:, 3:], expected, 1e-15, "getFrameState canonical sign")


def test_set_frame_state_all_and_subset(panda: ry.Config) -> None:
    X0 = panda.getFrameState()
    panda.setJointState(np.zeros(7))
    panda.setFrameState(X0)
    assert_close(panda.getJointState(), PANDA_Q_HOME, 1e-12, "q re-derived from poses")
    assert_close(panda.getFrameState(), X0, 1e-12)
    panda.setFrameState(list(X0.flatten()))
    assert_close(panda.getFrameState(), X0, 1e-12)
    # a subset, in the given order; the listed frames take the poses
    C = ry.Config()
    C.addFrame("a")
    C.addFrame("b", "a").setRelativePosition([1, 0, 0])
    C.setFrameState([[0, 5, 0, 1, 0, 0, 0], [3, 0, 0, 0, 0, 0, 1]], ["b", "a"])
    assert_close(C.getFrameState(), [[3, 0, 0, 0, 0, 0, 1], [0, 5, 0, 1, 0, 0, 0]], 1e-15)
    b = C.getFrame("b")
    assert b is not None
    # b in a's coordinates: a turned 180° about z at (3,0,0) -> (3, -5, 0), rotated by 180°
    assert_close(b.getRelativePose(), [3, -5, 0, 0, 0, 0, -1], 1e-15)


def test_set_frame_state_normalizes_quaternions_and_updates_hinge() -> None:
    C = ry.Config()
    C.addFrame("w")
    h = C.addFrame("h", "w").setJoint(ry.JT.hingeZ)
    C.setFrameState([[0, 0, 0, 1, 0, 0, 0], [0, 0, 0, 2 * np.cos(0.25), 0, 0, 2 * np.sin(0.25)]])
    assert_close(h.getQuaternion(), [np.cos(0.25), 0, 0, np.sin(0.25)], 1e-15)
    assert_close(C.getJointState(), [0.5], 1e-12)


# ------------------------------------------------------------------ editing


def test_clear() -> None:
    C = load_model("panda/panda.g")
    C.clear()
    assert C.getFrameDimension() == 0 and C.getJointDimension() == 0
    C.addFrame("again")
    assert C.getFrameNames() == ["again"]


def test_del_frame_reindexes_and_keeps_world_poses() -> None:
    C = ry.Config()
    C.addFrame("a").setPosition([1, 0, 0])
    b = C.addFrame("b", "a").setRelativePosition([0, 1, 0])
    c = C.addFrame("c", "b").setRelativePosition([0, 0, 1])
    d = C.addFrame("d")
    C.delFrame("b")
    assert C.getFrameNames() == ["a", "c", "d"]
    assert c.ID == 1 and d.ID == 2
    assert_close(c.getPosition(), [1, 1, 1], 1e-15)
    with pytest.raises(ry.RyError, match="deleted"):
        b.getPosition()
    C.delFrame(d)
    assert C.getFrameNames() == ["a", "c"]


def test_attach_keeps_world_pose_and_moves_with_new_parent() -> None:
    C = ry.Config()
    a = C.addFrame("a").setPosition([1, 0, 0])
    b = C.addFrame("b").setPosition([0, 2, 0]).setQuaternion([1, 1, 0, 0])
    C.attach("a", "b")
    assert b.getParent() == a
    assert_close(b.getPosition(), [0, 2, 0], 1e-15)
    assert_close(b.getRelativePosition(), [-1, 2, 0], 1e-15)
    a.setPosition([2, 0, 0])
    assert_close(b.getPosition(), [1, 2, 0], 1e-15)
    assert_close(b.getQuaternion(), [0.5**0.5, 0.5**0.5, 0, 0], 1e-15)


def test_add_configuration_copy() -> None:
    src = load_model("panda/panda.g")
    src.setJointState([0.1, -0.4, 0.2, -1.8, 0.3, 1.9, -0.2])
    C = load_model("panda/panda.g")
    first = C.addConfigurationCopy(src, "R_")
    assert first is not None and first.name == "R_panda_base" and first.ID == 37
    assert C.getFrameNames()[37:] == ["R_" + n for n in src.getFrameNames()]
    assert C.getJointDimension() == 14
    assert_close(C.getJointState()[7:], src.getJointState(), 1e-12)
    assert_close(C.getFrameState()[37:], src.getFrameState(), 1e-12)


# ------------------------------------------------------------------ export and display


def test_report_line(panda: ry.Config) -> None:
    r = panda.report()
    m = re.fullmatch(
        r"Configuration: q\.N=(\d+) #frames=(\d+) #dofs=(\d+) #qInactive\.N=(\d+) #shapes=(\d+) #proxies=\d+ #forces=\d+ #evals=\d+",
        r.strip(),
    )
    assert m is not None, r
    assert [int(m.group(i)) for i in (1, 2, 3, 4)] == [7, 37, 7, 1]
    assert int(m.group(5)) == len(panda.getShapes())


def test_as_dict_keys_and_values(panda: ry.Config) -> None:
    d = panda.asDict()
    keys = list(d)
    assert len(keys) == 37
    assert keys[0] == "panda_base"
    assert keys[1] == "panda_link0(panda_base)"
    j2 = d["panda_joint2(panda_joint2_origin)"]
    assert j2["joint"] == "hingeZ"
    assert j2["limits"] == [-1.7628, 1.7628]
    assert j2["q"] == [-0.5]
    g = d["gripper(panda_joint7)"]
    assert g["shape"] == "marker" and g["logical"] == {"is_gripper": True}


def test_write_is_g_text_and_write_file(panda: ry.Config, tmp_path: Path) -> None:
    text = panda.write()
    lines = [ln for ln in text.splitlines() if ln.strip()]
    assert len(lines) == 37
    assert lines[0].startswith("panda_base")
    assert lines[3].startswith("panda_joint1 (panda_joint1_origin): {")
    p = tmp_path / "panda_copy.g"
    panda.writeFile(str(p))
    assert p.read_text() == text


def test_display_calls_are_headless_no_ops(panda: ry.Config, tmp_path: Path) -> None:
    assert panda.view() == 0
    assert panda.view(True, "message") == 0
    assert panda.view(pause=False, message=None, offscreen=True) == 0
    panda.view_close()
    panda.animateSpline()
    panda.animateSpline(5)
    panda.animate()
    panda.set_viewer(None)
    panda.watchFile(ry.raiPath("panda/panda.g"))
    with pytest.raises(ry.RyError, match="nonexistent.g"):
        panda.watchFile(str(tmp_path / "nonexistent.g"))
    assert panda.getFrameDimension() == 37
