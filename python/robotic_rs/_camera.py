"""The viewer's camera and images, which need no browser: `ConfigurationViewer` (RAI's
viewer handle, `C.viewer()`), PNG encoding, and `Snapshot` (`C.view_snapshot`).

Images come from the CPU renderer of ``ry_render`` with the viewer camera: RAI's default
(600 × 500, focal length √3 of the height, at (2, 5, 1.7) looking at (0, 0, 1)), a pose
set with `setCameraPose`, or a camera frame set with `setCamera`. They show what the
web viewer shows (transparent shapes blended, markers as axes).
"""

from __future__ import annotations

import math
import os
import struct
import warnings
import weakref
import zlib
from typing import Any

import numpy as np

from . import _native

# RAI's viewer camera before anything moves it (robotic 0.4.2 `getCamera_pose()`):
# 600 × 500, focal length √3 relative to the height, at (2, 5, 1.7) looking at (0, 0, 1).
DEFAULT_CAMERA_POSE = (2.0, 5.0, 1.7, -0.12480364, 0.14207641, 0.73774348, -0.64805316)
DEFAULT_SIZE = (600, 500)
DEFAULT_FOCAL = math.sqrt(3.0)
DEFAULT_Z_RANGE = (0.1, 100.0)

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


class CameraViewSensor:
    """robotic's `CameraViewSensor`: a type robotic binds without a constructor or any
    method (its sensors are set up and read through `CameraView`). As there, it cannot be
    constructed: that raises TypeError."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        raise TypeError("robotic_rs.CameraViewSensor: No constructor defined!")


def viewer_of(C: Any) -> ConfigurationViewer:
    """The configuration's viewer handle (created on first use)."""
    v = C.__dict__.get("_ry_viewer")
    if v is None:
        v = ConfigurationViewer(C)
        C.__dict__["_ry_viewer"] = v
    return v


def snapshot(C: Any, format: str = "png") -> Snapshot:
    """`Config.view_snapshot`: "png" renders the viewer camera's image on the CPU (no
    viser needed); "html" is viser's self-contained page of the scene (interactive, a few
    MB, the client included)."""
    from . import _viewer

    if format == "png":
        return Snapshot(png=png_bytes(viewer_of(C).getRgb()))
    if format == "html":
        server = _viewer.get_server()
        if server is None:
            raise RuntimeError("view_snapshot('html') needs the web viewer: pip install robotic-rs[viewer]")
        _viewer.view(C)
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
        from . import _viewer

        return _viewer.view(self._C(), pause, text, offscreen)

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
        """Renders from this camera frame (a Frame or its name), with its intrinsics;
        `None` returns to RAI's default viewer camera (pose, size and focal length) and
        moves connected browsers' cameras there."""
        if camFrame is None:
            self._camera_frame = None
            self._pose = np.array(DEFAULT_CAMERA_POSE, dtype=np.float64)
            self._width, self._height = DEFAULT_SIZE
            self._focal = DEFAULT_FOCAL
            self._z_range = DEFAULT_Z_RANGE
            self._invalidate()
            self._sync_browser_camera()
            return
        name = camFrame if isinstance(camFrame, str) else getattr(camFrame, "name", None)
        if not isinstance(name, str):
            raise TypeError(f"setCamera: expected a Frame, a frame name or None, given {type(camFrame).__name__}")
        if self._C().getFrame(name, False) is None:
            raise ValueError(f"setCamera: no frame '{name}'")
        self._camera_frame = name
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
        from . import _viewer

        server = _viewer._SERVER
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
