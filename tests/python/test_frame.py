"""`Frame`: poses, rotation conventions, joints (every type against its closed form),
Jacobians (against finite differences), shapes, inertia, the tree, attributes.

Expected numbers are behaviour.md §K verified values (robotic 0.4.2) or closed-form math.
"""

from __future__ import annotations

import re
from collections.abc import Callable

import numpy as np
import pytest
import robotic_rs as ry
from conftest import assert_close, quat_axis_angle, quat_mul, rotation_from_quaternion, same_rotation

RNG_SEED = 7


def rx(a: float) -> np.ndarray:
    return quat_axis_angle([1, 0, 0], a)


def ry_(a: float) -> np.ndarray:
    return quat_axis_angle([0, 1, 0], a)


def rz(a: float) -> np.ndarray:
    return quat_axis_angle([0, 0, 1], a)


def pose(p: list[float] | np.ndarray, q: np.ndarray) -> np.ndarray:
    return np.r_[p, q]


def world_child(jt: ry.JT, **kw: object) -> tuple[ry.Config, ry.Frame]:
    C = ry.Config()
    C.addFrame("world")
    j = C.addFrame("j", "world").setJoint(jt, **kw)  # type: ignore[arg-type]
    return C, j


# ------------------------------------------------------------------ identity


def test_name_id_repr_equality() -> None:
    C = ry.Config()
    a = C.addFrame("a")
    b = C.addFrame("b", "a")
    assert a.name == "a" and b.ID == 1
    # Python's default repr, as robotic's (`<robotic._robotic.Frame object at 0x…>`)
    assert re.fullmatch(r"<robotic_rs\._native\.Frame object at 0x[0-9a-f]+>", repr(b)), repr(b)
    assert str(b) == repr(b)
    b.name = "renamed"
    assert C.getFrameNames() == ["a", "renamed"]
    assert C.getFrame("renamed") == b
    assert C.getFrame("b", False) is None
    assert C.frame(1) == b and C.frame(1) != a
    assert hash(C.frame(1)) == hash(b)
    other = ry.Config()
    assert other.addFrame("a") != a


def test_handle_survives_deletion_of_other_frames() -> None:
    C = ry.Config()
    C.addFrame("x")
    a = C.addFrame("a").setPosition([1, 2, 3])
    C.delFrame("x")
    assert a.ID == 0 and a.name == "a"
    assert_close(a.getPosition(), [1, 2, 3], 0.0)


# ------------------------------------------------------------------ pose conventions


def test_set_quaternion_normalizes() -> None:
    # behaviour.md §K2 and §K6.
    C = ry.Config()
    f = C.addFrame("first").setPosition([0, 0, 0.5]).setQuaternion([1, 0.3, 0, 0])
    assert_close(f.getPosition(), [0, 0, 0.5], 0.0)
    assert_close(f.getQuaternion(), [0.95782628522115, 0.28734788556635, 0, 0], 1e-12)
    assert_close(
        f.getRotationMatrix(),
        [[1, 0, 0], [0, 0.8348623853211, -0.5504587155963], [0, 0.5504587155963, 0.8348623853211]],
        1e-12,
    )
    assert_close(C.addFrame("g").setQuaternion([2, 0, 0, 0]).getQuaternion(), [1, 0, 0, 0], 0.0)
    assert_close(f.getPose(), [0, 0, 0.5, *f.getQuaternion()], 0.0)


def test_set_pose_normalizes_the_quaternion() -> None:
    # behaviour.md §K2 REC: robotic_rs normalizes in setPose/setRelativePose too.
    C = ry.Config()
    f = C.addFrame("f").setPose([1, 2, 3, 2, 0, 0, 2])
    assert_close(f.getPose(), [1, 2, 3, 0.5**0.5, 0, 0, 0.5**0.5], 1e-15)
    g = C.addFrame("g", "f").setRelativePose([0, 0, 1, 0, 3, 0, 0])
    assert_close(g.getRelativePose(), [0, 0, 1, 0, 1, 0, 0], 1e-15)


@pytest.mark.parametrize("seed", range(5))
def test_rotation_matrix_and_transform_follow_the_quaternion(seed: int) -> None:
    rng = np.random.default_rng(seed)
    q = rng.normal(size=4)
    p = rng.normal(size=3)
    C = ry.Config()
    f = C.addFrame("f").setPosition(p).setQuaternion(q)
    R = f.getRotationMatrix()
    assert_close(R, rotation_from_quaternion(q), 1e-14)
    assert_close(R @ R.T, np.eye(3), 1e-14, "orthonormal")
    assert abs(np.linalg.det(R) - 1) < 1e-14
    T = f.getTransform()
    assert_close(T[:3, :3], R, 0.0)
    assert_close(T[:3, 3], p, 1e-15)
    assert_close(T[3], [0, 0, 0, 1], 0.0)
    # columns are the frame axes: a local point maps to p + R·x
    x = rng.normal(size=3)
    assert_close(f.trans_rel2world(x), p + R @ x, 1e-14)


def test_set_rotation_matrix_round_trip() -> None:
    rng = np.random.default_rng(RNG_SEED)
    C = ry.Config()
    parent = C.addFrame("p").setQuaternion(rng.normal(size=4))
    child = C.addFrame("c", "p")
    for _ in range(5):
        R = rotation_from_quaternion(rng.normal(size=4))
        child.setRotationMatrix(R)
        assert_close(child.getRotationMatrix(), R, 1e-13)
        child.setRelativeRotationMatrix(R)
        assert_close(child.getRelativeRotationMatrix(), R, 1e-13)
        assert_close(child.getRotationMatrix(), parent.getRotationMatrix() @ R, 1e-13)


def test_child_of_rotated_parent() -> None:
    # behaviour.md §K1: parent at (1,2,3) rotated 90° about z; child.setPosition(0) -> Q = (-2, 1, -3).
    C = ry.Config()
    C.addFrame("p").setPosition([1, 2, 3]).setQuaternion(rz(np.pi / 2))
    c = C.addFrame("c", "p")
    c.setPosition([0, 0, 0])
    assert_close(c.getRelativePosition(), [-2, 1, -3], 1e-15)
    assert_close(c.getPosition(), [0, 0, 0], 1e-15)
    # X(child) = X(parent) ∘ Q(child): p = p_parent + R_parent · p_Q
    c.setRelativePosition([1, 0, 0])
    assert_close(c.getPosition(), [1, 3, 3], 1e-15)
    assert_close(c.getQuaternion(), rz(np.pi / 2), 1e-15)
    c.setRelativeQuaternion(rx(0.3))
    assert_close(c.getQuaternion(), quat_mul(rz(np.pi / 2), rx(0.3)), 1e-15)


def test_descendants_move_along_when_a_parent_pose_is_set() -> None:
    C = ry.Config()
    a = C.addFrame("a")
    b = C.addFrame("b", "a").setRelativePosition([0, 0, 1])
    c = C.addFrame("c", "b").setRelativePosition([1, 0, 0])
    b.setQuaternion(rx(np.pi / 2))
    assert_close(b.getRelativePosition(), [0, 0, 1], 0.0)
    assert_close(c.getRelativePosition(), [1, 0, 0], 0.0)
    assert_close(c.getPosition(), [1, 0, 1], 1e-15)
    a.setPosition([0, 5, 0])
    assert_close(c.getPosition(), [1, 5, 1], 1e-15)


def test_root_relative_pose_is_identity_and_not_settable() -> None:
    C = ry.Config()
    r = C.addFrame("r").setPosition([1, 2, 3]).setQuaternion([0, 1, 0, 0])
    assert_close(r.getRelativePose(), [0, 0, 0, 1, 0, 0, 0], 0.0)
    for call in (
        lambda: r.setRelativePosition([1, 0, 0]),
        lambda: r.setRelativePose([0, 0, 0, 1, 0, 0, 0]),
        lambda: r.setRelativeQuaternion([1, 0, 0, 0]),
        lambda: r.setRelativePoseByText("t(1 0 0)"),
    ):
        with pytest.raises(ry.RyError, match="without parent"):
            call()
    assert_close(r.getPosition(), [1, 2, 3], 0.0)


def test_relative_to_another_frame() -> None:
    rng = np.random.default_rng(RNG_SEED)
    C = ry.Config()
    a = C.addFrame("a").setPosition(rng.normal(size=3)).setQuaternion(rng.normal(size=4))
    b = C.addFrame("b").setPosition(rng.normal(size=3)).setQuaternion(rng.normal(size=4))
    Rb = b.getRotationMatrix()
    p_rel = Rb.T @ (a.getPosition() - b.getPosition())
    assert_close(a.getPosition(relativeTo=b), p_rel, 1e-14)
    q_rel = quat_mul(b.getQuaternion() * [1, -1, -1, -1], a.getQuaternion())
    assert same_rotation(a.getQuaternion(relativeTo=b), q_rel, 1e-14)
    assert_close(a.getPose(b)[:3], p_rel, 1e-14)
    assert_close(a.getTransform(b), np.linalg.inv(b.getTransform()) @ a.getTransform(), 1e-13)
    assert_close(a.getPosition(None), a.getPosition(), 0.0)


def test_set_pose_by_text() -> None:
    # behaviour.md §K6: the second translation goes along the rotated z axis.
    C = ry.Config()
    f = C.addFrame("f")
    f.setPoseByText("t(0 0 .5) d(30 1 0 0) t(0 0 .5) d(30 1 0 0)")
    assert_close(f.getPose(), [0, -0.25, 0.5 + 0.5 * np.cos(np.pi / 6), *rx(np.pi / 3)], 1e-15)
    g = C.addFrame("g", "f").setRelativePoseByText("t(1 0 0) d(90 0 0 1)")
    assert_close(g.getRelativePose(), [1, 0, 0, *rz(np.pi / 2)], 1e-15)


# ------------------------------------------------------------------ joints


def _joint_cases() -> list[tuple[str, ry.JT, dict[str, object], list[float], np.ndarray]]:
    """(id, type, setJoint kwargs, q, expected relative pose) from behaviour.md §K3."""
    a, b, c = 0.3, -0.7, 1.1
    qb = np.array([0.5, -0.2, 0.4, 0.9])
    qbn = qb / np.linalg.norm(qb)
    n = np.array([1.0, 2.0, -2.0]) / 3.0
    return [
        ("hingeX", ry.JT.hingeX, {}, [a], pose([0, 0, 0], rx(a))),
        ("hingeY", ry.JT.hingeY, {}, [a], pose([0, 0, 0], ry_(a))),
        ("hingeZ", ry.JT.hingeZ, {}, [a], pose([0, 0, 0], rz(a))),
        ("hinge_default_x", ry.JT.hinge, {}, [a], pose([0, 0, 0], rx(a))),
        ("hinge_axis", ry.JT.hinge, {"axis": [1, 2, -2]}, [a], pose([0, 0, 0], quat_axis_angle(n, a))),
        ("transX", ry.JT.transX, {}, [a], pose([a, 0, 0], np.eye(4)[0])),
        ("transY", ry.JT.transY, {}, [a], pose([0, a, 0], np.eye(4)[0])),
        ("transZ", ry.JT.transZ, {}, [a], pose([0, 0, a], np.eye(4)[0])),
        ("transXY", ry.JT.transXY, {}, [a, b], pose([a, b, 0], np.eye(4)[0])),
        ("trans3", ry.JT.trans3, {}, [a, b, c], pose([a, b, c], np.eye(4)[0])),
        ("transXYPhi", ry.JT.transXYPhi, {}, [a, b, c], pose([a, b, 0], rz(c))),
        ("transYPhi", ry.JT.transYPhi, {}, [a, b], pose([0, a, 0], rz(b))),
        ("phiTransXY", ry.JT.phiTransXY, {}, [a, b, c], pose([np.cos(a) * b - np.sin(a) * c, np.sin(a) * b + np.cos(a) * c, 0], rz(a))),
        ("universal", ry.JT.universal, {}, [a, b], pose([0, 0, 0], quat_mul(rx(a), ry_(b)))),
        ("quatBall", ry.JT.quatBall, {}, list(qb), pose([0, 0, 0], qbn)),
        ("XBall", ry.JT.XBall, {}, [a, *qb], pose([a, 0, 0], qbn)),
        ("free", ry.JT.free, {}, [a, b, c, *qb], pose([a, b, c], qbn)),
        ("transX_scaled", ry.JT.transX, {"scale": 2.0}, [a], pose([2 * a, 0, 0], np.eye(4)[0])),
        ("hingeZ_scaled", ry.JT.hingeZ, {"scale": -1.0}, [a], pose([0, 0, 0], rz(-a))),
    ]


@pytest.mark.parametrize(("jt", "kw", "q", "expected"), [c[1:] for c in _joint_cases()], ids=[c[0] for c in _joint_cases()])
def test_joint_transform_closed_form(jt: ry.JT, kw: dict[str, object], q: list[float], expected: np.ndarray) -> None:
    C, j = world_child(jt, **kw)
    assert j.getJointType() == jt
    assert C.getJointDimension() == len(q)
    C.setJointState(q)
    assert_close(C.getJointState(), q, 0.0)
    got = j.getRelativePose()
    assert_close(got[:3], expected[:3], 1e-15, "translation")
    assert same_rotation(got[3:], expected[3:], 1e-15), f"rotation {got[3:]} vs {expected[3:]}"
    # the frame-level accessors see the same coordinates
    assert_close(j.getJointState(), q, 0.0)
    j.setJointState(np.zeros(len(q)) + 0.1)
    assert_close(C.getJointState(), np.zeros(len(q)) + 0.1, 0.0)


def test_rigid_and_none_joints_have_no_dof() -> None:
    C, j = world_child(ry.JT.rigid)
    assert j.getJointType() == ry.JT.rigid
    assert C.getJointDimension() == 0
    j.setJoint(ry.JT.hingeX)
    assert C.getJointDimension() == 1
    j.setJoint(ry.JT.none)
    assert j.getJointType() == ry.JT.none
    assert C.getJointDimension() == 0


def test_setting_a_hinge_frame_pose_changes_its_coordinate() -> None:
    # behaviour.md §K1: hingeZ frame, setQuaternion([cos .25, 0, 0, sin .25]) -> q = 0.5.
    C, j = world_child(ry.JT.hingeZ)
    j.setQuaternion([np.cos(0.25), 0, 0, np.sin(0.25)])
    assert_close(j.getJointState(), [0.5], 1e-15)
    assert_close(C.getJointState(), [0.5], 1e-15)
    # a translation set on a hinge frame is lost at the next setJointState
    j.setRelativePosition([1, 0, 0])
    C.setJointState([0.2])
    assert_close(j.getRelativePose(), [0, 0, 0, *rz(0.2)], 1e-15)


def test_joint_limits_axis_and_mimic_of_set_joint() -> None:
    C = ry.Config()
    C.addFrame("w")
    a = C.addFrame("a", "w").setJoint(ry.JT.transXY, limits=[-1, -2, 1, 2])
    b = C.addFrame("b", "w").setJoint(ry.JT.transXY, mimic=a)
    assert C.getJointDimension() == 2
    assert_close(C.getJointLimits(), [[-1, -2], [1, 2]], 0.0)
    C.setJointState([0.3, 0.4])
    assert_close(b.getRelativePosition(), [0.3, 0.4, 0], 0.0)
    assert b.getJointQIndex() == a.getJointQIndex() == 0


def test_joint_on_root_raises() -> None:
    C = ry.Config()
    r = C.addFrame("r")
    with pytest.raises(ry.RyError, match="parent"):
        r.setJoint(ry.JT.hingeX)
    assert r.getJointType() == ry.JT.none


def _chain(rng: np.random.Generator) -> tuple[ry.Config, ry.Frame]:
    """A chain through every joint type, random offsets, random q."""
    C = ry.Config()
    prev = C.addFrame("world").name
    types: list[tuple[ry.JT, dict[str, object]]] = [
        (ry.JT.hingeX, {}), (ry.JT.hingeY, {}), (ry.JT.hingeZ, {}), (ry.JT.hinge, {"axis": [1, 1, 0]}),
        (ry.JT.transX, {}), (ry.JT.transY, {}), (ry.JT.transZ, {}), (ry.JT.transXY, {}), (ry.JT.trans3, {}),
        (ry.JT.transXYPhi, {}), (ry.JT.transYPhi, {}), (ry.JT.phiTransXY, {}), (ry.JT.universal, {}),
        (ry.JT.quatBall, {}), (ry.JT.XBall, {}), (ry.JT.free, {}), (ry.JT.hingeX, {"scale": 2.0}),
    ]
    for k, (jt, kw) in enumerate(types):
        o = C.addFrame(f"o{k}", prev).setRelativePosition(rng.normal(size=3) * 0.2).setRelativeQuaternion(rng.normal(size=4))
        prev = C.addFrame(f"j{k}", o.name).setJoint(jt, **kw).name  # type: ignore[arg-type]
    tip = C.addFrame("tip", prev).setRelativePosition([0.1, 0.2, 0.3]).setRelativeQuaternion(rng.normal(size=4))
    C.setJointState(rng.uniform(-1, 1, C.getJointDimension()))
    return C, tip


def _finite_difference(C: ry.Config, f: Callable[[], np.ndarray], h: float = 1e-6) -> np.ndarray:
    q0 = C.getJointState()
    cols = []
    for i in range(len(q0)):
        dq = np.zeros_like(q0)
        dq[i] = h
        C.setJointState(q0 + dq)
        plus = f()
        C.setJointState(q0 - dq)
        minus = f()
        cols.append((plus - minus) / (2 * h))
    C.setJointState(q0)
    return np.array(cols).T


@pytest.mark.parametrize("seed", range(3))
def test_jacobians_match_finite_differences(seed: int) -> None:
    # behaviour.md §K3 REC: the exact derivative for every joint type.
    C, tip = _chain(np.random.default_rng(seed))
    n = C.getJointDimension()
    assert n == 39
    Jp = tip.get_Jacobian_pos()
    assert Jp.shape == (3, n)
    assert_close(Jp, _finite_difference(C, tip.getPosition), 1e-7, "position Jacobian")
    point = tip.getPosition() + [0.3, -0.2, 0.1]
    local = tip.getRotationMatrix().T @ (point - tip.getPosition())
    assert_close(tip.get_Jacobian_pos(point), _finite_difference(C, lambda: tip.trans_rel2world(local)), 1e-7, "point Jacobian")

    q0 = tip.getQuaternion()

    def rot_vec() -> np.ndarray:
        # rotation vector of X(q) ∘ X(q0)⁻¹ (small angles): ω such that R(q) ≈ exp(ω×) R(q0)
        d = quat_mul(tip.getQuaternion(), q0 * [1, -1, -1, -1])
        return 2 * np.sign(d[0]) * d[1:]

    Jw = tip.get_Jacobian_angular()
    assert Jw.shape == (3, n)
    assert_close(Jw, _finite_difference(C, rot_vec), 1e-7, "angular Jacobian")


def test_mimic_jacobian_adds_into_the_source_column() -> None:
    # behaviour.md §K3: two chained hingeZ, j2 mimicking j1; tip = R(q)e_x + R(2q)e_x.
    C = ry.Config()
    C.addFrame("w")
    j1 = C.addFrame("j1", "w").setJoint(ry.JT.hingeZ)
    o = C.addFrame("o", "j1").setRelativePosition([1, 0, 0])
    C.addFrame("j2", o.name).setJoint(ry.JT.hingeZ, mimic=j1)
    tip = C.addFrame("tip", "j2").setRelativePosition([1, 0, 0])
    q = 0.4
    C.setJointState([q])
    assert_close(tip.getPosition(), [np.cos(q) + np.cos(2 * q), np.sin(q) + np.sin(2 * q), 0], 1e-15)
    expected = [[-np.sin(q) - 2 * np.sin(2 * q)], [np.cos(q) + 2 * np.cos(2 * q)], [0]]
    assert_close(tip.get_Jacobian_pos(), expected, 1e-15)
    assert_close(tip.get_Jacobian_angular(), [[0], [0], [2]], 1e-15)


def test_two_link_jacobian_at_zero() -> None:
    # behaviour.md §K4: hingeX joints under a root turned 180° about z.
    C = ry.Config()
    C.addFile(ry.raiPath("two_link_manipulator.g"))
    ee = C.getFrame("end-effector")
    assert ee is not None
    assert_close(ee.getPosition(), [0, 0, 0.65], 1e-15)
    assert_close(ee.get_Jacobian_pos(), [[0, 0, 0], [0.65, 0.3, 0.03], [0, 0, 0]], 1e-15)
    assert_close(ee.get_Jacobian_angular(), [[-1, -1, -1], [0, 0, 0], [0, 0, 0]], 1e-15)


# ------------------------------------------------------------------ shapes and inertia


SHAPE_SIZES = {
    ry.ST.box: [0.1, 0.2, 0.3],
    ry.ST.sphere: [0.1],
    ry.ST.capsule: [0.3, 0.05],
    ry.ST.cylinder: [0.2, 0.1],
    ry.ST.marker: [0.2],
    ry.ST.ssBox: [0.1, 0.2, 0.3, 0.02],
    ry.ST.ssCylinder: [0.2, 0.1, 0.01],
    ry.ST.ssBoxElip: [0.1, 0.2, 0.3, 0.01, 0.02, 0.03, 0.005],
    ry.ST.quad: [0.1, 0.2],
}


@pytest.mark.parametrize("st", list(SHAPE_SIZES), ids=lambda s: s.name)
def test_set_shape_and_getters(st: ry.ST) -> None:
    C = ry.Config()
    f = C.addFrame("f")
    assert f.getShapeType() is ry.ST.none
    assert f.getSize().shape == (0,)
    assert f.setShape(st, SHAPE_SIZES[st]) == f
    assert f.getShapeType() is st
    assert_close(f.getSize(), SHAPE_SIZES[st], 0.0)
    assert [g.name for g in C.getShapes()] == ["f"]


@pytest.mark.parametrize(("st", "n"), [(ry.ST.box, 3), (ry.ST.sphere, 1), (ry.ST.capsule, 2), (ry.ST.ssBox, 4), (ry.ST.ssCylinder, 3), (ry.ST.ssBoxElip, 7)])
def test_set_shape_wrong_size_names_frame_and_counts(st: ry.ST, n: int) -> None:
    C = ry.Config()
    f = C.addFrame("a")
    with pytest.raises(ValueError, match=rf"frame 'a'.*{st.name}") as e:
        f.setShape(st, [0.5] * (n + 1))
    assert str(n) in str(e.value) and str(n + 1) in str(e.value)
    assert f.getShapeType() is ry.ST.none


def test_ssbox_needs_sides_larger_than_twice_the_radius() -> None:
    f = ry.Config().addFrame("a")
    with pytest.raises(ValueError, match="ssBox"):
        f.setShape(ry.ST.ssBox, [0.1, 0.1, 0.1, 0.1])


def test_color_and_contact() -> None:
    C = ry.Config()
    f = C.addFrame("f").setShape(ry.ST.box, [1, 1, 1])
    assert f.getContact() == 0
    assert f.getColor().shape == (0,)
    for col in ([0.5], [0.5, 0.2], [1, 0, 0], [1, 0, 0, 0.3]):
        f.setColor(col)
        assert_close(f.getColor(), col, 0.0)
    f.setContact(1)
    assert f.getContact() == 1
    f.setContact(-2)
    assert f.getContact() == -2
    m = C.addFrame("m").setShape(ry.ST.marker, [0.1])
    with pytest.raises(ry.RyError, match="marker"):
        m.setContact(1)
    m.setContact(0)
    with pytest.raises(ry.RyError, match="shape"):
        C.addFrame("bare").setContact(1)


def test_mass_and_inertia() -> None:
    C = ry.Config()
    f = C.addFrame("f")
    assert f.getMass() == 0.0
    # behaviour.md §G4.4: no shape -> 1e-4 · m · I
    f.setMass(2.0)
    m, com, inertia = f.getInertia()
    assert m == 2.0 and f.getMass() == 2.0
    assert_close(com, [0, 0, 0], 0.0)
    assert_close(inertia, 2e-4 * np.eye(3), 1e-18)
    g = C.addFrame("g").setShape(ry.ST.sphere, [0.05])
    g.setMass(0.5, np.array([[1, 0.1, 0], [0.1, 2, 0], [0, 0, 3]]))
    assert_close(g.getInertia()[2], [[1, 0.1, 0], [0.1, 2, 0], [0, 0, 3]], 0.0)


def test_mesh_and_point_cloud() -> None:
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    T = np.array([[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]])
    C = ry.Config()
    f = C.addFrame("tet").setMesh(V, T)
    assert f.getShapeType() is ry.ST.mesh
    assert_close(f.getMeshPoints(), V, 0.0)
    assert (f.getMeshTriangles() == T).all()
    pc = C.addFrame("pc").setPointCloud(V)
    assert pc.getShapeType() is ry.ST.pointCloud
    assert_close(pc.getMeshPoints(), V, 0.0)
    assert pc.getMeshTriangles().shape == (0, 3)
    with pytest.raises(ValueError, match="triangles"):
        C.addFrame("bad").setMesh(V, [[0, 1, 9]])


# ------------------------------------------------------------------ tree


def test_set_parent_keeps_q_or_x() -> None:
    # behaviour.md §K1: a root at (5,5,5) re-parented: default -> at the parent (Q = identity);
    # keepAbsolutePose_and_adaptRelativePose=True -> stays.
    C = ry.Config()
    p = C.addFrame("p").setPosition([1, 2, 3]).setQuaternion(rz(0.5))
    r = C.addFrame("r").setPosition([5, 5, 5])
    r.setParent(p)
    assert r.getParent() == p
    assert_close(r.getPose(), p.getPose(), 1e-15)
    r2 = C.addFrame("r2").setPosition([5, 5, 5])
    r2.setParent(p, True)
    assert_close(r2.getPosition(), [5, 5, 5], 1e-14)
    # a non-root keeps its Q by default
    r2.setParent(C.addFrame("far").setPosition([0, 0, 10]))
    assert_close(r2.getPosition(), [4 * np.cos(0.5) + 3 * np.sin(0.5), -4 * np.sin(0.5) + 3 * np.cos(0.5), 12], 1e-14)


def test_set_parent_rejects_loops() -> None:
    C = ry.Config()
    a = C.addFrame("a")
    C.addFrame("b", "a")
    c = C.addFrame("c", "b")
    with pytest.raises(ry.RyError, match="loop"):
        a.setParent(c, checkForLoop=True)
    with pytest.raises(ry.RyError, match="loop"):
        a.setParent(a)
    assert a.getParent() is None


def test_unlink_keeps_world_pose() -> None:
    C = ry.Config()
    C.addFrame("p").setPosition([1, 0, 0]).setQuaternion(rz(1.0))
    c = C.addFrame("c", "p").setRelativePosition([0, 1, 0])
    X = c.getPose()
    assert c.unLink() == c
    assert c.getParent() is None
    assert_close(c.getPose(), X, 1e-15)


def test_children_and_subtree_order() -> None:
    C = ry.Config()
    w = C.addFrame("world")
    C.addFrame("a", "world")
    C.addFrame("b", "world")
    C.addFrame("a1", "a")
    C.addFrame("b1", "b")
    C.addFrame("a2", "a")
    C.addFrame("a11", "a1")
    assert [f.name for f in w.getChildren()] == ["a", "b"]
    # depth first, children in ID order (the reference's order)
    assert [f.name for f in w.getSubtree()] == ["world", "a", "a1", "a11", "a2", "b", "b1"]
    leaf = C.getFrame("a11")
    assert leaf is not None and [f.name for f in leaf.getSubtree()] == ["a11"] and leaf.getChildren() == []


# ------------------------------------------------------------------ attributes


def test_attributes_round_trip_python_values() -> None:
    C = ry.Config()
    f = C.addFrame("f")
    attrs = {"num": 3.5, "int": 2, "text": "hello", "flag": True, "off": False, "arr": [1, 2, 3], "words": ["a", "b"], "logical": {"is_gripper": True}}
    assert f.setAttributes(attrs) == f
    got = f.getAttributes()
    assert got == {**attrs, "int": 2.0}
    assert isinstance(got["num"], float) and isinstance(got["flag"], bool) and isinstance(got["arr"], list)
    f.addAttributes({"extra": 1})
    assert f.getAttributes()["extra"] == 1.0


def test_interpreted_attributes_take_effect() -> None:
    C = ry.Config()
    C.addFrame("w")
    f = C.addFrame("f", "w").setAttributes({"shape": "capsule", "size": [0.3, 0.05], "Q": "t(0 0 1)", "joint": "hingeY", "q": 0.25})
    assert f.getShapeType() is ry.ST.capsule
    assert_close(f.getSize(), [0.3, 0.05], 0.0)
    assert f.getJointType() is ry.JT.hingeY
    assert_close(C.getJointState(), [0.25], 0.0)


def test_as_dict_has_derived_attributes() -> None:
    C = ry.Config()
    C.addFrame("w")
    f = C.addFrame("f", "w").setShape(ry.ST.box, [1, 2, 3]).setColor([1, 0, 0]).setRelativePosition([1, 2, 3])
    f.setContact(1)
    d = f.asDict()
    assert d["shape"] == "box" and d["size"] == [1.0, 2.0, 3.0] and d["color"] == [1.0, 0.0, 0.0] and d["contact"] == 1
    assert d["pose"][:3] == [1.0, 2.0, 3.0]
    j = C.addFrame("j", "w").setJoint(ry.JT.hingeZ, limits=[-1, 1])
    C.setJointState([0.3])
    assert j.asDict() == {"joint": "hingeZ", "limits": [-1.0, 1.0], "q": [0.3]}
    assert f.getAttributes() == {}
    assert j.write().startswith("j (w):")
