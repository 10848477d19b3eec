"""The viewer in Jupyter. A notebook executed with nbclient (a real ipykernel running
robotic_rs) shows the live viewer once per cell that views, and turns the earlier
cell's output into a PNG still; a kernel started by a Jupyter server that has
jupyter-server-proxy embeds the proxied path, and chromium loads the viewer through the
Jupyter server (the route for a kernel on another machine)."""

from __future__ import annotations

import base64
import json
import os
import socket
import subprocess
import sys
import time
import urllib.request

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")
pytest.importorskip("ipykernel")
pytest.importorskip("viser")

SETUP = """
import robotic_rs as ry
C = ry.Config()
C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
C.get_viewer().setWindow("small", 60, 50)  # tiny stills: the renderer is slow in debug builds
"""


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def kernel_env(**extra: str) -> dict:
    env = {k: v for k, v in os.environ.items() if not k.startswith("RY_VIEWER")}
    env["RY_VIEWER_PORT"] = str(free_port())
    env.update(extra)
    return env


def run_notebook(cells: list[str], env: dict) -> nbformat.NotebookNode:
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(c) for c in cells]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    client = nbclient.NotebookClient(nb, timeout=300, kernel_name="python3")
    old = dict(os.environ)
    os.environ.clear()
    os.environ.update(env)
    try:
        client.execute()
    finally:
        os.environ.clear()
        os.environ.update(old)
    return nb


def displays(cell) -> list[dict]:
    return [o for o in cell.outputs if o.output_type == "display_data"]


def test_each_viewing_cell_shows_the_viewer_and_earlier_cells_keep_a_still():
    port = None
    nb = run_notebook(
        [
            SETUP,
            "C.view()\nC.view()  # a second call in the same cell shows nothing new",
            "q = C.getJointState(); q[1] += 0.5; C.setJointState(q)",  # no view: no output
            "for k in range(3):\n    q[0] += 0.1; C.setJointState(q); C.view()",
            # BotOp's syncs go through the display thread; the cell still gets the viewer
            "bot = ry.BotOp(C, False, timeScale=50)\nq = bot.get_qHome(); q[1] += 0.3\nbot.moveTo(q)\nbot.wait(C, forKeyPressed=False)\ndel bot",
            "komo = ry.KOMO(C, 1, 3, 1, False)\nkomo.view()",
        ],
        kernel_env(),
    )
    viewing = [1, 3, 4, 5]
    for i, cell in enumerate(nb.cells):
        d = displays(cell)
        assert len(d) == (1 if i in viewing else 0), (i, cell.outputs)
    # the last cell holds the live viewer: an iframe of the viewer's page
    live = displays(nb.cells[5])[0]
    html = live.data["text/html"]
    assert "<iframe" in html and "127.0.0.1:" in html
    port = int(html.split("127.0.0.1:")[1].split('"')[0].strip("/"))
    assert "robotic_rs viewer" in live.data["text/plain"]
    # the earlier viewing cells were frozen: a PNG of what they showed, no iframe
    for i in (1, 3, 4):
        out = displays(nb.cells[i])[0]
        assert "image/png" in out.data and "text/html" not in out.data, out.data.keys()
        png = base64.b64decode(out.data["image/png"])
        assert png.startswith(b"\x89PNG") and len(png) > 100
    # the stills differ: cell 3 moved the arm after cell 1
    assert displays(nb.cells[1])[0].data["image/png"] != displays(nb.cells[3])[0].data["image/png"]
    # the hint about remote kernels went to the first viewing cell's stderr, once
    hints = [o for c in nb.cells for o in c.outputs if o.output_type == "stream" and "jupyter-server-proxy" in o.text]
    assert len(hints) == 1
    assert port > 0


@pytest.fixture(scope="module")
def jupyter_server(tmp_path_factory):
    """A Jupyter server (with jupyter-server-proxy) on a loopback port, its own runtime dir."""
    pytest.importorskip("jupyter_server")
    pytest.importorskip("jupyter_server_proxy")
    root = tmp_path_factory.mktemp("jroot")
    runtime = tmp_path_factory.mktemp("jruntime")
    port, token = free_port(), "ry-test-token"
    env = kernel_env(JUPYTER_RUNTIME_DIR=str(runtime))
    proc = subprocess.Popen(
        [sys.executable, "-m", "jupyter", "server", "--no-browser", "--allow-root", f"--port={port}", "--ServerApp.ip=127.0.0.1",
         f"--IdentityProvider.token={token}", f"--ServerApp.root_dir={root}", "--ServerApp.port_retries=0"],
        env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )
    base = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 120
    while True:
        try:
            with urllib.request.urlopen(urllib.request.Request(f"{base}/api/status", headers={"Authorization": f"token {token}"}), timeout=2):
                break
        except Exception:
            if proc.poll() is not None or time.monotonic() > deadline:
                proc.kill()
                pytest.fail("the Jupyter server did not start")
            time.sleep(0.2)
    yield base, token, runtime, env
    proc.terminate()
    try:
        proc.wait(20)
    except subprocess.TimeoutExpired:
        proc.kill()


def api(base: str, token: str, path: str, method: str = "GET", body: dict | None = None) -> dict:
    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(f"{base}{path}", data=data, method=method, headers={"Authorization": f"token {token}", "Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=60) as r:
        return json.loads(r.read().decode() or "{}")


def test_a_kernel_of_a_jupyter_server_routes_the_viewer_through_it(jupyter_server):
    base, token, runtime, env = jupyter_server
    from jupyter_client import BlockingKernelClient

    kernel = api(base, token, "/api/kernels", "POST", {"name": "python3"})
    try:
        client = BlockingKernelClient(connection_file=str(runtime / f"kernel-{kernel['id']}.json"))
        client.load_connection_file()
        client.start_channels()
        # (wait_for_ready trusts the heartbeat, which a fresh kernel of a server may not
        # answer yet: ask for kernel_info until it replies)
        deadline = time.monotonic() + 120
        while True:
            client.kernel_info()
            try:
                client.get_shell_msg(timeout=5)
                break
            except Exception:
                assert time.monotonic() < deadline, "the server's kernel never answered"
        outputs: list[dict] = []

        def run(code: str) -> None:
            reply = client.execute_interactive(code, timeout=180, output_hook=lambda m: outputs.append(m))
            assert reply["content"]["status"] == "ok", reply["content"]

        # execute_interactive needs no notebook: the kernel is a real IPython kernel
        run(SETUP + "\nC.view()")
        shown = [m for m in outputs if m["msg_type"] == "display_data"]
        assert len(shown) == 1
        html = shown[0]["content"]["data"]["text/html"]
        src = html.split('src="')[1].split('"')[0]
        assert src.startswith("/proxy/") and src.endswith("/"), src
        assert not any("jupyter-server-proxy" in m["content"].get("text", "") for m in outputs if m["msg_type"] == "stream")
        # a browser that reaches only the Jupyter server loads the viewer through it
        browser = pytest.importorskip("browser")
        if browser.find_chromium() is None:
            pytest.skip("needs Debian's chromium")
        with browser.Chromium() as chromium:
            page = chromium.open(f"{base}{src}?token={token}")
            ref = "window.__viserMutable.nodeRefFromName"
            page.wait_for(f"window.__viserMutable && Object.keys({ref}).length > 40", timeout=240)
            # a state change in the kernel reaches the page, through the proxy's websocket
            outputs.clear()
            run(
                "C.addFrame('probe').setShape(ry.ST.sphere, [0.1]).setPosition([0, 0, 2]); C.view()\n"
                "from robotic_rs import _viewer; print(_viewer._SERVER.scene.nodes[ry._native._view_frames(C)[1][-1][0]].path)"
            )
            node = "".join(m["content"]["text"] for m in outputs if m["msg_type"] == "stream" and m["content"]["name"] == "stdout").strip()
            assert node.startswith("/ry/f"), outputs
            page.wait_for(f"(() => {{ const p = window.__viserMutable.nodePoseData[{node!r}]; return p && p.position[2] === 2 && {ref}[{node + '/shape'!r}] !== undefined; }})()", timeout=120)
    finally:
        try:
            client.stop_channels()
        except Exception:
            pass
        api(base, token, f"/api/kernels/{kernel['id']}", "DELETE")
