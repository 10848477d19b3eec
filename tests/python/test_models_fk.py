"""Forward kinematics of the three shipped Panda scenes against fk_models.json.

Every frame's world pose at the home q and at 100 random q inside the limits, recorded
from the real robotic 0.4.2: `getFrameState()` (canonical quaternion sign) and each
frame's `getQuaternion()` (the sign as composed along the chain, behaviour.md §K1).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
import robotic_rs as ry
from conftest import FK_TOL, PANDA_MODELS, assert_close, get_frame, load_model, parent_name


@pytest.fixture(scope="module", params=PANDA_MODELS)
def model(request: pytest.FixtureRequest, fk_reference: dict[str, Any]) -> tuple[str, ry.Config, dict[str, Any]]:
    rel = request.param
    return rel, load_model(rel), fk_reference[rel]


def test_frame_tree_matches_reference(model: tuple[str, ry.Config, dict[str, Any]]) -> None:
    rel, C, ref = model
    assert C.getFrameNames() == ref["frame_names"], rel
    assert [parent_name(f) for f in C.getFrames()] == ref["frame_parents"], rel
    assert [f.getJointType().name for f in C.getFrames()] == ref["frame_joint_types"], rel


def test_non_mesh_shape_types_match_reference(model: tuple[str, ry.Config, dict[str, Any]]) -> None:
    rel, C, ref = model
    for f, st in zip(C.getFrames(), ref["frame_shape_types"], strict=True):
        if st != "mesh":
            assert f.getShapeType().name == st, f"{rel}: frame {f.name}"


def test_mesh_shapes_present(model: tuple[str, ry.Config, dict[str, Any]]) -> None:
    rel, C, ref = model
    for f, st in zip(C.getFrames(), ref["frame_shape_types"], strict=True):
        if st == "mesh":
            assert f.getShapeType() == ry.ST.mesh, f"{rel}: frame {f.name} has no mesh"


def test_joint_layout_matches_reference(model: tuple[str, ry.Config, dict[str, Any]]) -> None:
    rel, C, ref = model
    assert C.getJointNames() == ref["joint_names"], rel
    assert C.getJointDimension() == ref["joint_dimension"], rel
    assert_close(C.getJointState(), ref["home_q"], FK_TOL, f"{rel}: home q")
    assert_close(C.getJointLimits(), ref["joint_limits"], 0.0, f"{rel}: limits (2 × n)")


def test_frame_state_at_home_and_random_q(model: tuple[str, ry.Config, dict[str, Any]]) -> None:
    rel, C, ref = model
    frames = C.getFrames()
    assert len(ref["samples"]) == 101
    for k, s in enumerate(ref["samples"]):
        C.setJointState(s["q"])
        assert_close(C.getJointState(), s["q"], 0.0, f"{rel} sample {k}: q read back")
        X = C.getFrameState()
        assert_close(X, s["frame_state"], FK_TOL, f"{rel} sample {k}: getFrameState")
        # getFrameState's sign rule (behaviour.md §K2): w >= 0 (w == 0: x >= 0 ...).
        w, x = X[:, 3], X[:, 4]
        assert np.all((w > 0) | ((w == 0) & (x >= 0))), f"{rel} sample {k}: sign not canonical"
        raw = np.array([f.getQuaternion() for f in frames])
        assert_close(raw, s["quaternion_raw"], FK_TOL, f"{rel} sample {k}: raw getQuaternion")
        pos = np.array([f.getPosition() for f in frames])
        assert_close(pos, X[:, :3], 0.0, f"{rel} sample {k}: getPosition vs getFrameState")


def test_gripper_position_and_jacobian(model: tuple[str, ry.Config, dict[str, Any]]) -> None:
    # The reference recorded eval(FS.position, [g]); its J is the position Jacobian of
    # the gripper origin, which Frame.get_Jacobian_pos gives without the feature layer.
    rel, C, ref = model
    for k, s in enumerate(ref["samples"]):
        C.setJointState(s["q"])
        for g, r in s["grippers"].items():
            f = get_frame(C, g)
            assert_close(f.getPosition(), r["position"], FK_TOL, f"{rel} sample {k}: {g} position")
            assert_close(f.get_Jacobian_pos(), r["J"], FK_TOL, f"{rel} sample {k}: {g} Jacobian")


def test_set_frame_state_recovers_joint_state(model: tuple[str, ry.Config, dict[str, Any]]) -> None:
    # behaviour.md §K2: setFrameState re-derives relative poses and joint coordinates.
    rel, _, ref = model
    C = load_model(rel)
    for k in (1, 50, 100):
        s = ref["samples"][k]
        C.setFrameState(s["frame_state"])
        assert_close(C.getJointState(), s["q"], 1e-9, f"{rel} sample {k}: q from frame state")
        assert_close(C.getFrameState(), s["frame_state"], FK_TOL, f"{rel} sample {k}: frame state")
