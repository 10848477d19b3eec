"""`C.write()` read back with `addFile` gives the same configuration: frame names and
parents, frame state, raw quaternions, joint layout/state/limits, shapes, sizes, colors,
contacts, inertia, and the attributes (`asDict`). Shipped models, the g-format fixtures
and hand-built configurations, each at its loaded state and at random joint states."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import robotic_rs as ry
from conftest import (
    FIXTURES_DIR,
    GFORMAT_EXAMPLE,
    PANDA_MODELS,
    TWO_LINK,
    assert_close,
    load_file,
    parent_name,
)

MODEL_FILES = [ry.raiPath(m) for m in (*PANDA_MODELS, TWO_LINK)] + [str(GFORMAT_EXAMPLE)]
FIXTURES = sorted(str(p) for p in (FIXTURES_DIR / "valid").glob("*.g"))

# Written floats are shortest round-trip decimals, so most quantities come back exactly;
# poses are recomputed along the chain, so allow rounding (positions of a few metres).
POSE_TOL = 1e-12


def read_back(C: ry.Config, tmp_path: Path, name: str = "written.g") -> ry.Config:
    p = tmp_path / name
    p.write_text(C.write())
    C2 = ry.Config()
    C2.addFile(str(p))
    return C2


def assert_same_config(C: ry.Config, C2: ry.Config, what: str) -> None:
    assert C2.getFrameNames() == C.getFrameNames(), what
    frames, frames2 = C.getFrames(), C2.getFrames()
    assert [parent_name(f) for f in frames2] == [parent_name(f) for f in frames], what
    assert C2.getJointNames() == C.getJointNames(), what
    assert C2.getJointIDs() == C.getJointIDs(), what
    assert_close(C2.getJointState(), C.getJointState(), 0.0, f"{what}: q")
    assert_close(C2.getJointLimits(), C.getJointLimits(), 0.0, f"{what}: limits")
    assert_close(C2.getFrameState(), C.getFrameState(), POSE_TOL, f"{what}: frame state")
    for f, g in zip(frames, frames2, strict=True):
        w = f"{what}: frame '{f.name}'"
        assert_close(g.getQuaternion(), f.getQuaternion(), POSE_TOL, f"{w} raw quaternion")
        assert_close(g.getRelativePose(), f.getRelativePose(), POSE_TOL, f"{w} relative pose")
        assert g.getJointType() is f.getJointType(), w
        assert_close(g.getJointState(), f.getJointState(), 0.0, f"{w} joint state")
        assert g.getJointQIndex() == f.getJointQIndex(), w
        assert g.getShapeType() is f.getShapeType(), w
        assert_close(g.getSize(), f.getSize(), 0.0, f"{w} size")
        assert_close(g.getColor(), f.getColor(), 0.0, f"{w} color")
        assert g.getContact() == f.getContact(), w
        assert g.getMass() == f.getMass(), w
        assert_close(g.getInertia()[1], f.getInertia()[1], 0.0, f"{w} com")
        assert_close(g.getInertia()[2], f.getInertia()[2], 0.0, f"{w} inertia")
        # every attribute comes back (floats: re-normalized quaternions may move an ulp)
        assert_values_close(g.asDict(), f.asDict(), w)


def assert_values_close(a: object, b: object, what: str) -> None:
    if isinstance(b, dict):
        assert isinstance(a, dict) and list(a) == list(b), f"{what}: keys {a} vs {b}"
        for k in b:
            assert_values_close(a[k], b[k], f"{what}.{k}")
    elif isinstance(b, list) and b and all(isinstance(x, float) for x in b):
        assert_close(a, b, POSE_TOL, what)
    elif isinstance(b, float) and not isinstance(b, bool):
        assert isinstance(a, float) and abs(a - b) <= POSE_TOL, f"{what}: {a} vs {b}"
    else:
        assert a == b, f"{what}: {a!r} vs {b!r}"


def randomize(C: ry.Config, rng: np.random.Generator) -> None:
    lo, hi = C.getJointLimits()
    hi = np.where(hi < lo, lo + 2.0, hi)  # joints without limits: [0, 2]
    C.setJointState(rng.uniform(lo - 0.0, hi))


@pytest.mark.parametrize("path", MODEL_FILES + FIXTURES, ids=lambda p: Path(p).name)
def test_model_round_trip(path: str, tmp_path: Path) -> None:
    C = load_file(path)
    if Path(path).name == "joints.g":
        # A hinge given a translation in Q keeps it only until q is set (behaviour.md §G4.1);
        # write() emits q for joint frames, as RAI does, so normalize the state first.
        C.setJointState(C.getJointState())
    assert_same_config(C, read_back(C, tmp_path), f"{Path(path).name} as loaded")
    rng = np.random.default_rng(0)
    for k in range(3):
        randomize(C, rng)
        assert_same_config(C, read_back(C, tmp_path, f"w{k}.g"), f"{Path(path).name} random q {k}")


@pytest.mark.parametrize("path", MODEL_FILES, ids=lambda p: Path(p).name)
def test_write_is_a_fixed_point(path: str, tmp_path: Path) -> None:
    C = load_file(path)
    C2 = read_back(C, tmp_path)
    C3 = read_back(C2, tmp_path, "again.g")
    # the second generation is textually identical to the first
    assert C3.write() == C2.write()
    assert_values_close(C2.asDict(), C.asDict(), "asDict")


def test_write_file_round_trip(tmp_path: Path) -> None:
    C = load_file(ry.raiPath("scenarios/pandasTable.g"))
    p = tmp_path / "table.g"
    C.writeFile(str(p))
    assert_same_config(C, load_file(p), "writeFile")


def _hand_built(rng: np.random.Generator) -> ry.Config:
    C = ry.Config()
    C.addFrame("world")
    C.addFrame("tilted-root").setPosition([1, 2, 3]).setQuaternion(rng.normal(size=4))
    prev = "world"
    types: list[tuple[ry.JT, dict[str, object]]] = [
        (ry.JT.hingeX, {"limits": [-1, 1]}), (ry.JT.hingeY, {}), (ry.JT.hingeZ, {"scale": 0.5}),
        (ry.JT.hinge, {"axis": [1, 1, 0]}), (ry.JT.transX, {}), (ry.JT.transY, {"limits": [0, 0.1]}),
        (ry.JT.transZ, {}), (ry.JT.transXY, {}), (ry.JT.trans3, {"limits": [-1, -1, -1, 1, 1, 1]}),
        (ry.JT.transXYPhi, {}), (ry.JT.transYPhi, {}), (ry.JT.phiTransXY, {}), (ry.JT.universal, {}),
        (ry.JT.quatBall, {}), (ry.JT.XBall, {}), (ry.JT.free, {}), (ry.JT.rigid, {}),
    ]
    for k, (jt, kw) in enumerate(types):
        o = C.addFrame(f"{jt.name}.origin", prev).setRelativePosition(rng.normal(size=3) * 0.1).setRelativeQuaternion(rng.normal(size=4))
        prev = C.addFrame(f"j/{jt.name}", o.name).setJoint(jt, **kw).name  # type: ignore[arg-type]
        if k % 3 == 0:
            C.addFrame(f"coll{k}", prev).setShape(ry.ST.capsule, [0.1, 0.02]).setContact(-2).setColor([1, 1, 1, 0.1])
    C.addFrame("mimic", "world").setJoint(ry.JT.hingeX, mimic=C.getFrame("j/hingeX"), scale=-1)
    C.addFrame("inactive", "world").setJoint(ry.JT.transZ, limits=[0, 0.04])
    sizes = {
        ry.ST.box: [0.1, 0.2, 0.3], ry.ST.sphere: [0.1], ry.ST.capsule: [0.3, 0.05],
        ry.ST.cylinder: [0.2, 0.1], ry.ST.marker: [0.2], ry.ST.ssBox: [0.1, 0.2, 0.3, 0.02],
        ry.ST.ssCylinder: [0.2, 0.1, 0.01], ry.ST.ssBoxElip: [0.1, 0.2, 0.3, 0.01, 0.02, 0.03, 0.005],
        ry.ST.quad: [0.1, 0.2], ry.ST.camera: [0.1],
    }
    for st, size in sizes.items():
        f = C.addFrame(f"shape_{st.name}", prev).setShape(st, size).setColor(list(rng.uniform(size=4)))
        f.setRelativePosition(rng.normal(size=3)).setRelativeQuaternion(rng.normal(size=4))
        if st not in (ry.ST.marker, ry.ST.camera):
            f.setContact(int(rng.integers(-3, 3)))
    C.getFrame("shape_box").setMass(0.5)  # type: ignore[union-attr]
    C.getFrame("shape_sphere").setMass(0.25, np.diag([1e-3, 2e-3, 3e-3]))  # type: ignore[union-attr]
    C.addFrame("massOnly", "world").setMass(2.0)
    C.addFrame("attrs", "world").setAttributes(
        {"logical": {"is_object": True}, "friction": 0.8, "note": "some text", "flag": False, "numbers": [1, 2.5, -3], "words": ["a", "b"]}
    )
    names = [n for n in C.getJointNames() if not n.startswith("inactive")]
    C.selectJoints(sorted({n.split(":")[0] for n in names}))
    return C


@pytest.mark.parametrize("seed", range(3))
def test_hand_built_round_trip(seed: int, tmp_path: Path) -> None:
    rng = np.random.default_rng(seed)
    C = _hand_built(rng)
    inactive = C.getFrame("inactive")
    assert inactive is not None
    assert "inactive" not in C.getJointNames()
    C.setJointState([0.03], ["inactive"])
    randomize(C, rng)
    C2 = read_back(C, tmp_path)
    assert_same_config(C, C2, f"hand-built seed {seed}")
    assert "inactive" not in C2.getJointNames()
    assert_close(C2.getFrame("inactive").getJointState(), [0.03], 0.0)  # type: ignore[union-attr]
    # and the copy behaves the same under new joint states
    q = rng.uniform(-1, 1, C.getJointDimension())
    C.setJointState(q)
    C2.setJointState(q)
    assert_close(C2.getFrameState(), C.getFrameState(), 1e-13, "after a new q")


def test_round_trip_with_name_prefix(tmp_path: Path) -> None:
    C = load_file(ry.raiPath("panda/panda.g"))
    p = tmp_path / "panda.g"
    p.write_text(C.write())
    C2 = ry.Config()
    C2.addFile(str(p), "L_")
    assert C2.getFrameNames() == ["L_" + n for n in C.getFrameNames()]
    assert_close(C2.getFrameState(), C.getFrameState(), POSE_TOL)
    f2 = C2.getFrame("L_panda_finger_joint2")
    assert f2 is not None and f2.asDict()["mimic"] == "L_panda_finger_joint1"


def test_mass_com_and_inertia_round_trip(tmp_path: Path) -> None:
    src = tmp_path / "com.g"
    src.write_text("body: { shape: box, size: [0.1 0.2 0.3], mass: 1.5, com: [0.01 -0.02 0.03], inertia: [1e-3 0 0 2e-3 0 3e-3] }\n")
    C = load_file(str(src))
    m, com, tensor = C.getFrame("body").getInertia()  # type: ignore[union-attr]
    assert m == 1.5
    assert_close(com, [0.01, -0.02, 0.03], 0.0, "com as read")
    C2 = read_back(C, tmp_path)
    assert_same_config(C, C2, "com")
    assert "com" in C.write()
