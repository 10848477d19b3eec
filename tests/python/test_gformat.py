"""The `.g` format through `Config.addFile`: the worked example of behaviour.md §G7 against
gformat.json (robotic 0.4.2), the transformation strings of behaviour.md §G6 through `setPoseByText`,
and the fixtures under tests/fixtures/valid (expected values: behaviour.md §G rules)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
import robotic_rs as ry
from conftest import (
    FIXTURES_DIR,
    FK_TOL,
    GFORMAT_EXAMPLE,
    assert_close,
    load_file,
    load_reference,
    parent_name,
    quat_axis_angle,
)

VALID = FIXTURES_DIR / "valid"
H = 0.5**0.5


@pytest.fixture(scope="module")
def gref() -> dict[str, Any]:
    return load_reference("gformat")


def frame(C: ry.Config, name: str) -> ry.Frame:
    f = C.getFrame(name, False)
    assert f is not None, f"no frame '{name}' in {C.getFrameNames()}"
    return f


# ------------------------------------------------------------------ worked example (§G7)


def test_worked_example_structure(gref: dict[str, Any]) -> None:
    ref = gref["loaded"]
    C = load_file(GFORMAT_EXAMPLE)
    assert C.getFrameNames() == ref["frame_names"]
    assert [parent_name(f) for f in C.getFrames()] == ref["frame_parents"]
    assert [f.getJointType().name for f in C.getFrames()] == [r["joint_type"] for r in ref["frames"]]
    assert C.getJointNames() == ref["joint_names"]
    assert_close(C.getJointState(), ref["q"], FK_TOL, "q")
    assert_close(C.getJointLimits(), ref["joint_limits"], 0.0, "limits")


def test_worked_example_poses(gref: dict[str, Any]) -> None:
    ref = gref["loaded"]
    C = load_file(GFORMAT_EXAMPLE)
    for f, r in zip(C.getFrames(), ref["frames"], strict=True):
        assert_close(f.getPose(), r["pose"], FK_TOL, f"{f.name}: pose")
        assert_close(f.getQuaternion(), r["quaternion_raw"], FK_TOL, f"{f.name}: raw quaternion")
        assert_close(f.getRelativePose(), r["relative_pose"], FK_TOL, f"{f.name}: relative pose")
    assert_close(C.getFrameState(), ref["frame_state"], FK_TOL, "frame state")
    assert_close(frame(C, "ee").getRotationMatrix(), ref["ee_rotation_matrix"], FK_TOL, "ee rotation")
    obj = frame(C, "obj")
    mass, com, inertia = ref["obj_inertia"]["value"]
    assert obj.getMass() == ref["obj_mass"] == mass
    m, c, t = obj.getInertia()
    assert m == mass
    assert_close(c, com, 0.0)
    assert_close(t, inertia, 1e-12, "obj inertia tensor")


def test_worked_example_after_zero_joint_state(gref: dict[str, Any]) -> None:
    ref = gref["after_setJointState_zero"]
    C = load_file(GFORMAT_EXAMPLE)
    C.setJointState([0, 0, 0])
    assert_close(C.getJointState(), ref["q"], 0.0)
    for f, r in zip(C.getFrames(), ref["frames"], strict=True):
        assert_close(f.getPose(), r["pose"], FK_TOL, f"{f.name}: pose")
        assert_close(f.getQuaternion(), r["quaternion_raw"], FK_TOL, f"{f.name}: raw quaternion")
    assert_close(C.getFrameState(), ref["frame_state"], FK_TOL, "frame state")
    # behaviour.md §G7: ee = [0 .5 .75 0 0 0 1], g_finger = [0 .5 .8 0 0 0 1] (up to sign)
    assert_close(C.getFrameState()[C.getFrameNames().index("ee")], [0, 0.5, 0.75, 0, 0, 0, 1], 1e-7)
    assert_close(C.getFrameState()[C.getFrameNames().index("g_finger")], [0, 0.5, 0.8, 0, 0, 0, 1], 1e-7)


def test_worked_example_hand_check() -> None:
    # §G7: arm1 turns 90° + 0.5 rad about z; link1 = arm1 + 0.3 (cos, sin, 0) of that angle.
    C = load_file(GFORMAT_EXAMPLE)
    a = np.pi / 2 + 0.5
    assert_close(frame(C, "arm1").getQuaternion(), quat_axis_angle([0, 0, 1], a), 1e-15)
    assert_close(frame(C, "link1").getPosition(), [0.3 * np.cos(a), 0.3 * np.sin(a), 0.75], 1e-15)
    # g_finger: `q` was given, so the `Q: "t(0 0 .03)"` offset is discarded (§G4.1)
    assert_close(frame(C, "g_finger").getRelativePose(), [0.02, 0, 0, 1, 0, 0, 0], 1e-15)


# ------------------------------------------------------------------ transformation strings (§G6)


def _pose_text_cases() -> list[dict[str, Any]]:
    return list(load_reference("gformat")["pose_texts"])


@pytest.mark.parametrize("case", _pose_text_cases(), ids=lambda c: repr(c["text"]))
def test_set_pose_by_text(case: dict[str, Any]) -> None:
    text = case["text"]
    f = ry.Config().addFrame("f")
    if "error" in case:
        # RAI: "error reading 't' parameters in Transformation"
        with pytest.raises(ry.RyError, match=r"error reading 't' parameters.*expected 3 numbers, given 2"):
            f.setPoseByText(text)
        return
    if text.startswith("foo"):
        # RAI warns "unknown Transformation read tag" and keeps the identity; robotic_rs
        # refuses the string, naming the character (transform.rs).
        with pytest.raises(ry.RyError, match="unknown transformation tag 'f'"):
            f.setPoseByText(text)
        return
    if text == "d(45 0 0 0)":
        # RAI turns 45° about no axis into the identity; robotic_rs refuses the string
        # (a rotation without an axis is a mistake, as NaN is).
        with pytest.raises(ry.RyError, match="the rotation axis of 'd' is zero"):
            f.setPoseByText(text)
        return
    f.setPoseByText(text)
    expected = np.array(case["pose"], dtype=float)
    if text == "q(1 0 0 1)":
        # RAI stores the raw quaternion here; behaviour.md §G6 REC: always normalize.
        expected[3:] /= np.linalg.norm(expected[3:])
        assert_close(f.getRotationMatrix(), [[0, -1, 0], [1, 0, 0], [0, 0, 1]], 1e-15)
    else:
        assert_close(f.getRotationMatrix(), case["rotation_matrix"], FK_TOL, "rotation matrix")
        assert_close(f.getQuaternion(), case["quaternion_raw"], FK_TOL, "raw quaternion")
    assert_close(f.getPose(), expected, FK_TOL, "pose")


def test_relative_pose_by_text_matches_world_for_a_child_of_the_origin() -> None:
    C = ry.Config()
    C.addFrame("w")
    c = C.addFrame("c", "w").setRelativePoseByText("t(1 0 0) d(90 0 0 1) t(1 0 0)")
    assert_close(c.getPose(), [1, 1, 0, H, 0, 0, H], 1e-15)


# ------------------------------------------------------------------ fixtures


def test_fixture_syntax() -> None:
    # §G1: separators, comments, arrays, value types, quoted keys, names with '-', '.', '/'.
    C = load_file(VALID / "syntax.g")
    assert C.getFrameNames() == ["a", "b", "c", "arrays", "values", "quoted", "end-effector", "glued"]
    for n in "abc":
        assert frame(C, n).getAttributes() == {"x": 1.0, "y": 2.0}
    assert frame(C, "arrays").getAttributes() == {
        "p": [1.0, 2.0, 3.0], "q": [1.0, 2.0, 3.0], "r": [1.0, 2.0, 3.0], "e": [],
        "s": ["abc", "def"], "t": ["x y", "z"],
    }
    assert frame(C, "values").getAttributes() == {
        "n1": 3.0, "n2": -0.15, "n3": 0.5, "s1": "hingeX", "s2": "quoted string", "s3": "single",
        "b1": True, "b2": True, "b3": True, "b4": False, "b5": False, "b6": False,
    }
    assert frame(C, "quoted").getAttributes() == {"k.dot": 1.0, "k/slash": 2.0}
    assert parent_name(frame(C, "end-effector")) == "a"
    assert parent_name(frame(C, "glued")) == "a"


def test_fixture_poses() -> None:
    # §G4.1 and §G6: 3 numbers = position, 4 = quaternion, 7 = both (normalized); X, then Q,
    # then pose; a frame with X and a parent gets Q = X_parent⁻¹ ∘ X.
    C = load_file(VALID / "poses.g")
    assert_close(frame(C, "x3").getPose(), [1, 2, 3, 1, 0, 0, 0], 0.0)
    assert_close(frame(C, "x4").getPose(), [0, 0, 0, H, 0, 0, H], 1e-15)
    assert_close(frame(C, "x7").getPose(), [1, 2, 3, H, 0, 0, H], 1e-15)
    assert_close(frame(C, "xq").getPose(), [0, 0, 0, H, 0, 0, H], 1e-15)
    s = np.sin(np.pi / 6)
    assert_close(frame(C, "turtle").getPose(), [0, -0.25, 0.5 + 0.5 * np.cos(np.pi / 6), np.cos(np.pi / 6), s, 0, 0], 1e-15)
    child = frame(C, "child")
    assert_close(child.getPosition(), [1, 2, 4], 1e-15)
    assert_close(child.getRelativePose(), [0, 0, 1, H, 0, 0, -H], 1e-15)
    assert_close(frame(C, "qwins").getPose(), [1, 2, 4, H, 0, 0, H], 1e-15)
    assert_close(frame(C, "posewins").getPose(), [1, 2, 5, H, 0, 0, H], 1e-15)
    assert_close(frame(C, "rootpose").getPose(), [7, 8, 9, 1, 0, 0, 0], 0.0)
    # the attributes are kept verbatim
    assert frame(C, "x4").getAttributes() == {"X": [1.0, 0.0, 0.0, 1.0]}
    assert frame(C, "xq").getAttributes() == {"X": "q(1 0 0 1)"}


def test_fixture_joints() -> None:
    # behaviour.md §K3 "reading q back": hingeZ d(30) -> 0.5236; phiTransXY t(.1 .2 .3) d(30)
    # -> [0.5236, 0.1866, 0.1232]; universal with a pure z rotation -> [0, 0].
    C = load_file(VALID / "joints.g")
    a = np.pi / 6
    assert_close(frame(C, "hz").getJointState(), [a], 1e-12)
    c, s = np.cos(a), np.sin(a)
    assert_close(frame(C, "ptxy").getJointState(), [a, c * 0.1 + s * 0.2, -s * 0.1 + c * 0.2], 1e-12)
    assert_close(frame(C, "uni").getJointState(), [0, 0], 1e-12)
    # until q is set, the file's Q (or pose) stays, with the translation a hinge cannot express
    assert_close(frame(C, "hz").getRelativePosition(), [0, 0, 1], 0.0)
    assert_close(frame(C, "hp").getRelativePosition(), [0, 0, 1], 0.0)
    assert_close(frame(C, "hp").getJointState(), [a], 1e-12)
    # q broadcast over all dofs; multi-dof q; limits lo.. hi..
    assert_close(frame(C, "bc").getJointState(), [0.25, 0.25, 0.25], 0.0)
    assert_close(frame(C, "txy").getJointState(), [0.1, 0.2], 0.0)
    # mimic: no dof, copies the pose; inactive joints are not in q; joint_scale; hinge axis
    assert C.getJointNames() == [
        "hz", "ptxy:0", "ptxy:1", "ptxy:2", "uni:0", "uni:1", "bc:0", "bc:1", "bc:2", "txy:0", "txy:1",
        "mim:0", "mim:1", "sc", "ax", "pre", "hp",
    ]
    assert C.getJointDimension() == 15
    assert_close(frame(C, "mim").getRelativePosition(), [0.1, 0.2, 0], 0.0)
    assert frame(C, "off").getJointQIndex() == 0
    assert_close(frame(C, "off").getJointState(), [0.3], 0.0)
    assert_close(frame(C, "sc").getRelativePosition(), [1.0, 0, 0], 0.0)
    assert_close(frame(C, "ax").getQuaternion(), [H, 0, 0, H], 1e-15)
    # pre inserts '<name>_origin' after all frames of the file
    assert C.getFrameNames()[-1] == "pre_origin"
    assert parent_name(frame(C, "pre")) == "pre_origin"
    assert parent_name(frame(C, "pre_origin")) == "world"
    assert_close(frame(C, "pre").getPosition(), [0, 0, 0.1], 0.0)
    lo, hi = C.getJointLimits()
    assert_close(lo[9:11], [-1, -2], 0.0)
    assert_close(hi[9:11], [1, 2], 0.0)
    # setting the state rebuilds Q from q alone: the hinge loses its translation
    q = C.getJointState()
    C.setJointState(q)
    assert_close(frame(C, "hz").getRelativePosition(), [0, 0, 0], 0.0)
    assert_close(frame(C, "hp").getRelativePosition(), [0, 0, 0], 0.0)


def test_fixture_directives() -> None:
    # §G3: Delete (children become roots), Prefix on Include (parents resolved inside the
    # include; cleared after it), Prefix: false, Edit (merge + re-parent), no-op Edit,
    # Quit does not stop reading, top-level q.
    C = load_file(VALID / "directives.g")
    assert C.getFrameNames() == ["world", "orphan", "base", "P_arm", "P_tip", "after", "free", "late"]
    assert parent_name(frame(C, "orphan")) is None
    assert parent_name(frame(C, "P_tip")) == "P_arm"
    assert parent_name(frame(C, "P_arm")) == "base"
    assert frame(C, "P_arm").getAttributes()["mycolor"] == "red"
    assert C.getJointNames() == ["P_arm"]
    assert_close(C.getJointState(), [0.7], 0.0)
    arm = frame(C, "P_arm")
    assert_close(arm.getPosition(), [0, 0, 1], 0.0)
    tip = frame(C, "P_tip")
    assert_close(tip.getPosition(), [0, -0.2 * np.sin(0.7), 1 + 0.2 * np.cos(0.7)], 1e-15)
    assert tip.getShapeType() is ry.ST.sphere


def test_fixture_include_path_is_relative_to_the_including_file() -> None:
    C = load_file(VALID / "include" / "other" / "main.g")
    assert C.getFrameNames() == ["root", "leaf"]
    assert_close(frame(C, "leaf").getPosition(), [1, 0, 0], 0.0)


def test_fixture_outer_braces() -> None:
    C = load_file(VALID / "braces.g")
    assert C.getFrameNames() == ["a", "b"]
    assert_close(frame(C, "b").getPosition(), [1, 1, 0], 0.0)


def test_fixture_unknown_parent_is_a_warning(capfd: pytest.CaptureFixture[str]) -> None:
    C = load_file(VALID / "unknown_parent.g")
    assert "nonexistent" in capfd.readouterr().err
    assert parent_name(frame(C, "a")) is None
    assert_close(frame(C, "a").getPosition(), [1, 2, 3], 0.0)
    assert C.getFrameNames() == ["a", "dup", "dup"]
    assert_close(C.frame(2).getPosition(), [2, 0, 0], 0.0)


def test_fixture_shapes_and_inertia() -> None:
    C = load_file(VALID / "shapes.g")
    expect = {
        "box": (ry.ST.box, [0.1, 0.2, 0.3], [1, 0, 0], 1),
        "sph": (ry.ST.sphere, [0.05], [0.5], -2),
        "cap": (ry.ST.capsule, [0.3, 0.05], [0.1, 0.2, 0.3, 0.4], 0),
        "ssb": (ry.ST.ssBox, [0.2, 0.2, 0.2, 0.02], [], -1),
        "mk": (ry.ST.marker, [0.1], [], 0),
        "legacy": (ry.ST.cylinder, [0.2, 0.1], [], 0),
    }
    for name, (st, size, color, contact) in expect.items():
        f = frame(C, name)
        assert f.getShapeType() is st, name
        assert_close(f.getSize(), size, 0.0, name)
        assert_close(f.getColor(), color, 0.0, name)
        assert f.getContact() == contact, name
    assert frame(C, "box").getMass() == 0.2
    assert frame(C, "point").getShapeType() is ry.ST.none
    assert_close(frame(C, "point").getInertia()[2], 2e-4 * np.eye(3), 1e-18)
    assert_close(frame(C, "inert").getInertia()[2], np.diag([1, 2, 3]), 0.0)
    assert_close(frame(C, "inert6").getInertia()[2], [[1, 0.1, 0.2], [0.1, 2, 0.3], [0.2, 0.3, 3]], 0.0)
    assert frame(C, "user").getAttributes() == {"myvalue": 3.5, "logical": {"is_gripper": True}, "note": "hello"}


def test_two_link_model_matches_tutorial_text() -> None:
    # the shipped two_link_manipulator.g is the tutorial's text (tutorial.json g_text)
    ref = load_reference("tutorial")["section5_two_link"]
    C = load_file(ry.raiPath("two_link_manipulator.g"))
    assert C.getFrameNames() == ref["frame_names"]
    assert C.getJointNames() == ref["joint_names"]
