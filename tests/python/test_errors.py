"""Bad input: every error is a Python exception with a message that names the problem.

* unknown frame names raise `ry.FrameNotFoundError` (a `RyError`, a `RuntimeError`) naming them;
* arrays of the wrong length or with NaN/inf raise `ValueError` with expected vs given;
* a missing file names the path; a syntax error raises `ry.ParseError` with file:line:column;
* every .g file under tests/fixtures/invalid raises the exception and message its header
  states (`# expect: <class>`, `# message: <fragment>` lines);
* a panic inside the native code surfaces as `ry.RyError`, and no call aborts the process.
"""

from __future__ import annotations

import re
import subprocess
import sys
import textwrap
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import robotic_rs as ry
from conftest import FIXTURES_DIR, load_model

INVALID = sorted((FIXTURES_DIR / "invalid").glob("*.g"))


def test_exception_tree() -> None:
    assert issubclass(ry.RyError, RuntimeError)
    for e in (ry.FrameNotFoundError, ry.ParseError, ry.SolverError):
        assert issubclass(e, ry.RyError)
    assert not issubclass(ry.RyError, ValueError)


# ------------------------------------------------------------------ unknown frame names


@pytest.mark.parametrize(
    "call",
    [
        pytest.param(lambda C: C.delFrame("nope_frame"), id="delFrame"),
        pytest.param(lambda C: C.attach("gripper", "nope_frame"), id="attach"),
        pytest.param(lambda C: C.attach("nope_frame", "gripper"), id="attach-parent"),
        pytest.param(lambda C: C.selectJoints(["panda_joint1", "nope_frame"]), id="selectJoints"),
        pytest.param(lambda C: C.setJointState([0.1], ["nope_frame"]), id="setJointState-joints"),
        pytest.param(lambda C: C.setFrameState(np.zeros(7), ["nope_frame"]), id="setFrameState-frames"),
        pytest.param(lambda C: C.addFrame("x", "nope_frame"), id="addFrame-parent"),
        pytest.param(lambda C: C.getFrame("gripper").setParent("nope_frame"), id="setParent"),
        pytest.param(lambda C: C.getFrame("gripper").getPosition("nope_frame"), id="getPosition-relativeTo"),
        pytest.param(lambda C: C.getFrame("gripper").getPose("nope_frame"), id="getPose-relativeTo"),
        pytest.param(lambda C: C.getFrame("gripper").setJoint(ry.JT.hingeX, mimic="nope_frame"), id="setJoint-mimic"),
    ],
)
def test_unknown_frame_name_raises_naming_it(call: Callable[[ry.Config], Any]) -> None:
    C = load_model("panda/panda.g")
    X, q = C.getFrameState(), C.getJointState()
    with pytest.raises(ry.FrameNotFoundError, match="'nope_frame'"):
        call(C)
    # nothing changed
    assert C.getFrameDimension() == 37
    assert (C.getFrameState() == X).all() and (C.getJointState() == q).all()


def test_frame_of_another_config_is_refused() -> None:
    A = ry.Config()
    A.addFrame("a0")
    a1 = A.addFrame("a1")
    B = ry.Config()
    b0 = B.addFrame("b0")
    with pytest.raises(ry.RyError, match="not in this configuration"):
        A.delFrame(b0)
    with pytest.raises(ry.RyError, match="not in this configuration"):
        a1.getPosition(relativeTo=b0)
    with pytest.raises(ry.RyError, match="not in this configuration"):
        a1.setParent(b0)
    assert A.getFrameNames() == ["a0", "a1"]


def test_deleted_frame_handle_raises() -> None:
    C = ry.Config()
    f = C.addFrame("f")
    C.delFrame(f)
    for call in (lambda: f.name, lambda: f.getPosition(), lambda: f.setPosition([1, 2, 3]), lambda: f.getShapeType()):
        with pytest.raises(ry.RyError, match="deleted"):
            call()
    C.addFrame("g")
    C.clear()
    with pytest.raises(ry.RyError):
        f.ID  # noqa: B018


def test_frame_id_out_of_range() -> None:
    C = ry.Config()
    C.addFrame("a")
    with pytest.raises(IndexError, match=r"frame ID 5.*1 frames"):
        C.frame(5)
    with pytest.raises((OverflowError, TypeError)):
        C.frame(-1)


def test_wrong_argument_types() -> None:
    C = load_model("panda/panda.g")
    with pytest.raises(TypeError, match="str"):
        C.setJointState("abc")
    with pytest.raises(TypeError):
        C.getFrame(3)  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        C.delFrame(3.5)  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        C.getJointState(["panda_joint1"])  # type: ignore[call-arg]


# ------------------------------------------------------------------ shapes of arrays, NaN


def _len_err(expected: int, given: int) -> str:
    return rf"expected {expected}\b.*given {given}\b"


@pytest.mark.parametrize(
    ("call", "pattern"),
    [
        pytest.param(lambda C, f: C.setJointState(np.zeros(6)), _len_err(7, 6), id="setJointState-short"),
        pytest.param(lambda C, f: C.setJointState(np.zeros(8)), _len_err(7, 8), id="setJointState-long"),
        pytest.param(lambda C, f: C.setJointState([0.1, 0.2], ["panda_joint1"]), _len_err(1, 2), id="setJointState-joints"),
        pytest.param(lambda C, f: C.setFrameState(np.zeros((36, 7))), r"expected 37 × 7 = 259 numbers, given 252", id="setFrameState"),
        pytest.param(lambda C, f: C.setFrameState(np.zeros(14), ["gripper"]), r"expected 1 × 7 = 7 numbers, given 14", id="setFrameState-subset"),
        pytest.param(lambda C, f: f.setPosition([1, 2]), _len_err(3, 2), id="setPosition"),
        pytest.param(lambda C, f: f.setRelativePosition([1, 2, 3, 4]), _len_err(3, 4), id="setRelativePosition"),
        pytest.param(lambda C, f: f.setQuaternion([1, 0, 0]), _len_err(4, 3), id="setQuaternion"),
        pytest.param(lambda C, f: f.setRelativeQuaternion([1, 0, 0, 0, 0]), _len_err(4, 5), id="setRelativeQuaternion"),
        pytest.param(lambda C, f: f.setPose([1, 2, 3]), _len_err(7, 3), id="setPose"),
        pytest.param(lambda C, f: f.setRelativePose(np.zeros(8)), _len_err(7, 8), id="setRelativePose"),
        pytest.param(lambda C, f: f.setRotationMatrix(np.eye(2)), _len_err(9, 4), id="setRotationMatrix"),
        pytest.param(lambda C, f: f.trans_rel2world([1, 2]), _len_err(3, 2), id="trans_rel2world"),
        pytest.param(lambda C, f: f.get_Jacobian_pos([1, 2]), _len_err(3, 2), id="get_Jacobian_pos"),
        pytest.param(lambda C, f: f.setColor([1, 2, 3, 4, 5]), r"1 to 4 values, given 5", id="setColor"),
        pytest.param(lambda C, f: f.setShape(ry.ST.box, [1, 2]), r"frame 'gripper'.*box.*3.*2", id="setShape"),
        pytest.param(lambda C, f: f.setMass(1.0, np.eye(2)), r"9 values, given 4", id="setMass-inertia"),
        pytest.param(lambda C, f: f.setJoint(ry.JT.transXY, limits=[0, 1]), r"4 numbers.*given 2", id="setJoint-limits"),
        pytest.param(lambda C, f: f.setJoint(ry.JT.hinge, axis=[1, 0]), r"axis", id="setJoint-axis"),
        pytest.param(lambda C, f: C.getFrame("panda_joint1").setJointState([1, 2]), _len_err(1, 2), id="Frame.setJointState"),
    ],
)
def test_wrong_length_raises_value_error(call: Callable[[ry.Config, ry.Frame], Any], pattern: str) -> None:
    C = load_model("panda/panda.g")
    f = C.getFrame("gripper")
    assert f is not None
    X = C.getFrameState()
    with pytest.raises(ValueError, match=pattern):
        call(C, f)
    assert (C.getFrameState() == X).all()


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize(
    "call",
    [
        pytest.param(lambda C, f, x: C.setJointState([0, 0, 0, x, 0, 0, 0]), id="setJointState"),
        pytest.param(lambda C, f, x: C.setJointState([x], ["panda_finger_joint1"]), id="setJointState-joints"),
        pytest.param(lambda C, f, x: C.setFrameState(np.full((37, 7), x)), id="setFrameState"),
        pytest.param(lambda C, f, x: f.setPosition([0, x, 0]), id="setPosition"),
        pytest.param(lambda C, f, x: f.setQuaternion([1, 0, x, 0]), id="setQuaternion"),
        pytest.param(lambda C, f, x: f.setPose([0, 0, 0, 1, 0, 0, x]), id="setPose"),
        pytest.param(lambda C, f, x: f.setRelativePosition([x, 0, 0]), id="setRelativePosition"),
        pytest.param(lambda C, f, x: f.setRotationMatrix([1, 0, 0, 0, 1, 0, 0, 0, x]), id="setRotationMatrix"),
        pytest.param(lambda C, f, x: f.setShape(ry.ST.sphere, [x]), id="setShape"),
        pytest.param(lambda C, f, x: f.setColor([x]), id="setColor"),
        pytest.param(lambda C, f, x: f.setMass(x), id="setMass"),
        pytest.param(lambda C, f, x: C.getFrame("panda_joint2").setJointState([x]), id="Frame.setJointState"),
    ],
)
def test_non_finite_raises_value_error(call: Callable[[ry.Config, ry.Frame, float], Any], bad: float) -> None:
    C = load_model("panda/panda.g")
    f = C.getFrame("gripper")
    assert f is not None
    X, q = C.getFrameState(), C.getJointState()
    with pytest.raises(ValueError, match=r"nan|inf|finite"):
        call(C, f, bad)
    assert (C.getFrameState() == X).all() and (C.getJointState() == q).all()


def test_zero_quaternion_and_non_rotation_matrix() -> None:
    # RAI silently stores NaN for [0,0,0,0] (behaviour.md §K2); robotic_rs refuses it.
    f = ry.Config().addFrame("f")
    for call in (lambda: f.setQuaternion([0, 0, 0, 0]), lambda: f.setPose([1, 2, 3, 0, 0, 0, 0])):
        with pytest.raises(ValueError, match="zero quaternion"):
            call()
    with pytest.raises(ValueError, match="rotation matrix"):
        f.setRotationMatrix(np.zeros((3, 3)))
    with pytest.raises(ValueError, match="rotation matrix"):
        f.setRotationMatrix(np.diag([1.0, 1.0, -1.0]))
    assert (f.getQuaternion() == [1, 0, 0, 0]).all()


def test_unknown_enum_values() -> None:
    f = ry.Config().addFrame("f")
    with pytest.raises(ValueError, match="unknown shape type 99"):
        f.setShape(99, [1])
    with pytest.raises(ValueError, match="unknown joint type 99"):
        f.setJoint(99)


def test_operations_that_need_a_parent_or_shape() -> None:
    C = ry.Config()
    r = C.addFrame("root")
    with pytest.raises(ry.RyError, match="'root'.*without parent"):
        r.setRelativePosition([0, 0, 1])
    with pytest.raises(ry.RyError, match="'root'.*shape"):
        r.setContact(1)
    with pytest.raises(ry.RyError, match="'root'.*not a joint"):
        C.setJointState([1.0], ["root"])


# ------------------------------------------------------------------ files


def test_missing_file_names_the_path(tmp_path: Path) -> None:
    missing = tmp_path / "does" / "not_exist.g"
    C = ry.Config()
    with pytest.raises(ry.RyError) as e:
        C.addFile(str(missing))
    assert str(missing) in str(e.value)
    assert not isinstance(e.value, ry.ParseError)
    assert C.getFrameDimension() == 0


def test_syntax_error_is_parse_error_with_location(tmp_path: Path) -> None:
    p = tmp_path / "broken.g"
    p.write_text("world: {}\n\na (world): { size: [1 2 3 }\n")
    C = ry.Config()
    with pytest.raises(ry.ParseError, match=re.escape(f"{p}:3:27")) as e:
        C.addFile(str(p))
    assert isinstance(e.value, RuntimeError)
    assert "]" in str(e.value)


def test_failed_load_leaves_the_config_unchanged(tmp_path: Path) -> None:
    C = load_model("panda/panda.g")
    names, X = C.getFrameNames(), C.getFrameState()
    p = tmp_path / "half.g"
    p.write_text("ok1: {}\nok2 (ok1): { X: [1 2 3] }\nbad (ok1): { shape: box }\n")
    with pytest.raises(ry.RyError, match="'bad'"):
        C.addFile(str(p))
    assert C.getFrameNames() == names
    assert (C.getFrameState() == X).all()
    with pytest.raises(ry.ParseError):
        C.addFrame("new", "gripper", "shape: box, size: [1 2")
    assert C.getFrameNames() == names


def test_set_pose_by_text_errors() -> None:
    f = ry.Config().addFrame("f")
    with pytest.raises(ry.RyError, match=r"'t\(1 2\)'.*expected 3 numbers, given 2"):
        f.setPoseByText("t(1 2)")
    with pytest.raises(ry.RyError, match=r"missing '\)'"):
        f.setPoseByText("t(1 2 3")
    with pytest.raises(ry.RyError, match="'a' is not a number"):
        f.setPoseByText("t(1 a 3)")
    with pytest.raises(ry.RyError, match="7 numbers, given 3"):
        f.setPoseByText("[1, 2, 3]")
    assert (f.getPose() == [0, 0, 0, 1, 0, 0, 0]).all()


def _expectation(path: Path) -> tuple[str, list[str]]:
    text = path.read_text()
    kinds = re.findall(r"^# expect: (\S+)\s*$", text, re.M)
    fragments = re.findall(r"^# message: (.*?)\s*$", text, re.M)
    assert len(kinds) == 1 and fragments, f"{path.name}: header needs '# expect:' and '# message:' lines"
    return kinds[0], fragments


def test_invalid_fixtures_exist() -> None:
    assert len(INVALID) >= 20


@pytest.mark.parametrize("path", INVALID, ids=lambda p: p.name)
def test_invalid_fixture(path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    kind, fragments = _expectation(path)
    expected_type = getattr(ry, kind, None) or getattr(__builtins__, kind, None)
    assert isinstance(expected_type, type), f"{path.name}: unknown exception class {kind}"
    # messages name the file as given: run from its directory with the bare name
    monkeypatch.chdir(path.parent)
    C = ry.Config()
    with pytest.raises(Exception) as e:
        C.addFile(path.name)
    assert type(e.value) is expected_type, f"{path.name}: {type(e.value).__name__}: {e.value}"
    for frag in fragments:
        assert frag in str(e.value), f"{path.name}: '{frag}' not in: {e.value}"
    assert C.getFrameDimension() == 0


# ------------------------------------------------------------------ panics and aborts


def test_debug_panic_is_ry_error() -> None:
    C = ry.Config()
    with pytest.raises(ry.RyError, match="internal error") as e:
        C._debug_panic()
    assert type(e.value).__name__ != "PanicException"
    assert isinstance(e.value, Exception)
    # the configuration is still usable afterwards
    C.addFrame("after")
    assert C.getFrameNames() == ["after"]


def test_no_call_aborts_the_process() -> None:
    # Garbage into every method of Config and Frame in a child process: each call must
    # return or raise an Exception (never a BaseException like PanicException), and the
    # process must exit normally.
    script = textwrap.dedent(
        """
        import inspect, itertools, sys
        import numpy as np
        import robotic_rs as ry

        garbage = [None, 0, -1, 10**12, 1.5, float('nan'), float('inf'), '', 'nope', 'gripper',
                   [], [1], [1, 2], list(range(7)), np.zeros(37 * 7), np.full(7, np.nan),
                   np.zeros((3, 3)), np.zeros((2, 3, 4)), {'a': 1}, {'shape': 'box'}, ry.ST.box,
                   ry.JT.hingeX, b'bytes', object()]
        skip = {'view', 'watchFile', 'animate', 'animateSpline', 'view_close', 'set_viewer', '_debug_panic',
                'writeFile', 'addFile', 'eval', 'computeCollisions', 'getCollisions',
                'coll_totalViolation', 'getCollidablePairs'}
        n = 0
        for cls in (ry.Config, ry.Frame):
            for name, _ in inspect.getmembers(cls):
                if name.startswith('__') or name in skip:
                    continue
                for args in itertools.chain([()], ((g,) for g in garbage), ((g, h) for g in garbage[:8] for h in garbage[8:14])):
                    C = ry.Config()
                    C.addFrame('world')
                    C.addFrame('j', 'world').setJoint(ry.JT.hingeX, [-1, 1])
                    C.addFrame('m', 'world').setJoint(ry.JT.hingeX, mimic='j')
                    C.addFrame('b', 'j').setJoint(ry.JT.free)
                    C.addFrame('gripper', 'b').setShape(ry.ST.sphere, [.1]).setMass(1)
                    target = C if cls is ry.Config else C.getFrame('gripper')
                    try:
                        attr = getattr(target, name)
                        if callable(attr):
                            attr(*args)
                        n += 1
                    except Exception:
                        n += 1
                    except BaseException as e:
                        print('ESCAPED', name, args, type(e).__name__, e)
                        sys.exit(3)
        print('CALLS', n)
        """
    )
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, f"rc={r.returncode}\nstdout:\n{r.stdout[-2000:]}\nstderr:\n{r.stderr[-2000:]}"
    m = re.search(r"CALLS (\d+)", r.stdout)
    assert m is not None and int(m.group(1)) > 1000, r.stdout[-500:]
    assert "panicked" not in r.stderr, r.stderr[-2000:]
