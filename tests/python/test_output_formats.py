"""Output formats as robotic prints them (tests/reference/api.json, section `formats`,
recorded by tests/reference/generate_api.py): `Frame.getAttributes()`/`asDict()` of a
small scene of our own and of frames built by calls (keys, their order, values),
`JT.__members__`' order, `compiled()`'s form, and what the physics engine prints when
`Simulation(..., verbose=1)` or a simulated `BotOp` starts."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
import robotic_rs as ry

REF = json.loads((Path(__file__).parents[1] / "reference" / "api.json").read_text())["formats"]
PHYSICS_PREFIX = "-- robotic_rs physics:"
# Inertias that the file does not give (mass only): ours are the shapes' exact thin-shell
# tensors, robotic's come from its triangulated surface, 1.5-3% smaller (a sphere's
# 2/3 m r² = 3.333e-4 for m 0.2, r 0.05; robotic 3.282e-4): docs/behaviour.md §A3.
DEFAULT_INERTIA_RTOL = 0.04
NUMBER = re.compile(r"-?\d+\.?\d*(?:e-?\d+)?")


def assert_same_dict(ours: dict, ref: dict, where: str) -> None:
    """Same keys in the same order; numbers within 1e-9 (default inertias within
    DEFAULT_INERTIA_RTOL); file tokens by file name."""
    assert list(ours) == list(ref), where
    for key, value in ref.items():
        got = ours[key]
        if isinstance(value, str) and value.startswith("<"):
            assert isinstance(got, str) and got.startswith("<") and got.endswith(">"), (where, key, got)
            assert Path(got[1:-1]).name == Path(value[1:-1]).name, (where, key, got)
        elif isinstance(value, list) and value and not isinstance(value[0], str):
            rtol = DEFAULT_INERTIA_RTOL if key == "inertia" and where in DEFAULT_INERTIA else 1e-9
            np.testing.assert_allclose(got, value, rtol=rtol, atol=1e-12, err_msg=f"{where}: {key}")
        elif isinstance(value, dict):
            assert_same_dict(got, value, f"{where}.{key}")
        else:
            assert got == value and type(got) is type(value), (where, key, got, value)


# Frames with a mass but no inertia given.
DEFAULT_INERTIA = {"j1", "obj", "massive"}


@pytest.fixture
def scene(tmp_path: Path):
    (tmp_path / "formats.g").write_text(REF["g_text"])
    (tmp_path / "tetra.ply").write_text(REF["tetra_ply"])
    C = ry.Config()
    C.addFile(str(tmp_path / "formats.g"))
    return C


def test_the_scene_has_robotics_frames(scene) -> None:
    assert scene.getFrameNames() == list(REF["frames"])


@pytest.mark.parametrize("name", list(REF["frames"]))
def test_as_dict_as_robotics(scene, name: str) -> None:
    ref = dict(REF["frames"][name]["asDict"])
    ours = scene.getFrame(name).asDict()
    if name == "base":
        # robotic drops the pose of a rigid-joint frame (`Q: "t(0 -.2 .05) d(90 0 0 1)"`),
        # so its asDict cannot rebuild the frame; ours keeps it (docs/behaviour.md §A3).
        pose = ours.pop("pose")
        np.testing.assert_allclose(pose, [0, -0.2, 0.05, 0.7071067811865476, 0, 0, 0.7071067811865475], atol=1e-12)
    assert_same_dict(ours, ref, name)


@pytest.mark.parametrize("name", list(REF["frames"]))
def test_get_attributes_as_robotics(scene, name: str) -> None:
    ours = scene.getFrame(name).getAttributes()
    if name == "finger2":  # robotic's attributes lose the `mimic` it resolved; ours keep it
        assert ours.pop("mimic") == "finger"
    assert_same_dict(ours, REF["frames"][name]["getAttributes"], name)


def test_as_yaml_as_robotics(scene, tmp_path: Path) -> None:
    ours = scene.asYaml().replace(str(tmp_path), "<dir>").splitlines()
    ref = re.sub(r"</[^>]*/tetra\.ply>", "<<dir>/tetra.ply>", REF["asYaml"]).splitlines()
    assert len(ours) == len(ref)
    for a, b in zip(ours, ref):
        if b.startswith("base(table)"):  # our pose of the rigid-joint frame (see above)
            assert a == "base(table): {pose: [0., -0.2, 0.05, 0.70710678, 0., 0., 0.70710678], joint: rigid, multibody: True}"
            continue
        assert NUMBER.sub("#", a) == NUMBER.sub("#", b), (a, b)
        rtol = DEFAULT_INERTIA_RTOL if "inertia" in a else 1e-7
        np.testing.assert_allclose([float(x) for x in NUMBER.findall(a)], [float(x) for x in NUMBER.findall(b)], rtol=rtol)


def test_as_yaml_flows_frames_of_at_most_three_entries() -> None:
    # robotic: 3 long entries stay on one line, 4 short ones make a block
    C = ry.Config()
    C.addFrame("a").setShape(ry.ST.sphere, [0.1]).setContact(1).setColor([1, 0, 0])
    C.addFrame("c").setPosition([0.123456789, 0.23456789, 0.3456789]).setQuaternion([0.1, 0.2, 0.3, 0.9]).setShape(
        ry.ST.box, [0.123456, 0.234567, 0.345678]
    )
    lines = C.asYaml().splitlines()
    assert lines[:5] == ["a:", "  shape: sphere", "  size: [0.1]", "  color: [1., 0., 0.]", "  contact: 1"]
    assert lines[5].startswith("c: {pose: [0.12345679, 0.23456789, 0.3456789, 0.10259784,") and len(lines) == 6


def test_frames_built_by_calls_as_robotics() -> None:
    D = ry.Config()
    D.addFrame("plain").setPosition([1, 2, 3])
    D.addFrame("turned").setPosition([1, 2, 3]).setQuaternion([0.8, 0.6, 0, 0])
    D.addFrame("massive").setShape(ry.ST.box, [0.1, 0.2, 0.3]).setMass(2.0)
    D.addFrame("hinge", "plain").setJoint(ry.JT.hingeX).setShape(ry.ST.sphere, [0.1]).setContact(1)
    for name, ref in REF["built"].items():
        assert_same_dict(D.getFrame(name).asDict(), ref["asDict"], name)
        assert_same_dict(D.getFrame(name).getAttributes(), ref["getAttributes"], name)


def test_as_dict_round_trips(scene, tmp_path: Path) -> None:
    # The shorter forms (3-number poses and inertias, no q at zero, a mesh file standing
    # for its shape) read back to the same scene.
    D = ry.Config()
    D.addDict(scene.asDict())
    assert D.getFrameNames() == scene.getFrameNames()
    np.testing.assert_allclose(D.getFrameState(), scene.getFrameState(), atol=1e-12)
    np.testing.assert_allclose(D.getJointState(), scene.getJointState(), atol=1e-12)
    assert D.asDict() == scene.asDict()
    np.testing.assert_array_equal(D.getFrame("finger").getMeshPoints(), scene.getFrame("finger").getMeshPoints())
    assert D.getFrame("finger").getShapeType() == ry.ST.mesh
    np.testing.assert_allclose(D.getFrame("j2").getInertia()[1], scene.getFrame("j2").getInertia()[1])


def test_jt_members_in_robotics_order() -> None:
    assert list(ry.JT.__members__) == REF["jt_members"]
    assert ry.JT.hinge.value == 7 and ry.JT["hinge"] is ry.JT.hinge


def test_compiled_has_robotics_form() -> None:
    form = r"compile time: [A-Z][a-z]{2} [ \d]\d \d{4} \d{2}:\d{2}:\d{2}"
    assert re.fullmatch(form, REF["compiled"])
    assert re.fullmatch(form, ry.compiled()), ry.compiled()


def panda_with_box():
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    C.addFrame("box").setShape(ry.ST.box, [0.1, 0.1, 0.1]).setPosition([0.3, 0.3, 0.8]).setMass(0.2).setContact(1)
    return C


def test_simulation_verbose_prints_the_physics_scene(capsys) -> None:
    ref = REF["physics_log"]
    ry.Simulation(panda_with_box(), ry.SimulationEngine.physx, verbose=0)
    assert capsys.readouterr().out == ""  # robotic: nothing either
    ry.Simulation(panda_with_box(), ry.SimulationEngine.kinematic, verbose=1)
    assert capsys.readouterr().out == ""
    ry.Simulation(panda_with_box(), ry.SimulationEngine.physx, verbose=1)
    out = capsys.readouterr().out
    lines = out.splitlines()
    assert lines and all(line.startswith(PHYSICS_PREFIX) for line in lines), out
    # robotic's engine makes the same links of the same kinds from this scene
    for link, entry in ref["verbose1"]["links"].items():
        assert f"link '{link}' {entry['kind']}" in out, (link, out)
        assert f"shapes [{', '.join(entry['shapes'])}]" in out
    for base in ref["verbose1"]["bases"]:
        assert f"fixed base '{base}'" in out
    driven = re.search(r"driven joints \[([^]]*)\]", out)
    assert driven and driven.group(1).split(", ") == ref["verbose1"]["articulation_joints"]


def test_botsim_verbose_prints_the_physics_scene(capsys) -> None:
    ry.params_add({"botsim/verbose": 0})
    try:
        bot = ry.BotOp(panda_with_box(), useRealRobot=False)
        del bot
        assert PHYSICS_PREFIX not in capsys.readouterr().out
        ry.params_add({"botsim/verbose": 1})
        bot = ry.BotOp(panda_with_box(), useRealRobot=False)
        del bot
        out = capsys.readouterr().out
        assert f"{PHYSICS_PREFIX} link 'world' static, shapes [table]" in out, out
    finally:
        ry.params_add({"botsim/verbose": 1})


def test_set_mass_registers_the_inertia_parameters_as_robotics(capsys) -> None:
    # robotic's default inertia queries defaultMassDensity and minInertiaDiagonal, so they
    # print from then on, ahead of later groups (ext_physx_simulation's params_print).
    ref = REF["setmass_params"]
    ry.params_clear()
    try:
        C = ry.Config()
        C.addFrame("a").setShape(ry.ST.box, [0.1, 0.1, 0.1]).setMass(1, [1, 0, 0, 0, 1, 0, 0, 0, 1])
        capsys.readouterr()
        ry.params_print()
        assert capsys.readouterr().out.splitlines() == ref["explicit"]
        C.addFrame("ball").setShape(ry.ST.sphere, [0.2]).setMass(0.1)
        ry.params_print()
        assert capsys.readouterr().out.splitlines() == ref["default"]
    finally:
        ry.params_clear()


def test_neg_distance_of_a_shape_with_itself_has_a_zero_jacobian() -> None:
    # config_1_intro: robotic prints (array([0.14]), array([[-0., ..., -0.]])): the capsule's
    # penetration with itself is its diameter, and it does not move with q.
    C = ry.Config()
    C.addFile(ry.raiPath("panda/panda.g"))
    y, J = C.eval(ry.FS.negDistance, ["panda_coll7", "panda_coll7"])
    assert y == pytest.approx([2 * C.getFrame("panda_coll7").getSize()[1]], abs=1e-12)
    assert J.shape == (1, C.getJointDimension()) and not np.any(J)
