"""The enums (behaviour.md §A "Enums"): member names and values (as recorded from robotic
0.4.2 in tests/reference/enums.json), aliases, `__members__`, str/repr/int, and that the
native layer takes and returns them."""

from __future__ import annotations

import ast
import enum
import json
from pathlib import Path

import pytest
import robotic_rs as ry
from conftest import REFERENCE_DIR

# Recorded from robotic 0.4.2 by tests/reference/generate_enums.py.
_RECORDED = json.loads((REFERENCE_DIR / "enums.json").read_text())["enums"]
EXPECTED: dict[str, dict[str, int]] = {name: e["members"] for name, e in _RECORDED.items()}
# (enum, member) -> the name an alias prints as.
ALIASES = {
    (name, member): e["canonical"][str(value)]
    for name, e in _RECORDED.items()
    for member, value in e["members"].items()
    if e["canonical"][str(value)] != member
}


def test_the_recording_has_the_aliases_robotic_documents() -> None:
    assert ALIASES == {("FS", "negDistance"): "distance", ("FS", "jointState"): "qItself"}


@pytest.mark.parametrize("name", list(EXPECTED))
def test_members_and_values(name: str) -> None:
    E = getattr(ry, name)
    members = {k: int(v) for k, v in E.__members__.items()}
    assert members == EXPECTED[name]
    assert list(members) == list(EXPECTED[name])  # robotic's order too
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


def test_the_stub_spells_out_the_members_the_module_has() -> None:
    # _enums.pyi lists the members for type checkers (the module builds most of them from
    # the native tables); stubtest does not compare enum members, so this test does.
    tree = ast.parse((Path(ry.__file__).parent / "_enums.pyi").read_text())
    stubs = {
        node.name: {
            t.targets[0].id: ast.literal_eval(t.value)
            for t in node.body
            if isinstance(t, ast.Assign) and isinstance(t.targets[0], ast.Name)
        }
        for node in tree.body
        if isinstance(node, ast.ClassDef) and node.name in EXPECTED
    }
    assert set(stubs) == set(EXPECTED)
    for name, members in stubs.items():
        assert members == {k: int(v) for k, v in getattr(ry, name).__members__.items()}, name
