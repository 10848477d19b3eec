"""The web viewer: what ``Config.view`` shows, and how it gets to a browser.

Map:

- ``view(C, pause, message, offscreen)`` is ``Config.view``. The viewer is a `viser
  <https://viser.studio>`_ server (the optional extra ``pip install robotic-rs[viewer]``),
  one per process, started at the first ``view()``; its address is printed once. Each
  call brings the scene up to date (``_Scene``). Without viser, or when no server can
  start, one warning names the extra and ``view`` returns 0, every time.
- ``show_later(C, message)``: the same update, done by the display thread at most
  ``RY_VIEWER_FPS`` times a second (default 30) with the state C has then. BotOp's
  ``sync`` and ``Simulation.step`` use it, so a control loop never waits for the viewer.
- The scene of a KOMO path (every slice at once, or one slice) is ``_komo.PathScene``,
  under its own root; ``set_mode`` shows either it or the configuration's scene.
- In Jupyter, ``_notebook`` shows the viewer inline in the cell that called ``view()``
  and routes it through the Jupyter server when it can (see there).
- ``ConfigurationViewer``, ``Snapshot``, ``png_bytes`` (images without a browser) are in
  ``_camera``.

The configuration's scene on the server mirrors the frame tree: one node per frame named
by the chain of frame uids from its root (``/ry/f3/f5/...``) holding its relative pose,
and one child node per shape. A change of joint state then updates only the moving
joints' nodes.

Environment: ``RY_VIEWER=off`` disables the web viewer (no server, no warning);
``RY_VIEWER_PORT`` is the first port tried (default 8080; taken ports are skipped);
``RY_VIEWER_HOST`` the address the server binds to (default 127.0.0.1, this machine
only; ``0.0.0.0`` opts in to every network interface, without any authentication);
``RY_VIEWER_URL`` the address shown and embedded in notebooks, with ``{port}`` replaced
(for a tunnel or a proxy set up by hand); ``RY_VIEWER_FPS`` the display thread's rate.
"""

from __future__ import annotations

import math
import os
import sys
import threading
import time
import warnings
import weakref
from typing import Any

import numpy as np

from . import _native
from ._camera import (  # noqa: F401  (re-exported: the viewer's public pieces)
    DEFAULT_CAMERA_POSE,
    DEFAULT_FOCAL,
    ConfigurationViewer,
    Snapshot,
    png_bytes,
    snapshot,
    viewer_of,
)

_WARNED: set[str] = set()
_VISER: Any = None  # the module once imported, False when unavailable
_SERVER: _WebServer | None = None
_SERVER_FAILED = False
_LOCK = threading.RLock()

# ry.ST values
_ST_MARKER, _ST_POINTCLOUD, _ST_QUAD, _ST_CAMERA, _ST_SDF, _ST_TENSOR, _ST_LINES = 5, 6, 11, 12, 13, 14, 15

ROOT = "/ry"  # the configuration's scene
PATH_ROOT = "/ry_path"  # a KOMO path's scene


def _warn_once(key: str, message: str) -> None:
    """A warning on stderr, once per process and key. Not `warnings.warn`: a display
    call must not turn into an exception where warnings are errors (pytest -W error)."""
    if key in _WARNED:
        return
    _WARNED.add(key)
    print(f"-- robotic_rs warning: {message}", file=sys.stderr, flush=True)


def _viser():
    """The viser module, or None (cached; the import is tried once)."""
    global _VISER
    if _VISER is None:
        _VISER = False
        if os.environ.get("RY_VIEWER", "").strip().lower() in ("off", "none", "0", "false"):
            return None
        import importlib.util

        try:
            spec = importlib.util.find_spec("viser")
        except (ImportError, ValueError):
            spec = None
        if spec is None:
            _warn_once(
                "no-viser",
                "C.view() shows nothing: the web viewer needs viser, "
                "install it with `pip install robotic-rs[viewer]` "
                "(C.view(offscreen=True) and C.viewer().getRgb() work without it)",
            )
            return None
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                import viser
            _VISER = viser
        except Exception as e:  # a broken install must not break a tutorial
            _warn_once("no-viser", f"C.view() shows nothing: importing viser failed ({e}); reinstall with `pip install robotic-rs[viewer]`")
            return None
    return _VISER or None


def _in_notebook() -> bool:
    ipython = sys.modules.get("IPython")
    if ipython is None:
        return False
    try:
        shell = ipython.get_ipython()
    except Exception:
        return False
    return shell is not None and type(shell).__name__ == "ZMQInteractiveShell"


def _interactive() -> bool:
    """Someone can answer a pause: a REPL, a notebook, or a terminal on stdin."""
    if hasattr(sys, "ps1") or sys.flags.interactive or _in_notebook():
        return True
    try:
        return sys.stdin is not None and sys.stdin.isatty()
    except (ValueError, OSError):
        return False


# ---------------------------------------------------------------------------- shapes


def shape_geometry(C: Any, index: int, shape: tuple) -> tuple | None:
    """What the viewer draws for frame `index` whose `_view_frames` shape tuple is
    `shape`: ``("axes", length)``, ``("frustum", fov, aspect, scale, rgb)``,
    ``("points", positions, colors)``, ``("lines", segments, colors)``, ``("mesh",
    positions, triangles, rgb, opacity, side, rgba_per_vertex or None)``, or None (nothing
    to draw: sdf and tensor shapes)."""
    kind, size, rgba, _sig, camera, has_color = shape
    rgb = tuple(int(round(255 * min(max(c, 0.0), 1.0))) for c in rgba[:3])
    alpha = float(rgba[3])
    s0 = float(size[0]) if len(size) else 0.1
    if kind == _ST_MARKER:
        return ("axes", s0)
    if kind == _ST_CAMERA:
        focal, width, height = camera if camera is not None else (1.0, 4.0, 3.0)
        fov = 2.0 * math.atan(0.5 / max(focal, 1e-6))
        return ("frustum", fov, max(width, 1.0) / max(height, 1.0), max(s0, 0.02), rgb)
    if kind in (_ST_SDF, _ST_TENSOR):
        return None
    mesh = _native._view_mesh(C, index)
    if mesh is None:
        return None
    positions, triangles, colors = mesh
    if kind == _ST_POINTCLOUD:
        return ("points", positions, colors if colors is not None else rgb)
    if kind == _ST_LINES:
        # vertex pairs (2i, 2i+1) are the segments
        n = len(positions) // 2 * 2
        if n == 0:
            return None
        segments = np.asarray(positions[:n]).reshape(-1, 2, 3)
        seg_colors = np.asarray(colors[:n]).reshape(-1, 2, 3) if colors is not None else rgb
        return ("lines", segments, seg_colors)
    side = "double" if kind == _ST_QUAD else "front"
    opacity = alpha if alpha < 1.0 else None
    # An explicit color wins over the mesh's own vertex colors (as in the renderer).
    vertex_rgba = None
    if colors is not None and not has_color:
        vertex_rgba = np.concatenate([colors, np.full((len(colors), 1), int(round(255 * alpha)), np.uint8)], axis=1)
    return ("mesh", positions, triangles, rgb, opacity, side, vertex_rgba)


def add_shape(scene: Any, path: str, geometry: tuple) -> Any:
    """One scene node drawing `geometry` (from `shape_geometry`)."""
    kind = geometry[0]
    if kind == "axes":
        s0 = geometry[1]
        return scene.add_frame(path, show_axes=True, axes_length=s0, axes_radius=max(s0 / 30.0, 1e-4), origin_radius=max(s0 / 15.0, 2e-4))
    if kind == "frustum":
        _, fov, aspect, scale, rgb = geometry
        return scene.add_camera_frustum(path, fov=fov, aspect=aspect, scale=scale, color=rgb)
    if kind == "points":
        return scene.add_point_cloud(path, points=geometry[1], colors=geometry[2], point_size=0.005)
    if kind == "lines":
        return scene.add_line_segments(path, points=geometry[1], colors=geometry[2], thickness=2.0, thickness_units="screen")
    _, positions, triangles, rgb, opacity, side, vertex_rgba = geometry
    if vertex_rgba is not None:
        import trimesh

        tm = trimesh.Trimesh(vertices=positions, faces=triangles, vertex_colors=vertex_rgba, process=False)
        return scene.add_mesh_trimesh(path, tm)
    return scene.add_mesh_simple(path, positions, triangles, color=rgb, opacity=opacity, side=side, cast_shadow=opacity is None)


def _remove_handle(handle: Any) -> None:
    if handle is not None:
        try:
            handle.remove()
        except Exception:
            pass


# ---------------------------------------------------------------------------- the configuration's scene


class _Node:
    __slots__ = ("path", "handle", "shape_sig", "shape_handle")

    def __init__(self, path: str, handle: Any):
        self.path = path
        self.handle = handle
        self.shape_sig: int | None = None
        self.shape_handle: Any = None


class _Scene:
    """The server-side mirror of one configuration's frames (kept across calls)."""

    def __init__(self, server: Any):
        self.server = server
        self.signature: int | None = None
        self.nodes: dict[int, _Node] = {}
        self.order: list[_Node] = []  # per frame index
        self.sent: np.ndarray = np.zeros((0, 7))

    # -- structure
    def _paths(self, frames: list) -> dict[int, str]:
        parent = {uid: p for uid, _, p, _ in frames}
        paths: dict[int, str] = {}

        def path(uid: int, depth: int = 0) -> str:
            if uid in paths:
                return paths[uid]
            p = parent.get(uid, -1)
            # A parent chain longer than the tree is a loop: treat the frame as a root.
            base = ROOT if p < 0 or p not in parent or depth > len(parent) else path(p, depth + 1)
            paths[uid] = f"{base}/f{uid}"
            return paths[uid]

        for uid, _, _, _ in frames:
            path(uid)
        return paths

    def _remove(self, uid: int) -> None:
        node = self.nodes.pop(uid, None)
        if node is None:
            return
        # viser removes the subtree on the server and the clients; forget it here too.
        prefix = node.path + "/"
        for other in [u for u, n in self.nodes.items() if n.path.startswith(prefix)]:
            del self.nodes[other]
        try:
            node.handle.remove()
        except Exception:
            pass

    def sync_structure(self, C: Any) -> None:
        signature, frames = _native._view_frames(C)
        paths = self._paths(frames)
        for uid in list(self.nodes):
            if uid in self.nodes and paths.get(uid) != self.nodes[uid].path:
                self._remove(uid)
        scene = self.server.scene
        order: list[_Node] = []
        for index, (uid, _name, _parent, shape) in sorted(enumerate(frames), key=lambda e: paths[e[1][0]].count("/")):
            node = self.nodes.get(uid)
            if node is None:
                node = _Node(paths[uid], scene.add_frame(paths[uid], show_axes=False))
                self.nodes[uid] = node
            shape_sig = None if shape is None else shape[3]
            if node.shape_sig != shape_sig:
                _remove_handle(node.shape_handle)
                node.shape_handle = None
                if shape is not None:
                    geometry = shape_geometry(C, index, shape)
                    node.shape_handle = None if geometry is None else add_shape(scene, node.path + "/shape", geometry)
                node.shape_sig = shape_sig
        order = [self.nodes[uid] for uid, _, _, _ in frames]
        self.order = order
        self.sent = np.full((len(order), 7), np.nan)
        self.signature = signature

    # -- poses
    def send_poses(self, C: Any) -> int:
        """Sends the relative poses that changed; returns how many nodes moved."""
        rel = _native._view_rel_poses(C)
        if rel.shape != self.sent.shape:
            return 0
        diff = np.abs(rel - self.sent)
        moved_pos = np.nonzero(~(diff[:, :3] <= 1e-12).all(axis=1))[0]
        moved_rot = np.nonzero(~(diff[:, 3:] <= 1e-12).all(axis=1))[0]
        for i in moved_pos:
            self.order[i].handle.position = rel[i, :3]
        for i in moved_rot:
            self.order[i].handle.wxyz = rel[i, 3:]
        self.sent = rel
        return len(set(moved_pos.tolist()) | set(moved_rot.tolist()))

    def update(self, C: Any) -> None:
        if _native._view_signature(C) != self.signature:
            self.sync_structure(C)
        self.send_poses(C)

    def clear(self) -> None:
        for uid in list(self.nodes):
            self._remove(uid)
        self.nodes.clear()
        self.order = []
        self.sent = np.zeros((0, 7))
        self.signature = None



# ---------------------------------------------------------------------------- the server


class _WebServer:
    """The process's viser server: the configuration's scene, a KOMO path's scene, the
    message line, the 'Continue' button of pauses."""

    def __init__(self, viser: Any):
        import contextlib
        import io

        port = int(os.environ.get("RY_VIEWER_PORT", "8080"))
        host = os.environ.get("RY_VIEWER_HOST", "").strip() or "127.0.0.1"
        # viser prints a banner of its own through rich (in Jupyter as a display output,
        # which redirecting stdout does not catch); ours is the one line below.
        import rich

        quiet = rich.print
        rich.print = lambda *args, **kwargs: None
        try:
            with warnings.catch_warnings(), contextlib.redirect_stdout(io.StringIO()):
                warnings.simplefilter("ignore")
                self.server = viser.ViserServer(host=host, port=port, verbose=False)
        finally:
            rich.print = quiet
        with warnings.catch_warnings(), contextlib.redirect_stdout(io.StringIO()):
            warnings.simplefilter("ignore")
            self.server.scene.set_up_direction("+z")
            cam = self.server.initial_camera
            cam.position = DEFAULT_CAMERA_POSE[:3]
            cam.look_at = (0.0, 0.0, 1.0)
            cam.fov = 2.0 * math.atan(0.5 / DEFAULT_FOCAL)
            self.roots = {
                "config": self.server.scene.add_frame(ROOT, show_axes=False),
                "path": self.server.scene.add_frame(PATH_ROOT, show_axes=False, visible=False),
            }
            self.message = self.server.gui.add_markdown("")
            self.button = self.server.gui.add_button("Continue", visible=False)
        self.port = int(self.server.get_port())
        self.host = host
        shown_host = "127.0.0.1" if host in ("0.0.0.0", "::", "") else host
        template = os.environ.get("RY_VIEWER_URL", "").strip()
        self.url = template.replace("{port}", str(self.port)) if template else f"http://{shown_host}:{self.port}"
        self.scene = _Scene(self.server)
        self.path_scene: Any = None  # _komo.PathScene, made on first use
        self.mode = "config"
        self.shown: Any = None  # weak reference to the configuration shown last
        self._continue = threading.Event()
        self.button.on_click(lambda _event: self._continue.set())
        print(f"-- robotic_rs viewer: {self.url}", flush=True)

    def set_mode(self, mode: str) -> None:
        """Shows the configuration's scene ("config") or the KOMO path's ("path")."""
        if mode != self.mode:
            self.mode = mode
            for name, root in self.roots.items():
                root.visible = name == mode

    def set_message(self, message: str | None) -> None:
        text = "" if message is None else str(message)
        if self.message.content != text:
            self.message.content = text

    def show(self, C: Any, message: str | None, notebook: bool = True) -> None:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            with self.server.atomic():
                self.set_mode("config")
                self.scene.update(C)
                self.set_message(message)
        self.shown = weakref.ref(C)
        if notebook:
            self.notebook()

    def notebook(self) -> None:
        """In a notebook: shows the viewer in the running cell (once per cell)."""
        if _in_notebook():
            from . import _notebook

            _notebook.show_in_cell(self)

    def clients(self) -> int:
        try:
            return len(self.server.get_clients())
        except Exception:
            return 0

    def wait_for_client(self, timeout: float) -> bool:
        """Waits up to `timeout` s for a browser to connect (a notebook's inline viewer
        connects a moment after it is displayed)."""
        deadline = time.monotonic() + timeout
        while not self.clients():
            if time.monotonic() >= deadline:
                return False
            time.sleep(0.05)
        return True

    def pause(self) -> None:
        """Waits for 'Continue' if someone can press it; else returns at once."""
        if not _interactive() or not self.clients():
            return
        self._continue.clear()
        self.button.visible = True
        print("-- robotic_rs viewer: paused, press 'Continue' in the viewer", flush=True)
        try:
            while not self._continue.wait(0.1):
                if not self.clients():
                    break
        except KeyboardInterrupt:
            pass
        finally:
            self.button.visible = False

    def stop(self) -> None:
        import contextlib
        import io

        with warnings.catch_warnings(), contextlib.redirect_stdout(io.StringIO()):
            warnings.simplefilter("ignore")
            try:
                self.server.stop()
                # The server thread prints "Server stopped" as it ends.
                time.sleep(0.05)
            except Exception:
                pass


def get_server() -> _WebServer | None:
    """The web server, started on first use; None without viser or when it cannot start."""
    global _SERVER, _SERVER_FAILED
    with _LOCK:
        if _SERVER is not None or _SERVER_FAILED:
            return _SERVER
        viser = _viser()
        if viser is None:
            _SERVER_FAILED = True
            return None
        try:
            _SERVER = _WebServer(viser)
        except Exception as e:
            _SERVER_FAILED = True
            host = os.environ.get("RY_VIEWER_HOST", "").strip() or "127.0.0.1"
            _warn_once("no-server", f"C.view() shows nothing: the viewer server could not start on {host} ({e})")
            return None
        return _SERVER


def shutdown() -> None:
    """Stops the web server (a later view() starts a new one)."""
    global _SERVER, _SERVER_FAILED
    _PUMP.stop()
    notebook = sys.modules.get("robotic_rs._notebook")
    if notebook is not None:
        notebook.reset()
    with _LOCK:
        if _SERVER is not None:
            _SERVER.stop()
        _SERVER = None
        _SERVER_FAILED = False


# ---------------------------------------------------------------------------- display thread


class _Pump:
    """The display thread of `show_later`: shows the latest posted configuration, at
    most `RY_VIEWER_FPS` times a second. Posting costs a few microseconds and never
    waits; what the thread shows is the state the configuration has when it runs."""

    def __init__(self) -> None:
        self._pending: tuple[Any, str | None] | None = None
        self._wake = threading.Condition()
        self._thread: threading.Thread | None = None
        self._stopping = False
        self.shown = 0  # how many updates the thread made (for tests and benchmarks)

    @staticmethod
    def period() -> float:
        try:
            fps = float(os.environ.get("RY_VIEWER_FPS", "30") or 30)
        except ValueError:
            fps = 30.0
        return 1.0 / fps if fps > 0 else 0.0

    def post(self, C: Any, message: str | None) -> None:
        with self._wake:
            self._pending = (weakref.ref(C), message)
            if self._thread is None or not self._thread.is_alive():
                self._stopping = False
                self._thread = threading.Thread(target=self._run, name="robotic_rs viewer display", daemon=True)
                self._thread.start()
            self._wake.notify()

    def _take(self) -> tuple[Any, str | None] | None:
        with self._wake:
            item, self._pending = self._pending, None
            return item

    def _show(self, item: tuple[Any, str | None]) -> None:
        C = item[0]()
        server = _SERVER
        if C is None or server is None:
            return
        try:
            with _LOCK:
                # the cell's output was made by show_later on the caller's thread
                server.show(C, item[1], notebook=False)
            self.shown += 1
        except RuntimeError:
            # the configuration is borrowed by a call running on another thread: a later
            # post shows it
            pass
        except Exception as e:
            _warn_once(f"pump-failed:{type(e).__name__}", f"the viewer's display thread failed: {type(e).__name__}: {e}")

    def _run(self) -> None:
        last = 0.0
        while True:
            with self._wake:
                while self._pending is None and not self._stopping:
                    self._wake.wait()
                if self._stopping:
                    return
            wait = last + self.period() - time.monotonic()
            if wait > 0:
                time.sleep(wait)
            item = self._take()
            if item is not None:
                self._show(item)
                last = time.monotonic()

    def flush(self) -> None:
        """Shows what is pending now, on the calling thread."""
        item = self._take()
        if item is not None:
            self._show(item)

    def stop(self) -> None:
        with self._wake:
            self._stopping = True
            self._pending = None
            self._wake.notify()
        t = self._thread
        if t is not None and t is not threading.current_thread():
            t.join(2.0)
        self._thread = None


_PUMP = _Pump()

import atexit  # noqa: E402

atexit.register(shutdown)


# ---------------------------------------------------------------------------- API


def view(C: Any, pause: bool = False, message: str | None = None, offscreen: bool = False) -> int:
    """`Config.view`: updates the web viewer (or, offscreen, only the viewer handle whose
    images `getRgb`/`getDepth` return). Returns 0; never raises for display reasons."""
    try:
        v = viewer_of(C)
        v._invalidate()
        if offscreen:
            return 0
        server = get_server()
        if server is None:
            return 0
        with _LOCK:
            server.show(C, message)
        if pause:
            server.pause()
    except KeyboardInterrupt:
        raise
    except Exception as e:
        _warn_once(f"view-failed:{type(e).__name__}", f"C.view() failed and shows nothing: {type(e).__name__}: {e}")
    return 0


def show_later(C: Any, message: str | None = None) -> None:
    """Has the display thread show C soon (only when the viewer is open); returns at once."""
    server = _SERVER
    if server is not None:
        viewer_of(C)._invalidate()
        # in a notebook the viewer appears in the calling cell: IPython's display belongs
        # to this thread, not to the display thread
        server.notebook()
        _PUMP.post(C, message)


def flush() -> None:
    """Shows at once what `show_later` has pending."""
    _PUMP.flush()


def view_close(C: Any) -> None:
    """Removes the scene from the web viewer (the server keeps running)."""
    del C
    if _SERVER is not None:
        try:
            with _LOCK, warnings.catch_warnings():
                warnings.simplefilter("ignore")
                _SERVER.scene.clear()
                if _SERVER.path_scene is not None:
                    _SERVER.path_scene.clear()
                _SERVER.set_message(None)
        except Exception:
            pass


def path_view(C: Any, path: np.ndarray, pause: bool = False, message: str | None = None, play: bool = False) -> int:
    """`RRT_PathFinder.view`: the path's last row on a copy of `C` (with `play`, every row
    in turn, 20 per second while someone watches). `C` itself is not changed."""
    try:
        if len(path) == 0:
            return 0
        D = type(C)()
        D.addConfigurationCopy(C)
        server = get_server()
        watched = server is not None and server.clients() > 0
        rows = path if play else path[-1:]
        for t, q in enumerate(rows):
            D.setJointState(q)
            view(D, False, message if message is not None else f"path row {t} of {len(path)}")
            if watched and play:
                time.sleep(0.05)
        if pause:
            view(D, True, message)
    except Exception as e:
        _warn_once("path-view", f"RRT_PathFinder.view() failed and shows nothing: {e}")
    return 0
