"""Display of configurations: the web viewer, the offscreen viewer, notebook snapshots.

Map:

- ``view(C, pause, message, offscreen)``: what ``Config.view`` does. The web viewer is a
  `viser <https://viser.studio>`_ server (the optional extra ``pip install
  robotic-rs[viewer]``), one per process, bound to 127.0.0.1 only; its address is printed
  once. Each call brings the scene up to date (see ``_Scene``). Without viser, or when no
  server can start, one warning names the extra and ``view`` returns 0, every time.
- ``ConfigurationViewer``: RAI's viewer handle (``C.viewer()``/``C.get_viewer()``). Its
  images (``getRgb``, ``getDepth``, ``savePng``) come from the CPU renderer of
  ``ry_render``, so they need no display, browser or GPU.
- ``komo_view``, ``komo_view_play``: a KOMO path, its last slice or played slice by slice.
- ``Snapshot`` (``Config.view_snapshot``): a PNG (or, with viser, a self-contained HTML
  page) of the scene that stays in a saved notebook.

The scene on the server mirrors the frame tree: one node per frame named by the chain of
frame uids from its root (``/ry/f3/f5/...``) holding its relative pose, and one child
node per shape. A change of joint state then updates only the moving joints' nodes.

Environment: ``RY_VIEWER=off`` disables the web viewer (no server, no warning);
``RY_VIEWER_PORT`` picks the first port tried (default 8080; taken ports are skipped).
"""

from __future__ import annotations

import math
import os
import struct
import sys
import threading
import time
import warnings
import weakref
import zlib
from typing import Any

import numpy as np

from . import _native

_WARNED: set[str] = set()
_VISER: Any = None  # the module once imported, False when unavailable
_SERVER: _WebServer | None = None
_SERVER_FAILED = False
_LOCK = threading.RLock()

# RAI's viewer camera before anything moves it (robotic 0.4.2 `getCamera_pose()`):
# 600 × 500, focal length √3 relative to the height, at (2, 5, 1.7) looking at (0, 0, 1).
DEFAULT_CAMERA_POSE = (2.0, 5.0, 1.7, -0.12480364, 0.14207641, 0.73774348, -0.64805316)
DEFAULT_SIZE = (600, 500)
DEFAULT_FOCAL = math.sqrt(3.0)
DEFAULT_Z_RANGE = (0.1, 100.0)

# ry.ST values
_ST_MARKER, _ST_POINTCLOUD, _ST_QUAD, _ST_CAMERA, _ST_SDF = 5, 6, 11, 12, 13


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


# ---------------------------------------------------------------------------- web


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
            base = "/ry" if p < 0 or p not in parent or depth > len(parent) else path(p, depth + 1)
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
        for index, (uid, name, _parent, shape) in sorted(enumerate(frames), key=lambda e: paths[e[1][0]].count("/")):
            node = self.nodes.get(uid)
            if node is None:
                node = _Node(paths[uid], scene.add_frame(paths[uid], show_axes=False))
                self.nodes[uid] = node
            shape_sig = None if shape is None else shape[3]
            if node.shape_sig != shape_sig:
                if node.shape_handle is not None:
                    try:
                        node.shape_handle.remove()
                    except Exception:
                        pass
                    node.shape_handle = None
                if shape is not None:
                    node.shape_handle = self._add_shape(C, index, node.path + "/shape", shape)
                node.shape_sig = shape_sig
        order = [self.nodes[uid] for uid, _, _, _ in frames]
        self.order = order
        self.sent = np.full((len(order), 7), np.nan)
        self.signature = signature

    def _add_shape(self, C: Any, index: int, path: str, shape: tuple) -> Any:
        kind, size, rgba, _sig, camera, has_color = shape
        scene = self.server.scene
        rgb = tuple(int(round(255 * min(max(c, 0.0), 1.0))) for c in rgba[:3])
        alpha = float(rgba[3])
        opacity = alpha if alpha < 1.0 else None
        s0 = float(size[0]) if len(size) else 0.1
        if kind == _ST_MARKER:
            return scene.add_frame(path, show_axes=True, axes_length=s0, axes_radius=max(s0 / 30.0, 1e-4), origin_radius=max(s0 / 15.0, 2e-4))
        if kind == _ST_CAMERA:
            focal, width, height = camera if camera is not None else (1.0, 4.0, 3.0)
            fov = 2.0 * math.atan(0.5 / max(focal, 1e-6))
            return scene.add_camera_frustum(path, fov=fov, aspect=max(width, 1.0) / max(height, 1.0), scale=max(s0, 0.02), color=rgb)
        if kind == _ST_SDF:
            return None
        mesh = _native._view_mesh(C, index)
        if mesh is None:
            return None
        positions, triangles, colors = mesh
        if kind == _ST_POINTCLOUD:
            pc = colors if colors is not None else rgb
            return scene.add_point_cloud(path, points=positions, colors=pc, point_size=0.005)
        side = "double" if kind == _ST_QUAD else "front"
        # An explicit color wins over the mesh's own vertex colors (as in the renderer).
        if colors is not None and not has_color:
            import trimesh

            vc = np.concatenate([colors, np.full((len(colors), 1), int(round(255 * alpha)), np.uint8)], axis=1)
            tm = trimesh.Trimesh(vertices=positions, faces=triangles, vertex_colors=vc, process=False)
            return scene.add_mesh_trimesh(path, tm)
        return scene.add_mesh_simple(path, positions, triangles, color=rgb, opacity=opacity, side=side, cast_shadow=opacity is None)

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


class _WebServer:
    """The process's viser server, its scene mirror and its pause button."""

    def __init__(self, viser: Any):
        import contextlib
        import io

        port = int(os.environ.get("RY_VIEWER_PORT", "8080"))
        # viser prints a banner of its own; ours is the one line below.
        with warnings.catch_warnings(), contextlib.redirect_stdout(io.StringIO()):
            warnings.simplefilter("ignore")
            self.server = viser.ViserServer(host="127.0.0.1", port=port, verbose=False)
            self.server.scene.set_up_direction("+z")
            cam = self.server.initial_camera
            cam.position = DEFAULT_CAMERA_POSE[:3]
            cam.look_at = (0.0, 0.0, 1.0)
            cam.fov = 2.0 * math.atan(0.5 / DEFAULT_FOCAL)
            self.message = self.server.gui.add_markdown("")
            self.button = self.server.gui.add_button("Continue", visible=False)
        self.url = f"http://127.0.0.1:{self.server.get_port()}"
        self.scene = _Scene(self.server)
        self._continue = threading.Event()
        self.button.on_click(lambda _event: self._continue.set())
        self.shown_in_notebook = False
        print(f"-- robotic_rs viewer: {self.url}", flush=True)

    def show(self, C: Any, message: str | None) -> None:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            with self.server.atomic():
                self.scene.update(C)
                text = "" if message is None else str(message)
                if self.message.content != text:
                    self.message.content = text
        if _in_notebook() and not self.shown_in_notebook:
            self.shown_in_notebook = True
            try:
                from IPython.display import IFrame, display  # type: ignore[import-not-found,unused-ignore]

                display(IFrame(self.url, width="100%", height=500))
            except Exception:
                pass

    def pause(self) -> None:
        """Waits for 'Continue' if someone can press it; else returns at once."""
        if not _interactive() or not self.server.get_clients():
            return
        self._continue.clear()
        self.button.visible = True
        print("-- robotic_rs viewer: paused, press 'Continue' in the viewer", flush=True)
        try:
            while not self._continue.wait(0.1):
                if not self.server.get_clients():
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
            _warn_once("no-server", f"C.view() shows nothing: the viewer server could not start on 127.0.0.1 ({e})")
            return None
        return _SERVER


def shutdown() -> None:
    """Stops the web server (a later view() starts a new one)."""
    global _SERVER, _SERVER_FAILED
    with _LOCK:
        if _SERVER is not None:
            _SERVER.stop()
        _SERVER = None
        _SERVER_FAILED = False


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


def view_close(C: Any) -> None:
    """Removes the configuration's scene from the web viewer (the server keeps running)."""
    if _SERVER is not None:
        try:
            with _LOCK, warnings.catch_warnings():
                warnings.simplefilter("ignore")
                _SERVER.scene.clear()
        except Exception:
            pass


def viewer_of(C: Any) -> ConfigurationViewer:
    """The configuration's viewer handle (created on first use)."""
    v = C.__dict__.get("_ry_viewer")
    if v is None:
        v = ConfigurationViewer(C)
        C.__dict__["_ry_viewer"] = v
    return v


def komo_view(komo: Any, pause: bool = False, message: str | None = None) -> int:
    """`KOMO.view`: shows the last slice of the path."""
    try:
        T = komo.getT()
        C = komo.getConfig(max(T - 1, 0))
        return view(C, pause, message if message is not None else f"KOMO path: slice {T - 1} of {T}")
    except Exception as e:
        _warn_once("komo-view", f"KOMO.view() failed and shows nothing: {e}")
        return 0


def komo_view_play(komo: Any, pause: bool = False, delay: float = 0.1, message: str | None = None) -> int:
    """`KOMO.view_play`: the path slice by slice, `delay` seconds apart (skipped when no
    one watches: no server or no connected client)."""
    try:
        T = komo.getT()
        C = komo.getConfig(0)
        X = komo.getPathFrames()
        server = get_server()
        watched = server is not None and bool(server.server.get_clients())
        for t in range(T):
            C.setFrameState(X[t])
            label = message if message is not None else f"KOMO path: slice {t} of {T}"
            view(C, False, label)
            if watched and delay > 0:
                time.sleep(delay)
        if pause:
            view(C, True, message)
    except Exception as e:
        _warn_once("komo-view", f"KOMO.view_play() failed and shows nothing: {e}")
    return 0


# ---------------------------------------------------------------------------- images


def png_bytes(rgb: np.ndarray) -> bytes:
    """An H × W × 3 uint8 image (or H × W gray) as PNG file bytes."""
    img = np.ascontiguousarray(rgb)
    if img.dtype != np.uint8:
        raise ValueError(f"png_bytes: expected uint8 pixels, given {img.dtype}")
    if img.ndim == 2:
        img = np.repeat(img[:, :, None], 3, axis=2)
    if img.ndim != 3 or img.shape[2] != 3:
        raise ValueError(f"png_bytes: expected H × W × 3, given shape {img.shape}")
    h, w, _ = img.shape
    raw = np.concatenate([np.zeros((h, 1), np.uint8), img.reshape(h, w * 3)], axis=1).tobytes()

    def chunk(tag: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b"")


class Snapshot:
    """A still of the scene that a notebook keeps when saved: shown as PNG (or HTML).

    ``data`` holds the PNG bytes (or the HTML text); ``save(path)`` writes them."""

    def __init__(self, png: bytes | None = None, html: str | None = None):
        self.png = png
        self.html = html

    @property
    def data(self) -> bytes | str:
        return self.png if self.png is not None else (self.html or "")

    def save(self, path: str) -> None:
        mode = "wb" if self.png is not None else "w"
        with open(path, mode) as f:
            f.write(self.data)

    def _repr_png_(self) -> bytes | None:
        return self.png

    def _repr_html_(self) -> str | None:
        if self.html is None:
            return None
        import html as _html

        return f'<iframe srcdoc="{_html.escape(self.html, quote=True)}" style="width:100%;height:500px;border:none"></iframe>'


def snapshot(C: Any, format: str = "png") -> Snapshot:
    """`Config.view_snapshot`: "png" renders the viewer camera's image on the CPU (no
    viser needed); "html" is viser's self-contained page of the scene (interactive, a few
    MB, the client included)."""
    if format == "png":
        return Snapshot(png=png_bytes(viewer_of(C).getRgb()))
    if format == "html":
        server = get_server()
        if server is None:
            raise RuntimeError("view_snapshot('html') needs the web viewer: pip install robotic-rs[viewer]")
        view(C)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return Snapshot(html=server.server.scene.as_html())
    raise ValueError(f"view_snapshot: format must be 'png' or 'html', given {format!r}")


class ConfigurationViewer:
    """RAI's viewer handle of a configuration. Images come from the CPU renderer with the
    viewer camera (RAI's default, or set with `setCamera`/`setCameraPose`), show what
    the viewer shows (transparent shapes blended, markers as axes; `visualsOnly(True)`:
    opaque shapes only) and are rendered at the first `getRgb`/`getDepth` after a
    `view()`."""

    def __init__(self, config: Any):
        self._config = weakref.ref(config)
        self._pose = np.array(DEFAULT_CAMERA_POSE, dtype=np.float64)
        self._width, self._height = DEFAULT_SIZE
        self._focal = DEFAULT_FOCAL
        self._z_range = DEFAULT_Z_RANGE
        self._camera_frame: str | None = None
        self._visuals_only = False
        self._renderer: Any = None
        self._images: tuple | None = None
        self._png_count = 0
        self.title = "robotic_rs"

    # -- internals
    def _invalidate(self) -> None:
        self._images = None

    def _C(self) -> Any:
        C = self._config()
        if C is None:
            raise RuntimeError("the configuration of this viewer no longer exists")
        return C

    def _camera(self) -> tuple:
        """(pose, width, height, focal, zRange) of the camera now."""
        if self._camera_frame is not None:
            C = self._C()
            f = C.getFrame(self._camera_frame)
            attrs = f.getAttributes()
            z = attrs.get("zRange", self._z_range)
            return (
                np.asarray(f.getPose(), dtype=np.float64),
                int(attrs.get("width", self._width)),
                int(attrs.get("height", self._height)),
                float(attrs.get("focalLength", self._focal)),
                (float(z[0]), float(z[1])),
            )
        return self._pose, self._width, self._height, self._focal, self._z_range

    def _render(self) -> tuple:
        if self._images is None:
            if self._renderer is None:
                self._renderer = _native._Renderer()
            pose, w, h, f, z = self._camera()
            mode = "visuals" if self._visuals_only else "viewer"
            self._images = self._renderer.render(self._C(), pose, w, h, f, z, mode)
        return self._images

    # -- RAI's methods
    def view(self, pause: bool = False, text: str | None = None, offscreen: bool = False) -> int:
        return view(self._C(), pause, text, offscreen)

    def getRgb(self, nonThreaded: bool = True) -> np.ndarray:
        """The viewer image, H × W × 3 uint8."""
        del nonThreaded
        return self._render()[0]

    def getDepth(self, nonThreaded: bool = True) -> np.ndarray:
        """The viewer depth, H × W float32 metres (camera z; −1 where nothing is hit)."""
        del nonThreaded
        return self._render()[1]

    def getSegmentation(self) -> np.ndarray:
        """Frame IDs per pixel, H × W uint32 (0xFFFFFF: none); not in RAI."""
        return self._render()[2]

    def savePng(self, saveVideoPath: str = "z.vid/", count: int = -1) -> str:
        """Writes the viewer image as PNG. A path ending in `.png` is the file; otherwise
        it is a prefix completed by a 6-digit frame counter (RAI: `z.vid/000000.png`).
        Returns the file written."""
        path = str(saveVideoPath)
        if not path.lower().endswith(".png"):
            n = self._png_count if count < 0 else int(count)
            self._png_count = n + 1
            path = f"{path}{n:06d}.png"
        folder = os.path.dirname(path)
        if folder:
            os.makedirs(folder, exist_ok=True)
        with open(path, "wb") as f:
            f.write(png_bytes(self.getRgb()))
        return path

    def setCamera(self, camFrame: Any) -> None:
        """Renders from this camera frame (a Frame or its name), with its intrinsics."""
        self._camera_frame = camFrame if isinstance(camFrame, str) else camFrame.name
        self._invalidate()

    def setCameraPose(self, pose_7d: Any) -> None:
        """Places the viewer camera at `[x y z qw qx qy qz]` (looking along its +z, rows
        along +y) and moves connected browsers' cameras there too."""
        p = np.asarray(pose_7d, dtype=np.float64).ravel()
        if p.shape != (7,) or not np.all(np.isfinite(p)):
            raise ValueError(f"setCameraPose: expected 7 finite numbers [x y z qw qx qy qz], given {p.size}")
        n = np.linalg.norm(p[3:])
        p[3:] = p[3:] / n if n > 0 else (1.0, 0.0, 0.0, 0.0)
        self._pose = p
        self._camera_frame = None
        self._invalidate()
        self._sync_browser_camera()

    def _sync_browser_camera(self) -> None:
        server = _SERVER
        if server is None:
            return
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                for client in server.server.get_clients().values():
                    client.camera.wxyz = self._pose[3:]
                    client.camera.position = self._pose[:3]
        except Exception:
            pass

    def getCamera_pose(self) -> np.ndarray:
        return np.array(self._camera()[0], dtype=np.float64)

    def getCamera_fxycxy(self) -> np.ndarray:
        _, w, h, f, _ = self._camera()
        return np.array([f * h, f * h, w / 2.0, h / 2.0])

    def getCamera_focalLength(self) -> np.ndarray:
        f = self._camera()[3]
        return np.array([f, f, 0.0, 0.0])

    def focus(self, position_3d: Any, heightAbs: float = 1.0) -> None:
        """Looks at a point from the current direction, at the distance where `heightAbs`
        metres fill the image height."""
        target = np.asarray(position_3d, dtype=np.float64).ravel()[:3]
        pose = self.getCamera_pose()
        w, x, y, z = pose[3:]
        axis = np.array([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)])
        dist = float(heightAbs) * self._camera()[3]
        pose[:3] = target - dist * axis
        self.setCameraPose(pose)

    def setWindow(self, title: str, width: int, height: int) -> None:
        self.title = str(title)
        self._width, self._height = int(width), int(height)
        self._invalidate()

    def visualsOnly(self, _visualsOnly: bool = True) -> None:
        self._visuals_only = bool(_visualsOnly)
        self._invalidate()

    def raiseWindow(self) -> None:
        """Nothing to raise: the viewer is a browser page."""

    def getEvents(self) -> list:
        return []

    def getEventCursor(self) -> np.ndarray:
        return np.zeros(7)

    def getEventCursorObject(self) -> int:
        return -1

    def setupEventHandler(self, blockDefaultHandler: bool) -> None:
        del blockDefaultHandler

    def getGLFWWindow(self) -> int:
        return 0

    def setQuad(self, *args: Any, **kwargs: Any) -> int:
        del args, kwargs
        return 0
