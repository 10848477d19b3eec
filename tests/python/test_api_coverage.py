"""robotic 0.4.2's public names all exist in robotic_rs (tests/reference/api.json,
section `names`, recorded by tests/reference/generate_api.py): the ones not implemented
raise `NotImplementedError` naming the call; and the configuration utilities against
robotic's recorded outputs (section `config_utils`)."""

from __future__ import annotations

import enum
import json
from pathlib import Path

import numpy as np
import pytest
import robotic_rs as ry
from robotic_rs._not_implemented import _Unimplemented

API = json.loads((Path(__file__).parents[1] / "reference" / "api.json").read_text())
NAMES = API["names"]["dir"]
# The stdlib module robotic's namespace happens to import, and its two C++ submodules.
NOT_API = {"os", "algo", "calib"}
# Classes whose members exist on instances only: Frame's unimplemented ones come from its
# __getattr__, StepObservation's fields are set by its constructor.
INSTANCES = {"Frame": lambda: ry.Config().addFrame("probe"), "StepObservation": lambda: ry.StepObservation()}


def test_every_public_name_of_robotic_exists() -> None:
    missing = [n for n in NAMES[""] if n not in NOT_API and not hasattr(ry, n)]
    for cls, members in NAMES.items():
        if not cls or cls in NOT_API:
            continue
        ours = getattr(ry, cls)
        if isinstance(ours, type) and issubclass(ours, _Unimplemented):
            continue  # constructing it raises NotImplementedError: no members to reach
        if cls in INSTANCES:
            ours = INSTANCES[cls]()
        member = next(iter(ours), None) if isinstance(ours, type) and issubclass(ours, enum.Enum) else None
        missing += [
            f"{cls}.{m}" for m in members if not hasattr(ours, m) and not (member is not None and hasattr(member, m))
        ]
    assert not missing, missing


@pytest.mark.parametrize(
    "call",
    [
        lambda: ry.Config().writeCollada("x.dae"),
        lambda: ry.Config().makeMeshesSSCvx(),
        lambda: ry.Config().addFrame("f").setTextureFile("x.png"),
        lambda: ry.KOMO().addTimeOptimization(),
        lambda: ry.LGP_Tool(None, None),
        lambda: ry.getArucoImage(3),
        lambda: ry.make_NLP_Problem("SpherePacking"),
    ],
)
def test_unimplemented_calls_name_themselves(call) -> None:
    with pytest.raises(NotImplementedError, match="not implemented in robotic_rs"):
        call()


def test_unknown_frame_attributes_stay_attribute_errors() -> None:
    f = ry.Config().addFrame("f")
    with pytest.raises(AttributeError, match="no attribute 'nonsense'"):
        f.nonsense  # noqa: B018
    assert hasattr(f, "setLines") and not hasattr(f, "nonsense")


def small_config():
    C = ry.Config()
    C.addFrame("a").setShape(ry.ST.box, [0.1, 0.2, 0.3]).setPosition([0, 0, 1]).setMass(1.0)
    C.addFrame("b", "a").setShape(ry.ST.sphere, [0.1]).setRelativePosition([0.1, 0, 0]).setJoint(ry.JT.hingeX)
    C.addFrame("c", "b").setShape(ry.ST.sphere, [0.1]).setRelativePosition([0.1, 0, 0]).setJoint(ry.JT.hingeY)
    return C


def test_yaml_of_a_dict_is_robotics() -> None:
    from robotic_rs._yaml import to_yaml

    ref = API["config_utils"]
    assert to_yaml(ref["asDict"]) == ref["asYaml"]
    assert to_yaml(ref["asDict"], serial=True) == ref["asYaml_serial"]
    C = small_config()
    assert C.asYaml() == to_yaml(C.asDict())


def test_add_dict_round_trips_a_configuration() -> None:
    C = small_config()
    D = ry.Config()
    D.addDict(C.asDict())
    assert D.getFrameNames() == C.getFrameNames()
    assert D.asDict() == C.asDict()
    np.testing.assert_allclose(D.getFrameState(), C.getFrameState(), atol=1e-12)


def test_select_joints_by_subtree_as_robotic() -> None:
    ref = API["config_utils"]
    C = small_config()
    for root in ["a", "b", "c"]:
        C.selectJointsBySubtree(C.getFrame(root))
        assert C.getJointNames() == ref[f"subtree_{root}"]


def test_set_random_moves_joints_by_small_noise_within_limits() -> None:
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    q0 = C.getJointState()
    lim = C.getJointLimits()
    np.random.seed(3)
    D = []
    for _ in range(300):
        C.setJointState(q0)
        C.setRandom()
        q = C.getJointState()
        assert np.all(q >= lim[0] - 1e-12) and np.all(q <= lim[1] + 1e-12)
        D.append(q - q0)
    std = np.std(D, axis=0)
    assert np.all(np.abs(std - 0.01) < 0.0015), std  # robotic's measure 0.0088-0.0108
    with pytest.raises(ValueError, match="one time slice"):
        C.setJointStateSlice(q0, 1)
    C.setJointStateSlice(q0, 0)
    np.testing.assert_array_equal(C.getJointState(), q0)
    assert C.checkConsistency()


def test_komo_slice_reports() -> None:
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    C.addFrame("box").setPosition([-0.25, 0.1, 1.0]).setShape(ry.ST.ssBox, size=[0.06, 0.06, 0.06, 0.005]).setContact(1)
    komo = ry.KOMO(C, 2, 2, 1, True)
    komo.addControlObjective([], 1, 1e-1)
    komo.addObjective([2], ry.FS.positionDiff, ["l_gripper", "box"], ry.OT.eq, [1e1])
    ry.NLP_Solver(komo.nlp(), verbose=0).solve()
    tr = komo.info_objectiveErrorTraces()
    text = komo.info_sliceErrors(3, tr)
    lines = text.splitlines()
    names = komo.info_objectiveNames()
    expected = sorted(((tr[3, i], i) for i in range(len(names)) if tr[3, i] > 0), reverse=True)
    assert [line.split(" ")[1] for line in lines] == [f"#{i}{names[i]}" for _, i in expected]
    assert all(line.startswith("t:3 #") for line in lines)
    # The gripper touches the box at the end: collisions below 0.1 in the last slice.
    coll = komo.info_sliceCollisions(3, 0.1)
    pairs = komo.getConfig(3).getCollisions(0.1)
    assert coll == "".join(f"{a}-{b}: {d:g}\n" for a, b, d in pairs)
    assert "box" in coll
    path = komo.getPath()
    np.random.seed(1)
    komo.initRandom()
    d = komo.getPath() - path
    assert 0.005 < np.std(d) < 0.015


def test_image_viewer_returns_no_key() -> None:
    v = ry.ImageViewer()
    assert v.view(np.zeros((4, 5, 3), dtype=np.uint8)) == 0
    assert v.viewFloat(np.ones((4, 5))) == 0 and v.image.shape == (4, 5)
    with pytest.raises(ValueError, match="H × W"):
        v.viewFloat(np.ones(3))
