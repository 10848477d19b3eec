"""`KOMO` with its display calls, and the viewer's scene of a KOMO path.

What robotic 0.4.2 shows (checked with its viewer's images): the path consists of the
prefix slices (the start configuration, repeated k_order times) and the T optimized
slices. `view()` draws every slice at once; `view_slice(t)` one of them (t counts from
the first prefix slice; beyond the last it shows the last); `view_play(pause, txt,
delay)` shows them one after the other, the whole path taking `delay · tau · T` seconds
(`delay = 1`: real time; `delay < 0`: a pause at every slice), and with
`saveVideoPath` writes one PNG per slice, `<path>000000.png`, ..., after removing the
path's old PNGs. The last slice stays shown.

`PathScene` draws a path in the web viewer: one batched mesh per shape whose instances
are the shape's distinct world poses over the slices shown, so a mesh crosses the
network once however many slices show it, and a frame of `view_play` only updates the
instance poses of the shapes that moved. A slider in the viewer's panel browses the
slices (−1: all).

The images of `get_viewer()` (and the PNGs of `view_play`) show the configuration of
the slice shown last, rendered on the CPU.
"""

from __future__ import annotations

import os
import time
import warnings
import weakref
from typing import Any

import numpy as np

from . import _native, _params, _viewer
from . import _not_implemented as _ni
from ._camera import ConfigurationViewer


class _Item:
    __slots__ = ("frame", "handle", "kind", "sent")

    def __init__(self, frame: int, handle: Any, kind: str):
        self.frame = frame
        self.handle = handle
        self.kind = kind
        self.sent: np.ndarray | None = None


def _distinct(poses: np.ndarray) -> np.ndarray:
    """The rows of an S × 7 pose array without repeats (first occurrences, in order)."""
    if len(poses) <= 1:
        return poses
    _, first = np.unique(np.round(poses, 9), axis=0, return_index=True)
    return poses[np.sort(first)]


class PathScene:
    """The server-side scene of one KOMO path (kept across calls, rebuilt when the
    shapes change)."""

    def __init__(self, server: _viewer._WebServer):
        self.server = server
        self.signature: int | None = None
        self.items: list[_Item] = []
        self.X: np.ndarray = np.zeros((0, 0, 7))
        self.shown_slice: int | None = None
        self.slider: Any = None
        self.on_slider: Any = None  # callable(t) set by the KOMO shown

    def set_path(self, D: Any, X: np.ndarray) -> None:
        """The display configuration D (frames and shapes) and the world poses X (S × F × 7)
        of its first F frames over the S slices."""
        signature = _native._view_signature(D)
        if signature != self.signature:
            self.clear()
            scene = self.server.server.scene
            _, frames = _native._view_frames(D)
            for index, (uid, _name, _parent, shape) in enumerate(frames[: X.shape[1]]):
                if shape is None:
                    continue
                geometry = _viewer.shape_geometry(D, index, shape)
                if geometry is None:
                    continue
                self.items.append(self._add(scene, f"{_viewer.PATH_ROOT}/f{uid}", index, geometry, X[:, index]))
            self.signature = signature
        self.X = X
        self.shown_slice = None
        for item in self.items:
            item.sent = None
        self._slider(len(X))

    def _add(self, scene: Any, path: str, index: int, geometry: tuple, poses: np.ndarray) -> _Item:
        kind = geometry[0]
        wxyz, pos = poses[:1, 3:], poses[:1, :3]
        if kind == "mesh":
            _, positions, triangles, rgb, opacity, side, vertex_rgba = geometry
            if vertex_rgba is not None:
                import trimesh

                tm = trimesh.Trimesh(vertices=positions, faces=triangles, vertex_colors=vertex_rgba, process=False)
                return _Item(index, scene.add_batched_meshes_trimesh(path, tm, wxyz, pos, lod="off", cast_shadow=False), "batched")
            h = scene.add_batched_meshes_simple(
                path, positions, triangles, wxyz, pos, batched_colors=rgb, opacity=opacity, side=side, lod="off", cast_shadow=False
            )
            return _Item(index, h, "batched")
        if kind == "axes":
            s0 = geometry[1]
            return _Item(index, scene.add_batched_axes(path, wxyz, pos, axes_length=s0, axes_radius=max(s0 / 30.0, 1e-4)), "batched")
        # point clouds and camera frustums: one node, at the slice shown (the last one
        # when all are)
        return _Item(index, _viewer.add_shape(scene, path, geometry), "single")

    def _slider(self, n: int) -> None:
        gui = self.server.server.gui
        if self.slider is None:
            self.slider = gui.add_slider("slice", min=-1, max=max(n - 1, 0), step=1, initial_value=-1)

            def moved(_event: Any) -> None:
                t = int(self.slider.value)
                if self.on_slider is not None and t != (-1 if self.shown_slice is None else self.shown_slice):
                    try:
                        self.on_slider(t)
                    except Exception:
                        pass

            self.slider.on_update(moved)
        else:
            self.slider.max = max(n - 1, 0)
        self.slider.visible = True

    def show(self, t: int) -> int:
        """Shows slice t (t < 0: every slice); returns the number of instance updates sent."""
        S = len(self.X)
        if S == 0:
            return 0
        t = -1 if t < 0 else min(t, S - 1)
        sent = 0
        for item in self.items:
            column = self.X[:, item.frame]
            if item.kind == "single":
                pose = column[-1 if t < 0 else t]
                if item.sent is None or not np.array_equal(item.sent, pose):
                    item.handle.position = pose[:3]
                    item.handle.wxyz = pose[3:]
                    item.sent = pose
                    sent += 1
                continue
            poses = _distinct(column) if t < 0 else column[t : t + 1]
            if item.sent is not None and item.sent.shape == poses.shape and np.array_equal(item.sent, poses):
                continue
            item.handle.batched_positions = np.ascontiguousarray(poses[:, :3])
            item.handle.batched_wxyzs = np.ascontiguousarray(poses[:, 3:])
            item.sent = poses
            sent += 1
        self.shown_slice = t
        if self.slider is not None and int(self.slider.value) != t:
            self.slider.value = t
        return sent

    def clear(self) -> None:
        for item in self.items:
            _viewer._remove_handle(item.handle)
        self.items = []
        self.signature = None
        self.X = np.zeros((0, 0, 7))
        self.shown_slice = None
        if self.slider is not None:
            self.slider.visible = False


def _path_scene(server: _viewer._WebServer) -> PathScene:
    if server.path_scene is None:
        server.path_scene = PathScene(server)
    return server.path_scene


class KOMO(_native.KOMO):
    """A KOMO path problem (RAI's `KOMO`) with its display calls; see the module doc."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        # The native __new__ builds the problem; robotic reads its KOMO/... parameters
        # when a configuration is given (here or in setConfig).
        if args or kwargs:
            _params.defaults(_params.KOMO)

    def setConfig(self, config: Any, enableCollisions: bool = True) -> None:
        """Sets the configuration (after `setTiming`, as robotic requires)."""
        _params.defaults(_params.KOMO)
        super().setConfig(config, enableCollisions)

    # -- what is displayed
    def _display(self) -> tuple[Any, np.ndarray, float]:
        """(the display configuration, the world poses S × F × 7 of all slices including
        the prefix, the path's duration tau·T)."""
        T = int(self.getT())
        k = 0
        while k < 8:
            try:
                self.getFrameState(-(k + 1))
            except Exception:
                break
            k += 1
        X = np.stack([np.asarray(self.getFrameState(t)) for t in range(-k, T)])
        D = self.__dict__.get("_ry_display")
        if D is None or D.getFrameState().shape[0] < X.shape[1]:
            D = self.getConfig(0)
            self.__dict__["_ry_display"] = D
        tau = self.getPathTau()
        duration = float(np.sum(tau)) if len(tau) else 0.0
        return D, X, duration

    def _set_slice(self, D: Any, X: np.ndarray, t: int) -> None:
        """Puts D into slice t (t < 0: the last) for the viewer handle's images."""
        n = X.shape[1]
        state = np.asarray(D.getFrameState())
        state[:n] = X[t if 0 <= t < len(X) else len(X) - 1]
        D.setFrameState(state)
        self.get_viewer()._config = weakref.ref(D)
        self.get_viewer()._invalidate()

    # -- RAI's calls
    def get_viewer(self) -> ConfigurationViewer:
        """The viewer handle of the path display (camera, `getRgb()`, `savePng()`)."""
        v = self.__dict__.get("_ry_viewer")
        if v is None:
            D = self.__dict__.get("_ry_display")
            if D is None:
                D = self.getConfig(0)
                self.__dict__["_ry_display"] = D
            v = ConfigurationViewer(D)
            self.__dict__["_ry_viewer"] = v
        return v

    def set_viewer(self, viewer: ConfigurationViewer) -> None:
        """Displays through another viewer handle (e.g. `C.get_viewer()`: its camera and
        window settings, and its images then show this path)."""
        if not isinstance(viewer, ConfigurationViewer):
            raise TypeError(f"set_viewer: expected a ConfigurationViewer (from get_viewer()), given {type(viewer).__name__}")
        self.__dict__["_ry_viewer"] = viewer

    def view(self, pause: bool = False, txt: str | None = None) -> int:
        """Shows the path, every slice at once. Returns 0."""
        return self._show(-1, pause, txt)

    def view_slice(self, t: int, pause: bool = False) -> int:
        """Shows slice t (0 = the first prefix slice). Returns 0."""
        return self._show(max(int(t), 0), pause, None)

    def view_play(self, pause: bool = False, txt: str | None = None, delay: float = 0.1, saveVideoPath: str | None = None) -> int:
        """Plays the path slice by slice in `delay · tau · T` seconds (skipped waits when no
        browser watches), with `saveVideoPath` writing one PNG per slice. Returns 0."""
        try:
            return self._play(pause, txt, float(delay), saveVideoPath)
        except KeyboardInterrupt:
            raise
        except Exception as e:
            _viewer._warn_once(f"komo-play:{type(e).__name__}", f"KOMO.view_play() failed: {type(e).__name__}: {e}")
            return 0

    def view_close(self) -> None:
        """Removes the path from the viewer."""
        server = _viewer._SERVER
        if server is not None and server.path_scene is not None:
            with _viewer._LOCK, warnings.catch_warnings():
                warnings.simplefilter("ignore")
                server.path_scene.clear()
                server.path_scene.on_slider = None
                server.set_message(None)

    # -- internals
    def _label(self, txt: str | None, t: int, S: int) -> str:
        head = "" if txt is None else f"{txt}\n\n"
        if t < 0:
            return f"{head}KOMO path: {S} slices (browse them with the slider)"
        return f"{head}KOMO path: slice {min(t, S - 1)} of {S}"

    def _show(self, t: int, pause: bool, txt: str | None) -> int:
        _params.defaults(_params.RENDER)
        try:
            D, X, _ = self._display()
            self._set_slice(D, X, t)
            server = _viewer.get_server()
            if server is None:
                return 0
            with _viewer._LOCK, warnings.catch_warnings():
                warnings.simplefilter("ignore")
                path = _path_scene(server)
                with server.server.atomic():
                    path.set_path(D, X)
                    path.on_slider = self._slider_callback(txt)
                    server.set_mode("path")
                    path.show(t)
                    server.set_message(self._label(txt, t, len(X)))
                server.shown = None
            server.notebook()
            if pause:
                server.pause()
        except KeyboardInterrupt:
            raise
        except Exception as e:
            _viewer._warn_once(f"komo-view:{type(e).__name__}", f"KOMO.view() failed and shows nothing: {type(e).__name__}: {e}")
        return 0

    def _slider_callback(self, txt: str | None) -> Any:
        me = weakref.ref(self)

        def browse(t: int) -> None:
            komo = me()
            server = _viewer._SERVER
            if komo is None or server is None or server.path_scene is None:
                return
            with _viewer._LOCK:
                server.path_scene.show(t)
                server.set_message(komo._label(txt, t, len(server.path_scene.X)))

        return browse

    def _play(self, pause: bool, txt: str | None, delay: float, saveVideoPath: str | None) -> int:
        D, X, duration = self._display()
        S = len(X)
        server = _viewer.get_server()
        if server is not None:
            with _viewer._LOCK, warnings.catch_warnings():
                warnings.simplefilter("ignore")
                path = _path_scene(server)
                with server.server.atomic():
                    path.set_path(D, X)
                    path.on_slider = self._slider_callback(txt)
                    server.set_mode("path")
                server.shown = None
            server.notebook()
            # a notebook's inline viewer connects a moment after it is displayed
            if _viewer._in_notebook():
                server.wait_for_client(5.0)
        watched = server is not None and server.clients() > 0
        if saveVideoPath:
            folder = os.path.dirname(saveVideoPath) if not saveVideoPath.endswith("/") else saveVideoPath
            if folder:
                os.makedirs(folder, exist_ok=True)
            prefix = os.path.basename(saveVideoPath)
            for name in os.listdir(folder or "."):
                if name.startswith(prefix) and name.endswith(".png"):
                    os.remove(os.path.join(folder or ".", name))
        interval = delay * duration / S if S and delay > 0 else 0.0
        start = time.monotonic()
        for t in range(S):
            if t and interval > 0 and watched:
                # a metronome: frame t at start + t·interval, late frames are not made up for
                wait = start + t * interval - time.monotonic()
                if wait > 0:
                    time.sleep(wait)
            if server is not None:
                with _viewer._LOCK, warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    with server.server.atomic():
                        server.path_scene.show(t)
                        server.set_message(self._label(txt, t, S))
            if saveVideoPath:
                self._set_slice(D, X, t)
                self.get_viewer().savePng(saveVideoPath, t)
            if delay < 0 and server is not None:
                server.pause()
        self._set_slice(D, X, S - 1)
        if pause and server is not None:
            server.pause()
        return 0

    # -- robotic's per-slice reports and initializations

    def info_sliceErrors(self, t: int, errorTraces: Any) -> str:
        """The objectives with an error in slice t (0 = first optimized slice), largest
        first, one `t:<t> #<index><name> <type> <error>` line each; `errorTraces` is
        `info_objectiveErrorTraces()`."""
        tr = np.asarray(errorTraces, dtype=float)
        if tr.ndim != 2 or not 0 <= t < tr.shape[0]:
            raise ValueError(f"info_sliceErrors: t={t} outside the {tr.shape[0] if tr.ndim == 2 else 0} slices of errorTraces")
        names = self.info_objectiveNames()
        if tr.shape[1] != len(names):
            raise ValueError(f"info_sliceErrors: errorTraces has {tr.shape[1]} columns for {len(names)} objectives")
        types = [o["type"] for o in self._objective_specs()]
        rows = sorted((i for i in range(len(names)) if tr[t, i] > 0), key=lambda i: -tr[t, i])
        return "".join(f"t:{t} #{i}{names[i]} {types[i]} {tr[t, i]:g}\n" for i in rows)

    def info_sliceCollisions(self, t: int, belowMargin: float) -> str:
        """The collision pairs of slice t (0 = first optimized slice) closer than
        `belowMargin`, one `A-B: <distance>` line each (negative: penetration)."""
        C = self.getConfig(t)
        return "".join(f"{a}-{b}: {d:g}\n" for a, b, d in C.getCollisions(belowMargin))

    def initRandom(self, verbose: int = 0) -> None:
        """Moves every optimized slice's joints by Gaussian noise of standard deviation
        0.01 (as `Config.setRandom`), from numpy's random state."""
        from ._config import SAMPLE_STD_DEV

        path = np.asarray(self.getPath(), dtype=float)
        path = path + SAMPLE_STD_DEV * np.random.randn(*path.shape)
        if verbose > 0:
            print(f"initRandom: {path.shape[0]} slices")
        self.initWithPath(path)

    def _objective_specs(self) -> list[dict[str, Any]]:
        """The objectives as `report()` lists them (name, type, ...), in order."""
        r = self.report()
        return [v for k, v in r.items() if k.startswith("o") and k[1:].isdigit()]

    addContactForceFrame = _ni.method("KOMO.addContactForceFrame")
    addContact_WithPoaFrame = _ni.method("KOMO.addContact_WithPoaFrame")
    addTimeOptimization = _ni.method("KOMO.addTimeOptimization")
    getForceInteractions = _ni.method("KOMO.getForceInteractions")
    initOrg = _ni.method("KOMO.initOrg")
    initPhaseWithDofsPath = _ni.method("KOMO.initPhaseWithDofsPath")
