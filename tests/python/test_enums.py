"""The enums (behaviour.md §A "Enums"): member names and values, aliases, `__members__`,
str/repr/int, and that the native layer takes and returns them."""

from __future__ import annotations

import enum

import pytest
import robotic_rs as ry

# behaviour.md §A, in the order listed there (values as in robotic 0.4.2).
EXPECTED: dict[str, dict[str, int]] = {
    "FS": {
        "position": 0, "positionDiff": 1, "positionRel": 2, "quaternion": 3, "quaternionDiff": 4,
        "quaternionRel": 5, "pose": 6, "poseDiff": 7, "poseRel": 8, "vectorX": 9, "vectorXDiff": 10,
        "vectorXRel": 11, "vectorY": 12, "vectorYDiff": 13, "vectorYRel": 14, "vectorZ": 15,
        "vectorZDiff": 16, "vectorZRel": 17, "scalarProductXX": 18, "scalarProductXY": 19,
        "scalarProductXZ": 20, "scalarProductYX": 21, "scalarProductYY": 22, "scalarProductYZ": 23,
        "scalarProductZZ": 24, "gazeAt": 25, "angularVel": 26, "accumulatedCollisions": 27,
        "jointLimits": 28, "distance": 29, "negDistance": 29, "oppose": 30, "qItself": 31,
        "jointState": 31, "aboveBox": 33, "insideBox": 34, "pairCollision_negScalar": 35,
        "pairCollision_vector": 36, "pairCollision_normal": 37, "pairCollision_p1": 38,
        "pairCollision_p2": 39, "standingAbove": 40, "totalForce": 41, "physics": 42,
        "contactConstraints": 43, "energy": 44, "EqCenterOfMass": 45, "transAccelerations": 46,
        "transVelocities": 47, "qQuaternionNorms": 48, "opposeCentral": 49, "linangVel": 50,
        "AlignXWithDiff": 51, "AlignYWithDiff": 52,
    },
    "ST": {
        "none": -1, "box": 0, "sphere": 1, "capsule": 2, "mesh": 3, "cylinder": 4, "marker": 5,
        "pointCloud": 6, "ssCvx": 7, "ssBox": 8, "ssCylinder": 9, "ssBoxElip": 10, "quad": 11,
        "camera": 12, "sdf": 13,
    },
    "JT": {
        "none": 0, "hingeX": 1, "hingeY": 2, "hingeZ": 3, "transX": 4, "transY": 5, "transZ": 6,
        "hinge": 7, "transXY": 9, "trans3": 10, "transXYPhi": 11, "transYPhi": 12, "universal": 13,
        "rigid": 14, "quatBall": 15, "phiTransXY": 16, "XBall": 17, "free": 18, "generic": 19, "tau": 20,
    },
    "OT": {"f": 0, "sos": 1, "ineq": 2, "eq": 3, "ineqB": 4, "ineqP": 5, "none": 6},
    "OptMethod": {
        "none": 0, "GradientDescent": 1, "Rprop": 2, "LBFGS": 3, "Newton": 4, "AugmentedLag": 5,
        "LogBarrier": 6, "slackGN_logBarrier": 7, "SquaredPenalty": 8, "singleSquaredPenalty": 9,
        "slackGN": 10, "NLopt": 11, "Ipopt": 12, "slackGN_Ipopt": 13, "Ceres": 14, "LSBO": 15,
        "greedy": 16, "NelderMead": 17, "CMA": 18, "LS_CMA": 19, "ES": 20,
    },
    "ArgWord": {"_left": 0, "_right": 1, "_sequence": 2, "_path": 3},
    "ControlMode": {"none": 0, "position": 1, "velocity": 2, "acceleration": 3, "spline": 5},
    "SimulationEngine": {"physx": 1, "bullet": 2, "kinematic": 3},
}

ALIASES = {("FS", "negDistance"): "distance", ("FS", "jointState"): "qItself"}


@pytest.mark.parametrize("name", list(EXPECTED))
def test_members_and_values(name: str) -> None:
    E = getattr(ry, name)
    members = {k: int(v) for k, v in E.__members__.items()}
    assert members == EXPECTED[name]
    for k, v in EXPECTED[name].items():
        m = getattr(E, k)
        assert m.value == v and int(m) == v and m == v
        assert E(v) == m
        assert m.name == ALIASES.get((name, k), k)


@pytest.mark.parametrize("name", list(EXPECTED))
def test_str_repr_format(name: str) -> None:
    E = getattr(ry, name)
    for k in EXPECTED[name]:
        m = getattr(E, k)
        canonical = ALIASES.get((name, k), k)
        assert str(m) == f"{name}.{canonical}"
        assert repr(m) == f"<{name}.{canonical}: {m.value}>"
        assert f"{m}" == f"{name}.{canonical}"
        assert f"{m:>30}" == f"{name}.{canonical}".rjust(30)


def test_aliases_are_the_same_member() -> None:
    assert ry.FS.negDistance == ry.FS.distance
    assert ry.FS.negDistance.name == "distance"
    assert ry.FS.jointState == ry.FS.qItself
    assert ry.FS.jointState.name == "qItself"
    assert "negDistance" in ry.FS.__members__ and "jointState" in ry.FS.__members__
    assert len(ry.FS.__members__) == 54


def test_enums_are_int_enums() -> None:
    for name in EXPECTED:
        E = getattr(ry, name)
        assert issubclass(E, enum.IntEnum)
    assert isinstance(ry.ST.ssBox, int)
    assert ry.ST.ssBox + 1 == 9
    assert sorted(ry.ST.__members__.keys())[:3] == ["box", "camera", "capsule"]
    with pytest.raises(ValueError):
        ry.ST(99)
    with pytest.raises(AttributeError):
        _ = ry.JT.circleZ  # type: ignore[attr-defined]  # C++ only (behaviour.md §K3)


def test_module_level_gripper_selectors() -> None:
    assert ry._left is ry.ArgWord._left
    assert ry._right is ry.ArgWord._right
    assert str(ry._left) == "ArgWord._left"


def test_native_layer_takes_and_returns_members() -> None:
    C = ry.Config()
    C.addFrame("w")
    f = C.addFrame("f", "w").setShape(ry.ST.ssBox, [0.1, 0.1, 0.1, 0.01]).setJoint(ry.JT.transZ)
    st = f.getShapeType()
    jt = f.getJointType()
    assert st is ry.ST.ssBox and jt is ry.JT.transZ
    assert str(st) == "ST.ssBox" and repr(jt) == "<JT.transZ: 6>"
    g = C.addFrame("g").setShape(8, [0.1, 0.1, 0.1, 0.01])  # a plain int works as well
    assert g.getShapeType() is ry.ST.ssBox
    assert C.addFrame("h").getShapeType() is ry.ST.none
    assert C.getFrame("w").getJointType() is ry.JT.none  # type: ignore[union-attr]
