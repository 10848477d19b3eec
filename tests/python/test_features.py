"""`C.eval` against the numbers recorded from the real robotic 0.4.2 (features.json).

Every recorded case is compared: values to 1e-6, Jacobians to 1e-6, shapes equal, except
that J is always d × n here (RAI returns J of shape (0,) when the feature or the joint
vector is empty, which breaks code that stacks Jacobians). The exceptions are the
documented ones, each decided by a rule below rather than by a list of cases:

* pairs whose convex cores intersect: RAI then reports the distance −(r_A + r_B) (the radii
  only, its deep-penetration approximation), we report the true penetration, so ours is
  deeper (box–table: ours is the minimal translation, checked in closed form in
  test_collisions.py). Their Jacobians and vector/normal/witness points are not compared.
* pairCollision_vector / normal / p1 / p2: values when separated (behaviour.md §F2.3 and
  tests/reference/README.md: in penetration compare only negDistance), never Jacobians
  (RAI's are approximations; ours hold the witness points fixed on their frames).
* witness points of parallel shapes (face to face, parallel capsules) are not unique, and
  the distance of parallel capsules has a kink: p1/p2 values and the negDistance J are not
  compared there.
* oppose: RAI's J agrees with finite differences; ours does only while the witness points
  do not slide (see test_oppose_jacobian).
* features robotic_rs does not provide (opposeCentral, contactConstraints, energy,
  EqCenterOfMass) must raise a clean RyError; qItself/jointState, which raise in RAI,
  follow behaviour.md §F2.2's recommendation.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
import robotic_rs as ry
from conftest import assert_close, load_reference

TOL = 1e-6
PAIR_FS = {
    "negDistance",
    "pairCollision_negScalar",
    "pairCollision_vector",
    "pairCollision_normal",
    "pairCollision_p1",
    "pairCollision_p2",
}
DISTANCE_FS = {"negDistance", "pairCollision_negScalar"}
NOT_PROVIDED = {"opposeCentral", "contactConstraints", "energy", "EqCenterOfMass"}
# RAI raises for these in C.eval; behaviour.md §F2.2 recommends values instead.
RECOMMENDED_INSTEAD_OF_ERROR = {"qItself", "jointState"}


@pytest.fixture(scope="module")
def ref() -> dict[str, Any]:
    return load_reference("features")


def feature_config(box_contact: bool = False) -> ry.Config:
    """features.json's protocol: pandaSingle + root ssBox `box` + marker `target`."""
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    box = C.addFrame("box").setPosition([0.4, 0.1, 0.5]).setQuaternion([1, 0.2, 0.3, 0.1])
    box.setShape(ry.ST.ssBox, [0.2, 0.3, 0.1, 0.02])
    if box_contact:
        box.setContact(1)
    C.addFrame("target", "table").setShape(ry.ST.marker, [0.1]).setRelativePosition([0.0, 0.3, 0.3])
    return C


@pytest.fixture(scope="module")
def C(ref: dict[str, Any]) -> ry.Config:
    C = feature_config()
    assert C.getFrameNames() == ref["frame_names"]
    return C


def frame(C: ry.Config, name: str) -> ry.Frame:
    f = C.getFrame(name)
    assert f is not None, name
    return f


def radius(C: ry.Config, name: str) -> float:
    """The swept-sphere radius of a frame's shape (behaviour.md §K5); 0 for cores without one."""
    f = frame(C, name)
    st, size = f.getShapeType(), np.asarray(f.getSize(), dtype=float)
    if st == ry.ST.sphere:
        return float(size[0])
    if st == ry.ST.capsule:
        return float(size[1])
    if st == ry.ST.ssBox:
        return float(size[3])
    return 0.0


def cores_intersect_in_rai(C: ry.Config, pair: list[str], rai_neg_distance: float) -> bool:
    """RAI reports exactly −d = r_A + r_B when the cores intersect (it ignores their overlap)."""
    return rai_neg_distance > 0 and abs(rai_neg_distance - radius(C, pair[0]) - radius(C, pair[1])) < 1e-6


def parallel(C: ry.Config, pair: list[str]) -> bool:
    """Both frames' z axes parallel: face-to-face boxes, parallel capsules (non-unique witnesses)."""
    za = C.eval(ry.FS.vectorZ, [pair[0]])[0]
    zb = C.eval(ry.FS.vectorZ, [pair[1]])[0]
    return bool(abs(abs(za @ zb) - 1.0) < 1e-9)


def call(C: ry.Config, case: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    kw = {k: case[k] for k in ("scale", "target", "order") if case.get(k) is not None}
    return C.eval(getattr(ry.FS, case["fs"]), case["frames"], **kw)


def expected_J_shape(C: ry.Config, case: dict[str, Any]) -> tuple[int, ...]:
    """The recorded shape, with RAI's (0,) for an empty J read as d × n."""
    shape = tuple(case["J_shape"])
    if shape == (0,):
        return (len(case["y"]), C.getJointDimension())
    return shape


def compare_case(C: ry.Config, case: dict[str, Any], what: str, compare_J: bool = True) -> None:
    y, J = call(C, case)
    assert_close(y, case["y"], TOL, f"{what}: y")
    shape = expected_J_shape(C, case)
    assert np.shape(J) == shape, f"{what}: J shape {np.shape(J)} vs {shape}"
    if compare_J:
        assert_close(J, np.reshape(case["J"], shape), TOL, f"{what}: J")


def rai_distances(state: dict[str, Any]) -> dict[tuple[str, ...], float]:
    return {tuple(c["frames"]): c["y"][0] for c in state["features"] if c["fs"] == "negDistance" and "y" in c}


@pytest.mark.parametrize("si", range(6))
def test_recorded_features(C: ry.Config, ref: dict[str, Any], si: int) -> None:
    state = ref["states"][si]
    C.setJointState(state["q"])
    nd = rai_distances(state)
    counted = {"full": 0, "value": 0, "deeper": 0}
    for case in state["features"]:
        fs, frames = case["fs"], case["frames"]
        what = f"state {si}: {fs}{frames}"
        if fs in NOT_PROVIDED or "y" not in case or fs in RECOMMENDED_INSTEAD_OF_ERROR or fs == "oppose":
            continue  # the tests below
        if fs not in PAIR_FS:
            compare_case(C, case, what)
            counted["full"] += 1
            continue
        rai_nd = nd[tuple(frames)]
        y, J = call(C, case)
        assert np.shape(J) == expected_J_shape(C, case), what
        if cores_intersect_in_rai(C, frames, rai_nd):
            if fs in DISTANCE_FS:
                assert y[0] >= case["y"][0] - 1e-9, f"{what}: ours {y[0]} is not deeper than RAI's {case['y'][0]}"
                counted["deeper"] += 1
            continue
        if fs in DISTANCE_FS:
            compare_J = not (parallel(C, frames) and all(frame(C, f).getShapeType() == ry.ST.capsule for f in frames))
            compare_case(C, case, what, compare_J=compare_J)
            counted["full" if compare_J else "value"] += 1
        elif rai_nd < 0:  # separated: values only
            if fs in ("pairCollision_p1", "pairCollision_p2") and parallel(C, frames):
                continue
            assert_close(y, case["y"], TOL, f"{what}: y")
            counted["value"] += 1
    assert counted["full"] > 150 and counted["value"] > 20 and counted["deeper"] >= 2, counted


def test_recorded_errors_are_raised(C: ry.Config, ref: dict[str, Any]) -> None:
    """Every call RAI refuses is refused here too (RuntimeError, or ValueError for shapes)."""
    n = 0
    for state in ref["states"]:
        C.setJointState(state["q"])
        for case in state["features"]:
            if "error" not in case or case["fs"] in RECOMMENDED_INSTEAD_OF_ERROR:
                continue
            with pytest.raises((RuntimeError, ValueError)):
                call(C, case)
            n += 1
    assert n >= 6 * 10


def test_not_provided_features_raise_cleanly(C: ry.Config) -> None:
    for name in sorted(NOT_PROVIDED | {"totalForce", "physics", "transAccelerations", "transVelocities"}):
        with pytest.raises(ry.RyError) as e:
            C.eval(getattr(ry.FS, name), ["l_gripper", "l_finger1", "box"])
        assert "internal error" not in str(e.value), name


def test_standing_above_raises_a_clean_error(C: ry.Config) -> None:
    """RAI 0.4.2 exits the process here (behaviour.md §F2.4); we raise."""
    for frames in ([], ["l_gripper"], ["l_gripper", "box"]):
        with pytest.raises(ry.RyError, match="standingAbove") as e:
            C.eval(ry.FS.standingAbove, frames)
        assert "internal error" not in str(e.value)


def test_q_itself_as_recommended(C: ry.Config, ref: dict[str, Any]) -> None:
    """behaviour.md §F2.2 REC: qItself with [] is (q, I); with joint names the selected rows."""
    for state in ref["states"]:
        q = np.asarray(state["q"])
        C.setJointState(q)
        for fs in (ry.FS.qItself, ry.FS.jointState):
            y, J = C.eval(fs, [])
            assert_close(y, q, 0.0, "qItself y")
            assert_close(J, np.eye(7), 0.0, "qItself J")
            y, J = C.eval(fs, ["l_panda_joint4", "l_panda_joint1"])
            assert_close(y, q[[3, 0]], 0.0, "qItself[names] y")
            assert_close(J, np.eye(7)[[3, 0]], 0.0, "qItself[names] J")


def finite_differences(C: ry.Config, fs: Any, frames: list[str], h: float = 1e-6) -> np.ndarray:
    q0 = C.getJointState()
    cols = []
    for i in range(len(q0)):
        dq = np.zeros_like(q0)
        dq[i] = h
        C.setJointState(q0 + dq)
        yp = C.eval(fs, frames)[0]
        C.setJointState(q0 - dq)
        ym = C.eval(fs, frames)[0]
        cols.append((yp - ym) / (2 * h))
    C.setJointState(q0)
    return np.array(cols).T


# States 4 and 5 have the finger and box cores sliding (vertex–face contact): the Jacobian
# must follow the witness points, not hold them fixed.
@pytest.mark.parametrize("si", range(6))
def test_oppose_jacobian(C: ry.Config, ref: dict[str, Any], si: int) -> None:
    state = ref["states"][si]
    C.setJointState(state["q"])
    (case,) = [c for c in state["features"] if c["fs"] == "oppose" and "y" in c]
    y, J = call(C, case)
    assert_close(y, case["y"], TOL, "oppose y")
    fd = finite_differences(C, ry.FS.oppose, case["frames"])
    assert_close(case["J"], fd, 1e-6, "RAI's oppose J vs finite differences of our values")
    assert_close(J, case["J"], TOL, "oppose J")


def test_not_provided_features_were_recorded(ref: dict[str, Any]) -> None:
    """The recording has values for them (RAI's force model): we deliberately do not match."""
    recorded = {c["fs"] for s in ref["states"] for c in s["features"] if "y" in c}
    assert NOT_PROVIDED <= recorded


@pytest.mark.parametrize("si", range(6))
def test_scale_and_target_cases(
    C: ry.Config, ref: dict[str, Any], si: int, capfd: pytest.CaptureFixture[str]
) -> None:
    state = ref["states"][si]
    C.setJointState(state["q"])
    for case in state["scale_target_cases"]:
        what = f"state {si}: {case['fs']}{case['frames']} scale={case['scale']} target={case['target']} order={case['order']}"
        bare = isinstance(case["scale"], float) or isinstance(case["target"], float)
        if "error" in case:
            expected = ValueError if case["scale"] is not None else ry.RyError
            with pytest.raises(expected):
                call(C, case)
            continue
        if bare:
            # A bare float is ignored as in RAI (behaviour.md §F1), with a warning on stderr.
            capfd.readouterr()
            compare_case(C, case, what)
            err = capfd.readouterr().err
            assert "-- robotic_rs warning:" in err and "ignored" in err, err
        else:
            compare_case(C, case, what)


def test_bad_scale_names_expected_and_given(C: ry.Config) -> None:
    with pytest.raises(ValueError, match=r"expected.*3.*given 2"):
        C.eval(ry.FS.position, ["l_gripper"], scale=[1.0, 2.0])
    with pytest.raises(ValueError, match=r"given 4"):
        C.eval(ry.FS.position, ["l_gripper"], scale=[[1.0, 0.0], [0.0, 1.0]])
    with pytest.raises(ValueError, match=r"target.*given 2"):
        C.eval(ry.FS.position, ["l_gripper"], target=[1.0, 2.0])


def test_wrong_number_of_frames(C: ry.Config) -> None:
    """ValueError naming the expected and the given number of frames (RAI: CHECK_EQ 'F.N')."""
    for fs, frames, expected in [
        (ry.FS.positionDiff, ["l_gripper"], 2),
        (ry.FS.position, ["l_gripper", "box"], 1),
        (ry.FS.negDistance, ["l_gripper"], 2),
        (ry.FS.oppose, ["l_gripper", "box"], 3),
        (ry.FS.insideBox, ["l_gripper", "box", "table"], 2),
    ]:
        with pytest.raises(ValueError, match=rf"expected {expected}\b.*given {len(frames)}"):
            C.eval(fs, frames)


def test_unknown_frame_is_named(C: ry.Config) -> None:
    with pytest.raises(ry.FrameNotFoundError, match="frame name 'zz' doesn't exist"):
        C.eval(ry.FS.positionDiff, ["l_gripper", "zz"])
    with pytest.raises(RuntimeError, match="zz"):
        C.eval(ry.FS.negDistance, ["zz", "box"])


def test_order_above_zero_raises(C: ry.Config) -> None:
    for order in (1, 2):
        with pytest.raises(ry.RyError):
            C.eval(ry.FS.position, ["l_gripper"], order=order)
    y0, _ = C.eval(ry.FS.position, ["l_gripper"], order=0)
    y1, _ = C.eval(ry.FS.position, ["l_gripper"], order=-1)
    assert_close(y0, y1, 0.0)
    with pytest.raises(ry.RyError):
        C.eval(ry.FS.angularVel, ["l_gripper"])


def test_degenerate_shapes() -> None:
    """J is d × n also when d = 0 or n = 0 (RAI returns shape (0,) there; behaviour.md §F1)."""
    C = feature_config()
    y, J = C.eval(ry.FS.qQuaternionNorms, [])
    assert np.shape(y) == (0,) and np.shape(J) == (0, C.getJointDimension())
    y, J = C.eval(ry.FS.qItself, ["world"])
    assert np.shape(y) == (0,) and np.shape(J) == (0, C.getJointDimension())
    D = ry.Config()
    D.addFrame("a").setPosition([1.0, 2.0, 3.0])
    y, J = D.eval(ry.FS.position, ["a"])
    assert_close(y, [1.0, 2.0, 3.0], 0.0)
    assert np.shape(J) == (3, 0)


# ------------------------------------------------------------------------ spec examples


def panda_with_b() -> ry.Config:
    C = ry.Config()
    C.addFile(ry.raiPath("panda/panda.g"))
    B = C.addFrame("B").setPosition([0.4, 0.1, 0.5]).setQuaternion([1, 0.2, 0.3, 0.1])
    B.setShape(ry.ST.ssBox, [0.2, 0.3, 0.1, 0.02])
    return C


def test_spec_example_panda_gripper_b(ref: dict[str, Any]) -> None:
    rec = ref["spec_examples"]["panda_gripper_B"]
    C = panda_with_b()
    assert_close(C.getJointState(), rec["q"], 1e-12, "q")
    assert_close(frame(C, "B").getQuaternion(), rec["B_quaternion"], 1e-12, "q_B")
    assert_close(frame(C, "gripper").getQuaternion(), rec["gripper_quaternion"], 1e-9, "q_A (raw sign)")
    for case in rec["features"] + rec["scale_target_cases"]:
        compare_case(C, case, f"{case['fs']}{case['frames']} scale={case.get('scale')} target={case.get('target')}")


def sphere_scene() -> ry.Config:
    D = ry.Config()
    D.addFrame("base")
    D.addFrame("sphere", "base").setJoint(ry.JT.trans3).setShape(ry.ST.sphere, [0.05])
    D.addFrame("box").setShape(ry.ST.ssBox, [0.4, 0.2, 0.1, 0.02])
    D.addFrame("capsule").setShape(ry.ST.capsule, [0.4, 0.05])
    D.addFrame("cylinder").setShape(ry.ST.cylinder, [0.4, 0.05])
    return D


def test_spec_example_sphere_on_trans3(ref: dict[str, Any]) -> None:
    D = sphere_scene()
    for case in ref["spec_examples"]["sphere_on_trans3"]["cases"]:
        D.setJointState(case["sphere_at"])
        frames = ["sphere", case["other"]]
        what = f"sphere at {case['sphere_at']} vs {case['other']}"
        separated = case["negDistance"]["y"][0] < 0
        for fs in ("insideBox", "aboveBox"):
            if fs in case:
                compare_case(D, {"fs": fs, "frames": frames, **case[fs]}, f"{what}: {fs}")
        for fs in ("negDistance", "pairCollision_negScalar"):
            rec = {"fs": fs, "frames": frames, **case[fs]}
            if cores_intersect_in_rai(D, frames, case[fs]["y"][0]):
                # The sphere centre lies inside the box core, 2 cm below its top face: the
                # minimal translation out is 0.02 + r_box 0.02 + r_sphere 0.05 (RAI: 0.07).
                assert case["sphere_at"] == [0.05, 0.02, 0.01]
                assert_close(D.eval(getattr(ry.FS, fs), frames)[0], [0.09], 1e-12, f"{what}: {fs}")
                continue
            compare_case(D, rec, f"{what}: {fs}")
        for fs in ("pairCollision_vector", "pairCollision_normal", "pairCollision_p1", "pairCollision_p2"):
            y, J = D.eval(getattr(ry.FS, fs), frames)
            assert np.shape(J) == expected_J_shape(D, case[fs])
            if separated:
                # RAI's witness points carry ~1e-7 noise here (README: 1e-4 when separated).
                assert_close(y, case[fs]["y"], 1e-4, f"{what}: {fs}")
