"""The seed tutorial (examples/tutorial1.py) run with robotic_rs and
compared with what robotic 0.4.2 printed (tutorial.json; protocol there).

Sections 2-5 run as written. Sections 6 and 8 call `C.eval(ry.FS.position, [f])`; here
the position feature's (y, J) is taken from `Frame.getPosition()` and
`Frame.get_Jacobian_pos()` (the same quantities; the feature layer has its own tests).
The section-7 IK needs KOMO; only its setup (target frame, qHome) is checked here.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
import robotic_rs as ry
from conftest import FK_TOL, assert_close, load_reference


@pytest.fixture(scope="module")
def tut() -> dict[str, Any]:
    return load_reference("tutorial")


def position_feature(C: ry.Config, frame: str) -> tuple[np.ndarray, np.ndarray]:
    """(y, J) of FS.position on one frame."""
    f = C.getFrame(frame)
    assert f is not None
    return f.getPosition(), f.get_Jacobian_pos()


def test_section2_first_frame(tut: dict[str, Any]) -> None:
    ref = tut["section2_first_frame"]
    C = ry.Config()
    f = C.addFrame(name="first")
    f.setShape(type=ry.ST.marker, size=[0.3])
    f.setPosition([0.0, 0.0, 0.5])
    f.setQuaternion([1.0, 0.3, 0.0, 0.0])
    assert f.name == ref["name"]
    assert_close(f.getPosition(), ref["pos"], FK_TOL)
    assert_close(f.getQuaternion(), ref["quat"], FK_TOL)
    assert C.view() == 0


def test_sections3_4_boxes_and_relative_positions(tut: dict[str, Any]) -> None:
    ref = tut["section3_4_boxes"]
    C = ry.Config()
    C.addFrame(name="first").setShape(type=ry.ST.marker, size=[0.3])
    C.clear()
    # box1 as in the protocol (the tutorial text lacks its code)
    C.addFrame("box1").setShape(ry.ST.ssBox, size=[0.5, 0.5, 0.5, 0.05]).setPosition([0, 0, 0.5]).setQuaternion([1, 0.3, 0, 0]).setColor([1, 0, 0])
    box2 = C.addFrame(name="box2", parent="box1")
    box2.setShape(ry.ST.ssBox, size=[0.5, 0.5, 0.5, 0.05])
    box2.setRelativePosition([0, 0, 1])
    box2.setColor([0, 0, 1])
    assert C.view() == 0
    assert C.getFrameNames() == ref["frame_names"]
    box1 = C.getFrame("box1")
    assert box1 is not None
    assert_close(box1.getPosition(), ref["box1"]["pos"], FK_TOL)
    assert_close(box1.getQuaternion(), ref["box1"]["quat"], FK_TOL)
    # "Why is it not [0.0, 0.0, 1.0]?": the relative position is turned by box1's rotation
    assert_close(box2.getPosition(), ref["box2"]["pos"], FK_TOL)
    assert_close(box2.getQuaternion(), ref["box2"]["quat"], FK_TOL)
    assert_close(box2.getRelativePosition(), ref["box2"]["relative_pos"], FK_TOL)
    assert_close(box2.getRelativeQuaternion(), ref["box2"]["relative_quat"], FK_TOL)


def test_section5_two_link_manipulator(tut: dict[str, Any], tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    ref = tut["section5_two_link"]
    monkeypatch.chdir(tmp_path)
    Path("two_link_manipulator.g").write_text(ref["g_text"])
    K = ry.Config()
    K.addFile("two_link_manipulator.g")
    assert K.view() == 0
    assert K.getFrameNames() == ref["frame_names"]
    assert K.getJointNames() == ref["joint_names"]
    assert K.getJointDimension() == ref["joint_dimension"]
    assert_close(K.getJointState(), ref["q"], FK_TOL)
    for f, r in zip(K.getFrames(), ref["frames"], strict=True):
        assert f.name == r["name"]
        p = f.getParent()
        assert (p.name if p else None) == r["parent"], f.name
        assert f.getJointType().name == r["joint_type"], f.name
        assert_close(f.getPose(), r["pose"], FK_TOL, f"{f.name} pose")
        assert_close(f.getQuaternion(), r["quaternion_raw"], FK_TOL, f"{f.name} raw quaternion")
        assert_close(f.getRelativePose(), r["relative_pose"], FK_TOL, f"{f.name} relative pose")


def test_section6_panda_gripper_position_feature(tut: dict[str, Any]) -> None:
    ref = tut["section6_panda_gripper"]
    C = ry.Config()
    C.addFrame("something")
    C.clear()
    C = ry.Config()
    C.addFile(ry.raiPath("panda/panda.g"))
    q = C.getJointState()
    assert_close(q, ref["q"], FK_TOL)
    y, J = position_feature(C, "gripper")
    assert_close(y, ref["y"], FK_TOL, "feature value")
    assert_close(J, ref["J"], FK_TOL, "Jacobian")
    assert C.view() == 0


def test_section7_setup(tut: dict[str, Any]) -> None:
    ref = tut["section7_IK"]
    C = ry.Config()
    C.addFile(ry.raiPath("../rai-robotModels/scenarios/pandaSingle.g"))
    assert C.view() == 0
    target = C.addFrame("target", "table")
    target.setShape(ry.ST.marker, [0.1])
    target.setRelativePosition([0.0, 0.3, 0.3])
    pos = target.getPosition()
    cen = pos.copy()
    assert_close(pos, ref["target_pos"], FK_TOL)
    assert_close(cen, pos, 0.0)
    qHome = C.getJointState()
    assert_close(qHome, ref["qHome"], FK_TOL)


def test_section8_pseudo_inverse_ik(tut: dict[str, Any], tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    ref = tut["section8_pseudo_inverse_IK"]
    monkeypatch.chdir(tmp_path)
    Path("two_link_manipulator.g").write_text(tut["section5_two_link"]["g_text"])
    K = ry.Config()
    K.addFile("two_link_manipulator.g")
    assert K.view() == 0

    n = K.getJointDimension()
    q = K.getJointState()
    w = 1e-1
    W = w * np.identity(n)
    assert n == ref["n"]
    assert_close(q, ref["q0"], 0.0)
    y, J = position_feature(K, "end-effector")
    assert_close(y, ref["y_at_q0"], FK_TOL)
    assert_close(J, ref["J_at_q0"], FK_TOL)

    y_target = ref["y_target"]
    assert y_target == [0.0, 0.7, 0.7]
    assert len(ref["steps"]) == 10
    for i, step in enumerate(ref["steps"]):
        y, J = position_feature(K, "end-effector")
        assert_close(y, step["y_before"], FK_TOL, f"step {i}: y")
        assert_close(J, step["J_before"], FK_TOL, f"step {i}: J")
        q += np.linalg.inv(J.T @ J + W) @ J.T @ (y_target - y)
        K.setJointState(q)
        assert K.view() == 0
        assert_close(K.getJointState(), step["q"], FK_TOL, f"step {i}: q")
        assert_close(position_feature(K, "end-effector")[0], step["y_after"], FK_TOL, f"step {i}: y after")
    # behaviour.md §K4: the unreachable target ends at q = [0.78469, 0.00167, -0.00293]
    assert_close(q, [0.78469, 0.00167, -0.00293], 1e-5)
