"""The viewer in a real browser: Debian's chromium (headless, software WebGL) loads the
viewer page; the page's three.js scene is read over the DevTools protocol. Checks that
every shape's mesh arrives with its vertices, that a joint change reaches the page's
scene, that a KOMO path arrives as instanced meshes with one instance per distinct
pose, and that setCamera(None) moves the browser's camera back to RAI's default.

Skipped when no chromium is installed (scripts/test.sh installs Debian's)."""

from __future__ import annotations

import json
import os
import time

import numpy as np
import pytest
import robotic_rs as ry
from robotic_rs import _viewer

pytest.importorskip("viser")
browser = pytest.importorskip("browser")

pytestmark = pytest.mark.skipif(browser.find_chromium() is None, reason="needs Debian's chromium (apt-get install -y chromium)")

REF = "window.__viserMutable.nodeRefFromName"

# One round trip for many nodes: while software WebGL renders, each DevTools call waits
# for the page's busy main thread.
SCAN = f"""((names) => {{ const out = {{}};
  for (const name of names) {{
    const o = {REF}[name];
    if (!o) {{ out[name] = null; continue; }}
    const meshes = [];
    o.traverse(c => {{ if (c.geometry && c.geometry.attributes && c.geometry.attributes.position)
      meshes.push([c.type, c.geometry.attributes.position.count, c.instancesCount ?? null]); }});
    out[name] = {{ meshes, visible: o.visible, wxyz: [o.quaternion.w, o.quaternion.x, o.quaternion.y, o.quaternion.z] }};
  }}
  return out; }})"""


def scan(p, names: list[str]) -> dict:
    return p.evaluate(f"{SCAN}({json.dumps(names)})")


def page_health(p) -> str:
    """Whether the page still renders (its frame counter) and still has its WebGL context."""
    js = "(() => {{ const c = window.__viserMutable.canvas; const gl = c && (c.getContext('webgl2') || c.getContext('webgl')); return [window.__viserTestpoints.rendererInfo.render.frame, gl ? gl.isContextLost() : null]; }})()"
    try:
        f0, lost = p.evaluate(js.replace("{{", "{").replace("}}", "}"))
        time.sleep(1.0)
        f1, _ = p.evaluate(js.replace("{{", "{").replace("}}", "}"))
        return f"frames rendered in 1 s: {f1 - f0}, WebGL context lost: {lost}"
    except Exception as e:
        return f"page state unknown: {e}"


def wait_scan(p, names: list[str], ok, timeout: float = 60.0) -> dict:
    """Scans until `ok(result)` holds (or fails with the last scan)."""
    deadline = time.monotonic() + timeout
    while True:
        got = scan(p, names)
        if ok(got):
            return got
        if time.monotonic() > deadline:
            raise AssertionError(f"the page never got there ({page_health(p)}); last scan: {got}")
        time.sleep(0.2)


@pytest.fixture(scope="module")
def page():
    os.environ["RY_VIEWER_PORT"] = "8761"
    _viewer.shutdown()
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    C.view()
    server = _viewer._SERVER
    assert server is not None
    with browser.Chromium() as chromium:
        p = chromium.open(server.url)
        # a cold chromium with its software renderer takes a while on a loaded machine
        p.wait_for(f"window.__viserMutable && Object.keys({REF}).length > {len(server.scene.nodes)}", timeout=240)
        yield p, server, C
    _viewer.shutdown()


def test_every_mesh_arrives_with_its_vertices(page):
    p, server, C = page
    assert server.clients() == 1
    shapes = {n.path + "/shape": n for n in server.scene.nodes.values() if n.shape_handle is not None}
    assert len(shapes) == 27
    axes = {k for k, n in shapes.items() if getattr(n.shape_handle, "show_axes", False)}

    def arrived(got: dict) -> bool:
        return all(got[k] is not None and (k in axes or got[k]["meshes"]) for k in shapes)

    got = wait_scan(p, list(shapes), arrived)
    exact = 0
    for name, node in shapes.items():
        if hasattr(node.shape_handle, "vertices"):  # a plain mesh: exactly our vertices
            assert [m[1] for m in got[name]["meshes"]] == [len(node.shape_handle.vertices)], name
            exact += 1
        elif name not in axes:  # a vertex-colored mesh (glTF)
            assert got[name]["meshes"][0][1] > 0, name
    assert exact >= 10
    assert p.evaluate("window.__viserTestpoints.rendererInfo.render.triangles") > 10000


def test_a_joint_change_reaches_the_page(page):
    p, server, C = page
    q = C.getJointState()
    q[3] += 0.5
    C.setJointState(q)
    C.view()
    ids = [f[0] for f in ry._native._view_frames(C)[1]]
    rel = ry._native._view_rel_poses(C)
    # the node of l_panda_joint4 holds the new relative rotation in the page
    j = C.getFrameNames().index("l_panda_joint4")
    name = server.scene.nodes[ids[j]].path
    got = wait_scan(p, [name], lambda g: g[name] is not None and abs(np.dot(g[name]["wxyz"], rel[j, 3:])) > 1 - 1e-6, timeout=120)
    assert abs(np.dot(got[name]["wxyz"], rel[j, 3:])) > 1 - 1e-6


def test_a_komo_path_arrives_as_instances(page):
    p, server, C = page
    # a small arm: software WebGL draws every instance of every link
    A = ry.Config()
    A.addFrame("table").setShape(ry.ST.ssBox, [1.0, 1.0, 0.1, 0.02]).setPosition([0, 0, 0.6])
    A.addFrame("joint", "table").setJoint(ry.JT.hingeX).setRelativePosition([0, 0, 0.05])
    A.addFrame("link", "joint").setShape(ry.ST.capsule, [0.4, 0.05]).setRelativePosition([0, 0, 0.2]).setColor([1, 0, 0])
    A.addFrame("hand", "link").setShape(ry.ST.sphere, [0.08]).setRelativePosition([0, 0, 0.25])
    komo = ry.KOMO(A, 1, 4, 1, False)
    komo.initWithPath(np.array([[0.3 * s] for s in range(1, 5)]))
    komo.view()
    names = A.getFrameNames()
    hand = next(i for i in server.path_scene.items if names[i.frame] == "hand").handle.name
    table = next(i for i in server.path_scene.items if names[i.frame] == "table").handle.name

    def counts(g: dict) -> dict:
        return {k: (None if g[k] is None else [m[2] for m in g[k]["meshes"]]) for k in (hand, table)}

    watch = [hand, table, "/ry", "/ry_path"]
    got = wait_scan(p, watch, lambda g: counts(g) == {hand: [5], table: [1]} and g["/ry"]["visible"] is False, timeout=120)
    assert got["/ry_path"]["visible"] is True
    # one slice: one instance each
    komo.view_slice(3)
    assert server.path_scene.shown_slice == 3
    wait_scan(p, watch, lambda g: counts(g) == {hand: [1], table: [1]}, timeout=120)
    A.view()  # back to a configuration (the small one: the page need not redraw the Panda)
    wait_scan(p, watch, lambda g: g["/ry"]["visible"] is True and g["/ry_path"]["visible"] is False, timeout=120)


def test_set_camera_none_resets_the_browser_camera(page):
    p, server, C = page
    v = C.get_viewer()
    # the page's three.js world is y-up: world (x, y, z) is (−y, z, −x) there
    cam = "(() => { const c = window.__viserMutable.camera.position; return [-c.z, -c.x, c.y]; })()"

    def camera_at(target: list[float]) -> None:
        deadline = time.monotonic() + 120
        while not np.allclose(p.evaluate(cam), target, atol=1e-6):
            assert time.monotonic() < deadline, f"the browser camera is at {p.evaluate(cam)}, not {target}"
            time.sleep(0.1)

    v.setCameraPose([1.0, -2.0, 2.5, 1.0, 0.0, 0.0, 0.0])
    camera_at([1.0, -2.0, 2.5])
    v.setCamera(None)
    np.testing.assert_allclose(v.getCamera_pose()[:3], [2.0, 5.0, 1.7])
    camera_at([2.0, 5.0, 1.7])
