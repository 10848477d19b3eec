"""The web viewer: without viser (one warning, view() returns 0), and with viser the
scene state on the server after view() (shapes, poses, colors, deletions), pauses that
do not block without a client, KOMO display. The browser side is test_viewer_browser.py."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest
import robotic_rs as ry
from robotic_rs import _viewer


def run_python(code: str, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True, timeout=120, env={**os.environ, **(env or {})})


def test_without_viser_one_warning_and_view_returns():
    # A meta-path finder that hides viser, as on an install without the extra.
    out = run_python(
        """
        import sys, time, importlib.abc
        class Hide(importlib.abc.MetaPathFinder):
            def find_spec(self, name, path=None, target=None):
                if name == "viser" or name.startswith("viser."):
                    raise ModuleNotFoundError(name)
                return None
        sys.meta_path.insert(0, Hide())
        import robotic_rs as ry
        C = ry.Config()
        C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
        rets = [C.view(), C.view(pause=True), C.view(message="hi")]
        t = time.perf_counter()
        for _ in range(1000):
            C.view()
        per_call = (time.perf_counter() - t) / 1000
        print(rets, per_call)
        """,
        env={"RY_VIEWER": ""},
    )
    assert out.returncode == 0, out.stderr
    rets, per_call = out.stdout.split("]")
    assert rets + "]" == "[0, 0, 0]"
    assert float(per_call) < 1e-3, "view() without viser must stay cheap"
    warnings = [line for line in out.stderr.splitlines() if "warning" in line]
    assert len(warnings) == 1 and "robotic-rs[viewer]" in warnings[0], out.stderr


def test_viewer_off_by_environment():
    out = run_python("import robotic_rs as ry; C = ry.Config(); print(C.view())", env={"RY_VIEWER": "off"})
    assert out.returncode == 0 and out.stdout.strip() == "0"
    assert "warning" not in out.stderr


viser = pytest.importorskip("viser")


@pytest.fixture(scope="module")
def server():
    os.environ["RY_VIEWER_PORT"] = "8733"
    _viewer.shutdown()
    C = ry.Config()
    C.view()
    s = _viewer._SERVER
    assert s is not None and s.url.startswith("http://127.0.0.1:")
    yield s
    _viewer.shutdown()


def panda_single() -> ry.Config:
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    return C


def quat_mul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def rotate(q, v):
    return quat_mul(quat_mul(q, np.r_[0.0, v]), q * np.array([1, -1, -1, -1]))[1:]


def world_pose_on_server(s, uid: int) -> np.ndarray:
    """Composes the server-side node poses along the node's path (what a client draws)."""
    path = s.scene.nodes[uid].path
    pos, quat = np.zeros(3), np.array([1.0, 0, 0, 0])
    by_path = {n.path: n for n in s.scene.nodes.values()}
    parts = path.split("/")
    for k in range(3, len(parts) + 1):
        h = by_path["/".join(parts[:k])].handle
        pos = pos + rotate(quat, np.asarray(h.position))
        quat = quat_mul(quat, np.asarray(h.wxyz))
    return np.r_[pos, quat]


def uids(s, C) -> list[int]:
    return [f[0] for f in ry._native._view_frames(C)[1]]


def same_pose(a, b, tol=1e-9) -> bool:
    return np.allclose(a[:3], b[:3], atol=tol) and (np.allclose(a[3:], b[3:], atol=tol) or np.allclose(a[3:], -b[3:], atol=tol))


def test_scene_mirrors_frames_shapes_and_poses(server):
    C = panda_single()
    C.view()
    ids = uids(server, C)
    assert set(server.scene.nodes) == set(ids)
    X = C.getFrameState()
    for i, uid in enumerate(ids):
        assert same_pose(world_pose_on_server(server, uid), X[i]), C.getFrameNames()[i]
    names = C.getFrameNames()
    table = server.scene.nodes[ids[names.index("table")]].shape_handle
    assert tuple(table.color) == (76, 76, 76) and table.opacity is None
    capsule = server.scene.nodes[ids[names.index("l_panda_coll1")]].shape_handle
    assert capsule.opacity == pytest.approx(0.1)
    # A capsule [0.2, 0.08] is a mesh spanning z ∈ ±(0.1 + 0.08).
    assert np.asarray(capsule.vertices)[:, 2].max() == pytest.approx(0.18, abs=1e-6)
    marker = server.scene.nodes[ids[names.index("cameraTop")]].shape_handle
    assert marker.show_axes and marker.axes_length == pytest.approx(0.1)


def test_pose_change_moves_only_the_joint_nodes(server):
    C = panda_single()
    C.view()
    q = C.getJointState()
    q[3] += 0.2
    C.setJointState(q)
    assert server.scene.send_poses(C) == 1, "one hinge changed: one node moves"
    C.view()
    ids = uids(server, C)
    g = C.getFrameNames().index("l_gripper")
    assert same_pose(world_pose_on_server(server, ids[g]), C.getFrame("l_gripper").getPose())


def test_added_recolored_and_deleted_frames(server):
    C = panda_single()
    C.view()
    box = C.addFrame("box", "table").setShape(ry.ST.ssBox, [0.1, 0.2, 0.3, 0.02]).setColor([1, 0, 0, 0.5]).setRelativePosition([0.2, 0.3, 0.2])
    C.view()
    uid = uids(server, C)[-1]
    node = server.scene.nodes[uid]
    assert node.path.startswith(server.scene.nodes[uids(server, C)[C.getFrameNames().index("table")]].path + "/")
    assert tuple(node.shape_handle.color) == (255, 0, 0) and node.shape_handle.opacity == pytest.approx(0.5)
    assert same_pose(world_pose_on_server(server, uid), box.getPose())
    box.setColor([0, 0, 1])
    C.view()
    assert tuple(server.scene.nodes[uid].shape_handle.color) == (0, 0, 255)
    assert server.scene.nodes[uid].shape_handle.opacity is None
    C.delFrame("box")
    C.view()
    assert uid not in server.scene.nodes
    assert server.server.scene.get_handle_by_name(node.path) is None
    assert set(server.scene.nodes) == set(uids(server, C))


def test_another_configuration_replaces_the_scene(server):
    panda_single().view()
    D = ry.Config()
    D.addFrame("ball").setShape(ry.ST.sphere, [0.1]).setPosition([0, 0, 1]).setColor([0, 1, 0])
    D.view(message="just a ball")
    assert set(server.scene.nodes) == set(uids(server, D))
    assert server.message.content == "just a ball"
    D.view_close()
    assert server.scene.nodes == {} and server.message.content == ""


def test_pause_returns_at_once_without_a_client(server):
    C = panda_single()
    t = time.perf_counter()
    assert C.view(pause=True, message="waiting?") == 0
    assert time.perf_counter() - t < 1.0


def test_komo_view_and_play(server):
    C = panda_single()
    komo = ry.KOMO(C, 1, 5, 0, False)
    komo.addObjective([], ry.FS.jointState, [], ry.OT.sos, [1e-1], C.getJointState())
    assert komo.view() == 0
    t = time.perf_counter()
    assert komo.view_play(False, None, 0.5) == 0
    assert time.perf_counter() - t < 2.0, "no client watches: no delays"
    X = komo.getPathFrames()
    path = server.path_scene
    assert server.mode == "path" and path.shown_slice == len(X) - 1
    # each shape shows its frame's pose at the last slice
    for item in path.items:
        assert same_pose(np.atleast_2d(item.sent)[0], X[-1][item.frame], tol=1e-6)


def test_view_update_time_after_a_joint_change(server):
    C = panda_single()
    C.view()
    q0 = C.getJointState()
    times = []
    for k in range(50):
        C.setJointState(q0 + 0.01 * (k % 7))
        t = time.perf_counter()
        C.view()
        times.append(time.perf_counter() - t)
    # Target 2 ms; the bound leaves room for a loaded CI machine.
    assert np.median(times) < 5e-3, f"median view() update {np.median(times) * 1e3:.2f} ms"


def test_html_snapshot(server):
    C = panda_single()
    snap = C.view_snapshot("html")
    assert "<html" in snap.html.lower()
    assert snap._repr_html_().startswith("<iframe srcdoc=")
