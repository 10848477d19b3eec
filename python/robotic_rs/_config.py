"""`Config`: the native configuration plus the display calls, in Python.

Display never aborts a session: `view()` shows the scene in the web viewer when viser is
installed (`pip install robotic-rs[viewer]`), and otherwise warns once and returns 0,
every time. Camera images of the viewer (`viewer().getRgb()`) come from the CPU renderer
and need no display. See `robotic_rs._viewer`.
"""

from __future__ import annotations

import os
import tempfile
import weakref
from typing import Any

import numpy as np

from . import _animate, _native, _params, _viewer
from . import _not_implemented as _ni
from ._yaml import to_yaml

# The standard deviation of `setRandom`'s (and KOMO.initRandom's) joint noise.
SAMPLE_STD_DEV = 0.01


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

    # ---- structure and export helpers of robotic's Config

    def asYaml(self, serial: bool = False) -> str:
        """The configuration as YAML text: `asDict()`, one top-level key per frame
        (`name(parent)`), short frames in flow style; `serial=True` gives the JSON-like
        flow form of the whole dict."""
        return to_yaml(self.asDict(), serial)

    def addDict(self, dict: dict[str, Any]) -> None:
        """Adds the frames a dict describes, in the form `asDict()` returns (keys
        `name` or `name(parent)`, values the frames' attributes), e.g. one loaded from
        YAML."""
        if not isinstance(dict, type({})):
            raise TypeError(f"addDict: expected a dict of frames, given {type(dict).__name__}")
        fd, path = tempfile.mkstemp(suffix=".yml", prefix="ry-addDict-")
        try:
            with os.fdopen(fd, "w") as f:
                f.write(to_yaml(dict, flow_only=True))
            super().addFile(path)
        finally:
            os.unlink(path)

    def selectJointsBySubtree(self, root: _native.Frame) -> None:
        """Makes the joints of `root`'s subtree (itself included) the active ones."""
        names = [f.name for f in root.getSubtree() if int(f.getJointType()) != 0]
        self.selectJoints(names)

    def setJointStateSlice(self, q: Any, t: int) -> None:
        """Sets the joint state of time slice t; a configuration outside KOMO has the one
        slice 0 (KOMO's slices: `komo.getConfig(t)`)."""
        if t != 0:
            raise ValueError(f"setJointStateSlice: this configuration has one time slice (0), given t={t}")
        self.setJointState(q)

    def setRandom(self, timeSlices_d1: int = 0, verbose: int = 0) -> None:
        """Moves every active joint by Gaussian noise of its sample standard deviation
        (`Frame.setJointSampleStdDev`, `sampleSdv` in files; RAI's default 0.01: robotic's
        draws measure 0.0099 over 200 calls), kept within the joint limits; numpy's random
        state (`np.random.seed`) draws it."""
        if timeSlices_d1 != 0:
            raise ValueError(f"setRandom: this configuration has one time slice, given timeSlices_d1={timeSlices_d1}")
        q = self.getJointState() + self._jointSampleStdDevs() * np.random.randn(self.getJointDimension())
        lim = self.getJointLimits()
        if lim.size == 2 * q.size:
            bounded = lim[0] < lim[1]
            q[bounded] = np.clip(q[bounded], lim[0][bounded], lim[1][bounded])
        if verbose > 0:
            print(f"setRandom: q={q}")
        self.setJointState(q)

    def checkConsistency(self) -> bool:
        """Checks the frame tree: every parent is a frame of this configuration, every
        name resolves to a frame of that name, the joint state has the joint dimension. True if all
        hold (raises RuntimeError naming the first that does not)."""
        frames = self.getFrames()
        ids = {f.ID for f in frames}
        for f in frames:
            p = f.getParent()
            if p is not None and p.ID not in ids:
                raise RuntimeError(f"checkConsistency: frame '{f.name}' has a parent outside the configuration")
            g = self.getFrame(f.name, False)
            if g is None or g.name != f.name:
                raise RuntimeError(f"checkConsistency: frame name '{f.name}' does not resolve to a frame of that name")
        if self.getJointState().size != self.getJointDimension():
            raise RuntimeError("checkConsistency: the joint state does not have the joint dimension")
        return True

    addH5Object = _ni.method("Config.addH5Object")
    dyn_F0 = _ni.method("Config.dyn_F0")
    dyn_MF = _ni.method("Config.dyn_MF")
    getForceArrays = _ni.method("Config.getForceArrays")
    makeMeshesSSCvx = _ni.method("Config.makeMeshesSSCvx")
    recalibrateJointsToZero = _ni.method("Config.recalibrateJointsToZero")
    writeCollada = _ni.method("Config.writeCollada")
    writeConvexStls = _ni.method("Config.writeConvexStls")
