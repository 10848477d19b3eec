"""`Config`: the native configuration plus the display calls, in Python.

Display never aborts a session: `view()` shows the scene in the web viewer when viser is
installed (`pip install robotic-rs[viewer]`), and otherwise warns once and returns 0,
every time. Camera images of the viewer (`viewer().getRgb()`) come from the CPU renderer
and need no display. See `robotic_rs._viewer`.
"""

from __future__ import annotations

import weakref
from typing import Any

from . import _animate, _native, _params, _viewer


class Config(_native.Config):
    """A configuration: a tree of frames with joints and shapes (RAI's `Config`)."""

    def addFile(self, filename: str | bytes | Any, namePrefix: str | None = None) -> _native.Frame | None:
        """Loads a `.g`, `.yml` or `.urdf` file (a leading `$RAI_PATH` names the model
        directory, `raiPath()`); `namePrefix` is prepended to every frame name. Returns the
        first added frame (None if the file has none)."""
        _params.query("cd_into_mesh_files", True)
        return super().addFile(filename, namePrefix)

    def view(self, pause: bool = False, message: str | None = None, offscreen: bool = False) -> int:
        """Shows the configuration in the web viewer (a local page whose address is
        printed once; inline in a notebook) and returns 0. `pause=True` waits for the
        viewer's 'Continue' button when someone can press it (a connected browser and an
        interactive session), else returns at once. `offscreen=True` only updates the
        handle whose `getRgb()`/`getDepth()` render the scene on the CPU."""
        _params.defaults(_params.RENDER)
        return _viewer.view(self, pause, message, offscreen)

    def view_close(self) -> None:
        """Removes the scene from the web viewer."""
        _viewer.view_close(self)

    def viewer(self) -> _viewer.ConfigurationViewer:
        """The viewer handle: `getRgb()`, `getDepth()`, `savePng(path)`, `setCamera(frame)`,
        `setCameraPose(pose)`, ... (images from the CPU renderer)."""
        return _viewer.viewer_of(self)

    def get_viewer(self) -> _viewer.ConfigurationViewer:
        """Same as `viewer()`."""
        return _viewer.viewer_of(self)

    def set_viewer(self, viewer: Any) -> None:
        """Shares another configuration's viewer handle (its camera and settings); `None`
        keeps this one's."""
        if viewer is None:
            return
        if not isinstance(viewer, _viewer.ConfigurationViewer):
            raise TypeError(f"set_viewer: expected a ConfigurationViewer (from get_viewer()), given {type(viewer).__name__}")
        self.__dict__["_ry_viewer"] = viewer
        viewer._config = weakref.ref(self)
        viewer._invalidate()

    def view_recopyMeshes(self) -> None:
        """Makes the next `view()` send every shape again."""
        server = _viewer._SERVER
        if server is not None:
            server.scene.signature = None
            for node in server.scene.nodes.values():
                node.shape_sig = None

    def view_snapshot(self, format: str = "png") -> _viewer.Snapshot:
        """A still that a saved notebook keeps: `"png"` (the viewer camera's image from
        the CPU renderer, no viser needed) or `"html"` (viser's self-contained interactive
        page of the scene). Displays itself as the last expression of a cell; `.save(path)`
        writes it, `.data` holds the bytes or text."""
        return _viewer.snapshot(self, format)

    def watchFile(self, filename: str) -> None:
        """Loads the file into this configuration and shows it; in an interactive session
        re-loads it whenever it changes (parse errors are shown, the last configuration
        that loaded stays) until 'Stop watching' or Ctrl-C. See `robotic_rs._animate`."""
        _animate.watch_file(self, filename)

    def animateSpline(self, T: int = 3) -> None:
        """Shows a random spline motion through T random joint states and back, over
        T + 1 seconds."""
        _animate.animate_spline(self, T)

    def animate(self) -> int:
        """Swings each degree of freedom through its range in the viewer; returns 0."""
        return _animate.animate(self)
