"""Files and arguments that lie: each gives a clear exception of the documented type whose
message says where (file:line:column, frame) and what (sizes, values), quickly and without
allocating what the input claims; or, where there is one, the right result.

Five kinds: sizes a file claims that would exhaust memory (mesh counts, KOMO sizes),
inputs that would hang (include and instance fan-out, named pipes, /dev/zero, long
chains), values that would give silently wrong results (non-finite poses and scales,
matrices that are no rotation, parent cycles, out-of-range Jacobian triplets), data lost
on the way back through `write`, and counts from callers. The mesh readers and the .g
reader are fuzzed in the Rust tests (crates/ry_geo/tests/mesh_fuzz.rs,
crates/ry_graph/tests/fuzz.rs).
"""

from __future__ import annotations

import os
import random
import re
import struct
import time
from pathlib import Path

import numpy as np
import pytest
import robotic_rs as ry


def load(tmp_path: Path, text: str, name: str = "scene.g") -> ry.Config:
    p = tmp_path / name
    p.write_text(text)
    C = ry.Config()
    C.addFile(str(p))
    return C


def binary_stl(triangles: list[list[list[float]]], header: bytes = b"") -> bytes:
    out = header.ljust(80, b" ") + struct.pack("<I", len(triangles))
    for t in triangles:
        out += struct.pack("<3f", 0, 0, 1) + b"".join(struct.pack("<3f", *p) for p in t) + b"\0\0"
    return out


TRIANGLE = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]


# ------------------------------------------------------------------ untrusted sizes


def test_ply_claiming_10e12_vertices_is_an_error_naming_the_count(tmp_path: Path) -> None:
    ply = tmp_path / "huge.ply"
    ply.write_bytes(
        b"ply\nformat ascii 1.0\nelement vertex 1000000000000\nproperty float x\n"
        b"property float y\nproperty float z\nend_header\n0 0 0\n"
    )
    with pytest.raises(ry.RyError) as e:
        load(tmp_path, f"m: {{ mesh: <{ply}> }}")
    message = str(e.value)
    assert re.search(r"scene\.g:1:1", message), message
    assert "at line 3" in message and "announces 1000000000000 records" in message, message


def test_binary_ply_claiming_10e12_faces_is_an_error(tmp_path: Path) -> None:
    header = (
        b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        b"property float z\nelement face 1000000000000\nproperty list uchar int vertex_indices\nend_header\n"
    )
    body = b"".join(struct.pack("<3f", *p) for p in TRIANGLE) + b"\x03" + struct.pack("<3i", 0, 1, 2)
    ply = tmp_path / "faces.ply"
    ply.write_bytes(header + body)
    f = ry.Config().addFrame("m")
    with pytest.raises(ry.RyError, match=r"line 7.*element 'face' announces 1000000000000 records"):
        f.setMeshFile(str(ply))


@pytest.mark.parametrize("args", [(1e9, 1, 2, False), (1000, 1000, 2, False), (1e300, 1, 2, False), (1, 1, 10**12, False)])
def test_komo_too_large_for_memory_is_a_value_error_with_the_size(args: tuple) -> None:
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    started = time.monotonic()
    with pytest.raises(ValueError) as e:
        ry.KOMO(C, *args)
    assert time.monotonic() - started < 5
    message = str(e.value)
    assert "time slices, each a copy of the configuration" in message, message
    assert re.search(r"would need at least [\d.]+ [kMGTP]?B of memory, more than the limit of 2\.1 GB", message), message


# ------------------------------------------------------------------ hangs


def test_include_fan_out_without_cycle_stops_at_the_budget(tmp_path: Path) -> None:
    for i in range(30):
        (tmp_path / f"f{i}.g").write_text(f"n{i}: {{}}\nInclude: <f{i + 1}.g>\nInclude: <f{i + 1}.g>\n")
    (tmp_path / "f30.g").write_text("leaf: {}\n")
    started = time.monotonic()
    with pytest.raises(ry.ParseError, match=r"f\d+\.g:[23]:1: Include of .*already opened 4096 files"):
        ry.Config().addFile(str(tmp_path / "f0.g"))
    assert time.monotonic() - started < 60


def test_collada_instance_fan_out_stops_at_the_budget(tmp_path: Path) -> None:
    nodes = "".join(
        f'<node id="n{i}"><instance_node url="#n{i + 1}"/><instance_node url="#n{i + 1}"/></node>' for i in range(40)
    )
    dae = tmp_path / "fan.dae"
    dae.write_text(
        '<COLLADA><library_geometries><geometry id="g"><mesh><source id="p"><float_array id="a">0 0 0 1 0 0 0 1 0'
        '</float_array></source><vertices id="v"><input semantic="POSITION" source="#p"/></vertices>'
        '<triangles><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles></mesh></geometry>'
        f'</library_geometries><library_nodes>{nodes}<node id="n40"><instance_geometry url="#g"/></node>'
        '</library_nodes><library_visual_scenes><visual_scene id="s"><node><instance_node url="#n0"/></node>'
        '</visual_scene></library_visual_scenes><scene><instance_visual_scene url="#s"/></scene></COLLADA>'
    )
    started = time.monotonic()
    with pytest.raises(ry.RyError, match=r"fan\.dae.*line 1, column \d+: the scene expands to more than 65536 node instances"):
        ry.Config().addFrame("m").setMeshFile(str(dae))
    assert time.monotonic() - started < 30


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="named pipes are POSIX")
def test_a_named_pipe_as_mesh_or_scene_fails_at_once(tmp_path: Path) -> None:
    pipe = tmp_path / "pipe.stl"
    os.mkfifo(pipe)
    started = time.monotonic()
    with pytest.raises(ry.RyError, match="it is a named pipe, not a regular file"):
        ry.Config().addFrame("m").setMeshFile(str(pipe))
    scene_pipe = tmp_path / "pipe.g"
    os.mkfifo(scene_pipe)
    with pytest.raises(ry.RyError, match="it is a named pipe, not a regular file"):
        ry.Config().addFile(str(scene_pipe))
    assert time.monotonic() - started < 5


def test_a_symlink_to_dev_zero_is_refused(tmp_path: Path) -> None:
    link = tmp_path / "zero.ply"
    link.symlink_to("/dev/zero")
    with pytest.raises(ry.RyError, match="it is a character device, not a regular file"):
        ry.Config().addFrame("m").setMeshFile(str(link))


def test_a_10000_joint_chain_with_pre_loads_like_one_with_q(tmp_path: Path) -> None:
    n = 10_000
    lines = ["base: {}"] + [
        f'j{i} ({"base" if i == 0 else f"j{i - 1}"}): {{ joint: hingeZ, pre: "t(0 0 .1)" }}' for i in range(n)
    ]
    started = time.monotonic()
    C = load(tmp_path, "\n".join(lines))
    # The quadratic path took minutes; a generous bound for a debug build on a busy machine.
    assert time.monotonic() - started < 60
    assert C.getJointDimension() == n
    assert C.getFrameDimension() == 2 * n + 1
    assert np.allclose(C.getFrame(f"j{n - 1}").getPosition(), [0, 0, 0.1 * n])
    lines = ["base: {}"] + [f'x{i} ({"base" if i == 0 else f"x{i - 1}"}): {{ X: "t(0 0 {i})" }}' for i in range(n)]
    C = load(tmp_path, "\n".join(lines), "x.g")
    assert np.allclose(C.getFrame(f"x{n - 1}").getPosition(), [0, 0, n - 1])


# ------------------------------------------------------------------ silent wrong results


@pytest.mark.parametrize(
    ("text", "why"),
    [
        ("t(nan 0 0)", "'nan' is not a finite number"),
        ("t(1e999 0 0)", "'1e999' is not a finite number"),
        ("d(nan 1 0 0)", "'nan' is not a finite number"),
        ("q(0 0 0 0)", r"the quaternion \(0 0 0 0\) has no rotation"),
        ("t(1e308 0 0) t(1e308 0 0)", "the pose is not finite"),
    ],
)
def test_non_finite_transformation_strings_are_errors(text: str, why: str) -> None:
    f = ry.Config().addFrame("f")
    with pytest.raises(ry.RyError, match=why):
        f.setPoseByText(text)
    assert np.array_equal(f.getPose(), [0, 0, 0, 1, 0, 0, 0])


def test_non_finite_pose_in_a_file_names_file_line_and_frame(tmp_path: Path) -> None:
    with pytest.raises(ry.RyError) as e:
        load(tmp_path, 'a: {}\nb (a): { Q: "t(1e999 0 0)" }\n')
    message = str(e.value)
    assert "scene.g:2:1" in message and "'b'" in message and "'1e999' is not a finite number" in message, message


def test_set_rotation_matrix_refuses_what_is_not_a_rotation() -> None:
    f = ry.Config().addFrame("f")
    with pytest.raises(ValueError, match=r"setRotationMatrix: not a rotation matrix \(RᵀR differs from the identity by 3\.000\)"):
        f.setRotationMatrix(2 * np.eye(3))
    # Rounded input (float32) is projected onto the nearest rotation: a unit quaternion.
    c, s = np.cos(0.3), np.sin(0.3)
    f.setRotationMatrix(np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]], dtype=np.float32))
    assert abs(np.linalg.norm(f.getQuaternion()) - 1) < 1e-15


def test_nan_joint_scale_attribute_and_mesh_scale_are_value_errors(tmp_path: Path) -> None:
    C = ry.Config()
    C.addFrame("base")
    f = C.addFrame("j", "base")
    with pytest.raises(ValueError, match="frame 'j': the joint scale must be finite and non-zero, given NaN"):
        f.setJoint(ry.JT.hingeZ, scale=float("nan"))
    with pytest.raises(ValueError, match="frame 'j': attribute 'w': the number NaN is not finite"):
        f.setAttributes({"w": float("nan")})
    with pytest.raises(ValueError, match="attribute 'v': the number inf is not finite"):
        f.setAttributes({"v": [1.0, float("inf")]})
    stl = tmp_path / "t.stl"
    stl.write_bytes(binary_stl([TRIANGLE]))
    with pytest.raises(ry.RyError, match=r"the mesh scale \[NaN, NaN, NaN\] must be finite and non-zero"):
        f.setMeshFile(str(stl), float("nan"))
    with pytest.raises(ry.RyError, match=r"scene\.g:1:1.*mesh scale \[0\.0, 1\.0, 1\.0\] must be finite and non-zero"):
        load(tmp_path, f"m: {{ mesh: <{stl}>, meshscale: [0 1 1] }}")


def test_an_empty_stl_is_an_error(tmp_path: Path) -> None:
    for name, data in [("ascii.stl", b"solid x\nendsolid x\n"), ("binary.stl", binary_stl([]))]:
        (tmp_path / name).write_bytes(data)
        with pytest.raises(ry.RyError, match=f"{name}.*the STL file holds no triangles"):
            ry.Config().addFrame("m").setMeshFile(str(tmp_path / name))


def test_a_binary_stl_whose_header_starts_with_solid_loads(tmp_path: Path) -> None:
    stl = tmp_path / "cad.stl"
    stl.write_bytes(binary_stl([TRIANGLE, [[0, 0, 0], [0, 1, 0], [0, 0, 1]]], header=b"solid exported\n") + b"\n")
    f = ry.Config().addFrame("m")
    f.setMeshFile(str(stl))
    assert f.getMeshTriangles().shape == (2, 3)


def test_parent_cycles_are_errors_naming_the_cycle(tmp_path: Path) -> None:
    cycle = r"the parents form a cycle \(each frame → its parent\): "
    with pytest.raises(ry.RyError, match=r"scene\.g:1:1: frame 'a': " + cycle + "a → c → b → a"):
        load(tmp_path, "a (c): {}\nb (a): {}\nc (b): {}\nd: {}\n")
    with pytest.raises(ry.RyError, match=cycle + "s → s"):
        load(tmp_path, "s (s): {}\n", "self.g")


class BadJacobian:
    dimension = 2
    types = [ry.OT.sos, ry.OT.sos]
    bounds = np.array([[-1.0, -1.0], [1.0, 1.0]])

    def __init__(self, triplets: np.ndarray) -> None:
        self.triplets = triplets

    def evaluate(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return np.array([x[0], x[1]]), self.triplets


@pytest.mark.parametrize(
    ("triplets", "shown"),
    [
        ([[-1, 0, 1.0], [1, 1, 1.0], [0, 1, 0.5]], r"J triplet 0 is \(-1, 0, 1\)"),
        ([[0, 0, 1.0], [float("nan"), 1, 1.0], [0, 1, 0.5]], r"J triplet 1 is \(NaN, 1, 1\)"),
        ([[0, 0, 1.0], [1, 2, 1.0], [0, 1, 0.5]], r"J triplet 1 is \(1, 2, 1\)"),
        ([[0, 0, 1.0], [1, 0.5, 1.0], [0, 1, 0.5]], r"J triplet 1 is \(1, 0\.5, 1\)"),
    ],
)
def test_python_nlp_jacobian_triplets_out_of_range_are_value_errors(triplets: list, shown: str) -> None:
    s = ry.NLP_Solver()
    s.setPyProblem(BadJacobian(np.array(triplets)))
    s.setOptions(verbose=0)
    with pytest.raises(ValueError, match=shown + r": the row must be an integer in 0\.\.2 and the column one in 0\.\.2"):
        s.solve()


class WrongBounds(BadJacobian):
    bounds = np.array([[-1.0, -1.0, -1.0], [1.0, 1.0, 1.0]])


def test_python_nlp_bounds_of_the_wrong_shape_are_value_errors() -> None:
    s = ry.NLP_Solver()
    s.setPyProblem(WrongBounds(np.eye(2)))
    with pytest.raises(ValueError, match=r"bounds must be 2 × 2 .* given 6 values"):
        s.solve()


@pytest.mark.parametrize("times", [[float("nan")], [0.0, float("inf")], [0.0, 0.5, 1.0]])
def test_add_objective_times_must_be_finite(times: list[float]) -> None:
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    komo = ry.KOMO(C, 1, 10, 2, False)
    with pytest.raises(ValueError, match="addObjective: times"):
        komo.addObjective(times, ry.FS.position, ["l_gripper"], ry.OT.sos)


def test_eval_of_an_empty_feature_has_jacobian_d_by_n() -> None:
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    y, J = C.eval(ry.FS.qItself, ["world"])
    assert y.shape == (0,) and J.shape == (0, C.getJointDimension())


def test_cr_only_line_ends_give_the_right_error_line(tmp_path: Path) -> None:
    p = tmp_path / "mac.g"
    p.write_bytes(b"# old Mac file\ra: {}\rb (a): { size: [1 2 }\rc: {}\r")
    with pytest.raises(ry.ParseError, match=r"mac\.g:3:\d+: "):
        ry.Config().addFile(str(p))
    p.write_bytes(b"# old Mac file\ra: {}\rb (a): { size: [1 2] }\r")
    C = ry.Config()
    C.addFile(str(p))
    assert C.getFrameNames() == ["a", "b"]


# ------------------------------------------------------------------ data loss

ALPHABET = " \t\n\r{}()[]<>:=,;#!~'\"/\\.-_aZ9é\u00a0\ufeff"


def random_name(rng: random.Random) -> str:
    return "".join(rng.choice(ALPHABET) for _ in range(rng.randint(1, 8)))


def test_every_accepted_name_and_attribute_round_trips_through_write(tmp_path: Path) -> None:
    """A property test: random names from the characters of the grammar, as frame names,
    parent names, attribute keys and string values; whatever addFrame and setAttributes
    accept comes back from write() and addFile() unchanged, and what they refuse is
    refused with a ValueError saying why."""
    rng = random.Random(14)
    for trial in range(40):
        C = ry.Config()
        names: list[str] = []
        for _ in range(5):
            name = random_name(rng)
            if name in names:
                continue
            parent = rng.choice(names) if names and rng.random() < 0.7 else ""
            try:
                f = C.addFrame(name, parent)
            except ValueError as e:
                assert ("holds both ' and \"" in str(e)) or "is a directive of the .g format" in str(e), str(e)
                continue
            names.append(name)
            key, value = random_name(rng), random_name(rng)
            try:
                f.setAttributes({key: value, "n": 1.5})
            except ValueError as e:
                assert "holds both ' and \"" in str(e), str(e)
        text = C.write()
        p = tmp_path / f"written{trial}.g"
        p.write_text(text)
        D = ry.Config()
        D.addFile(str(p))
        assert D.getFrameNames() == C.getFrameNames(), text
        for a, b in zip(C.getFrames(), D.getFrames()):
            assert a.getAttributes() == b.getAttributes(), text
            pa, pb = a.getParent(), b.getParent()
            assert (pa is None) == (pb is None) and (pa is None or pa.name == pb.name), text


def test_names_with_spaces_and_braces_survive_write(tmp_path: Path) -> None:
    C = ry.Config()
    C.addFrame("a b")
    C.addFrame("c {d}", "a b").setShape(ry.ST.box, [0.1, 0.2, 0.3])
    p = tmp_path / "w.g"
    p.write_text(C.write())
    D = ry.Config()
    D.addFile(str(p))
    assert D.getFrameNames() == ["a b", "c {d}"]
    assert D.getFrame("c {d}").getParent().name == "a b"
    with pytest.raises(ValueError, match="is a directive of the .g format"):
        C.addFrame("Include")


# ------------------------------------------------------------------ counts from callers


def test_caller_sizes_that_would_exhaust_memory_are_value_errors() -> None:
    with pytest.raises(ValueError, match="degree 1000000000 is above the highest supported degree 64"):
        ry.BSpline().set(10**9, np.zeros((3, 2)), np.array([0.0, 0.5, 1.0]))
    p = ry.NLP_Factory()
    p.setDimension(10**12)
    with pytest.raises(ValueError, match="dimension 1000000000000 is above the 16777216 variables"):
        ry.NLP_Solver(p).solve()
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    with pytest.raises(ValueError, match="addControlObjective: scale must be finite numbers, given NaN"):
        ry.KOMO(C, 1, 2, 2, False).addControlObjective([], 2, float("nan"))
