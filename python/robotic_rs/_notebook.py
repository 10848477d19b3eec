"""The viewer in Jupyter: one live viewer that follows the notebook, and the address
through which the browser reaches it.

**One live viewer, in the latest cell.** The first `view()` (of a Config, a KOMO path,
BotOp's sync, ...) in a cell shows the viewer inline in that cell; more calls in the same
cell update it. When a later cell calls `view()`, the viewer moves there and the earlier
cell's output becomes a still (PNG) of what that cell showed when it ended, seen from
where its browser camera was. So, as with robotic's one window, there is one live scene
per kernel, always next to the code that changes it, while the cells above keep a
picture of their result that survives saving the notebook; and no page ever holds more
than one WebGL viewer.

**Remote kernels.** The viewer's server binds to 127.0.0.1 of the machine running the
kernel. When the kernel was started by a Jupyter server (JupyterLab, Notebook 7,
JupyterHub's single-user server) that has `jupyter-server-proxy`, the inline viewer
loads through that server: its address is the path ``<base_url>proxy/<port>/`` on
whatever host the notebook page came from, so the browser needs no access to the
kernel's machine beyond Jupyter itself, and the Jupyter login protects it. The route is
checked once (an authenticated request through the proxy to the viewer) before it is
used; otherwise the viewer's own address is used and a hint says how to get the route.
``RY_VIEWER_URL`` (an address with ``{port}``) overrides both; ``RY_VIEWER_HOST=0.0.0.0``
is the opt-in to serve on every interface instead.

The Jupyter server that started the kernel is found by its runtime file
(``jpserver-<pid>.json``, whose pid is the kernel's parent: ``JPY_PARENT_PID``).
"""

from __future__ import annotations

import glob
import html
import json
import os
import sys
import urllib.request
from typing import Any

import numpy as np


class _State:
    def __init__(self) -> None:
        self.cell: Any = None  # the cell (its request id) showing the live viewer
        self.handle: Any = None  # that output's display handle
        self.updated = False  # the viewer changed during the running cell
        self.still: Any = None  # (configuration copy, camera) when the cell ended
        self.hooked = False
        self.route: dict[int, str] = {}  # viewer port → address the browser loads
        self.hinted = False


_STATE = _State()


def _shell() -> Any:
    ipython = sys.modules.get("IPython")
    return None if ipython is None else ipython.get_ipython()


def _cell_id(shell: Any) -> Any:
    """The running cell's request id (its execute_request's msg_id)."""
    header = getattr(shell, "parent_header", None) or {}
    msg_id = header.get("header", {}).get("msg_id") if isinstance(header, dict) else None
    return msg_id if msg_id is not None else ("count", getattr(shell, "execution_count", None))


class LiveViewer:
    """The inline live viewer (an iframe of the viewer page)."""

    def __init__(self, url: str, height: int = 500):
        self.url = url
        self.height = height

    def _repr_html_(self) -> str:
        src = html.escape(self.url, quote=True)
        return (
            f'<iframe src="{src}" class="robotic-rs-viewer" style="width:100%;height:{self.height}px;border:none" '
            'allow="fullscreen" loading="eager"></iframe>'
        )

    def __repr__(self) -> str:
        return f"robotic_rs viewer: {self.url}"


class Still:
    """What an earlier cell's viewer showed, as a PNG."""

    def __init__(self, png: bytes, text: str):
        self.png = png
        self.text = text

    def _repr_png_(self) -> bytes:
        return self.png

    def __repr__(self) -> str:
        return self.text


# ---------------------------------------------------------------------------- cells


def show_in_cell(server: Any) -> None:
    """Called by every update of the viewer in a notebook: shows the live viewer in the
    running cell if it is not there yet."""
    shell = _shell()
    if shell is None:
        return
    st = _STATE
    if not st.hooked:
        try:
            shell.events.register("post_run_cell", _after_cell)
            st.hooked = True
        except Exception:
            pass
    st.updated = True
    cell = _cell_id(shell)
    if cell == st.cell:
        return
    from IPython.display import display  # type: ignore[import-not-found,unused-ignore]

    if st.handle is not None:
        try:
            still = _render_still()
            if still is not None:
                st.handle.update(still)
        except Exception:
            pass
    st.cell = cell
    st.still = None
    st.handle = display(LiveViewer(address(server)), display_id=True)


def _after_cell(*_args: Any) -> None:
    """At the end of a cell that changed the viewer: keeps what it shows for its still."""
    st = _STATE
    if not st.updated or st.handle is None:
        return
    st.updated = False
    from . import _viewer

    server = _viewer._SERVER
    C = None if server is None or server.shown is None else server.shown()
    if C is None:
        return
    try:
        from ._config import Config

        copy = Config()
        copy.addConfigurationCopy(C)
        st.still = (copy, _browser_camera(server))
    except Exception:
        st.still = None


def _browser_camera(server: Any) -> tuple[np.ndarray, float] | None:
    """(pose, focal length) of the first connected browser's camera, in RAI's camera
    convention (looking along +z, image rows along +y: viser's too)."""
    try:
        clients = list(server.server.get_clients().values())
        if not clients:
            return None
        cam = clients[0].camera
        pose = np.r_[np.asarray(cam.position, dtype=float), np.asarray(cam.wxyz, dtype=float)]
        focal = 0.5 / np.tan(0.5 * float(cam.fov))
        return pose, float(focal)
    except Exception:
        return None


def _render_still() -> Still | None:
    st = _STATE
    if st.still is None:
        return None
    copy, camera = st.still
    from ._camera import ConfigurationViewer, png_bytes

    v = ConfigurationViewer(copy)
    if camera is not None:
        v.setCameraPose(camera[0])
        v._focal = camera[1]
    rgb = v.getRgb()
    return Still(png_bytes(rgb), "robotic_rs viewer (still of this cell's result)")


# ---------------------------------------------------------------------------- route


def jupyter_server() -> dict | None:
    """The runtime info of the Jupyter server that started this kernel, or None."""
    pids = {str(os.getppid())}
    if os.environ.get("JPY_PARENT_PID"):
        pids.add(os.environ["JPY_PARENT_PID"].strip())
    try:
        from jupyter_core.paths import jupyter_runtime_dir

        runtime = jupyter_runtime_dir()
    except Exception:
        runtime = os.environ.get("JUPYTER_RUNTIME_DIR") or os.path.expanduser("~/.local/share/jupyter/runtime")
    for path in sorted(glob.glob(os.path.join(runtime, "jpserver-*.json"))):
        try:
            with open(path) as f:
                info = json.load(f)
        except (OSError, ValueError):
            continue
        if str(info.get("pid")) in pids:
            return info
    return None


def proxy_answers(info: dict, port: int, timeout: float = 3.0) -> bool:
    """Whether the Jupyter server proxies its `proxy/<port>/` to the viewer (an
    authenticated request from this machine; jupyter-server-proxy installed there)."""
    url = str(info.get("url") or "")
    base = str(info.get("base_url") or "/")
    if not url:
        return False
    root = url.split("://", 1)[-1].split("/", 1)[0]
    scheme = url.split("://", 1)[0] if "://" in url else "http"
    target = f"{scheme}://{root}{base.rstrip('/')}/proxy/{port}/"
    headers = {}
    if info.get("token"):
        headers["Authorization"] = f"token {info['token']}"
    try:
        import ssl

        ctx = ssl._create_unverified_context() if scheme == "https" else None  # the server's own certificate, on this machine
        with urllib.request.urlopen(urllib.request.Request(target, headers=headers), timeout=timeout, context=ctx) as r:
            return r.status == 200 and b"<html" in r.read(4096).lower()
    except Exception:
        return False


def address(server: Any) -> str:
    """The address the notebook's browser loads the viewer from (see the module doc)."""
    st = _STATE
    port = server.port
    if port in st.route:
        return st.route[port]
    url = server.url
    if not os.environ.get("RY_VIEWER_URL", "").strip():
        info = jupyter_server()
        if info is not None and proxy_answers(info, port):
            url = f"{str(info.get('base_url') or '/').rstrip('/')}/proxy/{port}/"
        elif not st.hinted:
            st.hinted = True
            print(
                f"-- robotic_rs viewer: the inline viewer loads {url}, which only a browser on this machine reaches; "
                "for a kernel on another machine, install jupyter-server-proxy where the Jupyter server runs "
                "(or set RY_VIEWER_URL)",
                file=sys.stderr,
                flush=True,
            )
    st.route[port] = url
    return url


def reset() -> None:
    """Forgets the cells and routes (a new server, or tests)."""
    global _STATE
    hooked = _STATE.hooked
    _STATE = _State()
    _STATE.hooked = hooked
