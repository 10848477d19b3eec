"""Motion in the viewer, checked on the server's scene (what every browser receives):
KOMO paths (every slice, one slice, played, written as PNG), animate/animateSpline,
watchFile's re-loading, and BotOp/Simulation updating the viewer from the display
thread without the caller waiting."""

from __future__ import annotations

import os
import threading
import time

import numpy as np
import pytest
import robotic_rs as ry
from robotic_rs import _animate, _viewer

pytest.importorskip("viser")


@pytest.fixture(scope="module")
def server():
    os.environ["RY_VIEWER_PORT"] = "8745"
    _viewer.shutdown()
    ry.Config().view()
    s = _viewer._SERVER
    assert s is not None
    yield s
    _viewer.shutdown()


def panda_single() -> ry.Config:
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    return C


@pytest.fixture(scope="module")
def reach():
    """A solved 2-phase reach (order 2: two prefix slices, 20 optimized)."""
    C = panda_single()
    komo = ry.KOMO(C, 2, 10, 2, False)
    komo.addControlObjective([], 2, 1.0)
    komo.addObjective([1.0, 2.0], ry.FS.positionDiff, ["l_gripper", "table"], ry.OT.eq, [1e1], [0, 0, 0.3])
    assert ry.NLP_Solver(komo.nlp(), verbose=0).solve().feasible
    return C, komo


def slices(komo) -> np.ndarray:
    """World poses of every slice, prefix included (S × F × 7)."""
    return np.stack([komo.getFrameState(t) for t in range(-2, komo.getT())])


def test_komo_view_draws_every_slice(server, reach):
    C, komo = reach
    assert komo.view(False, "reach") == 0
    path = server.path_scene
    X = slices(komo)
    assert len(X) == 22 and server.mode == "path"
    assert server.roots["path"].visible and not server.roots["config"].visible
    assert "reach" in server.message.content and "22 slices" in server.message.content
    names = C.getFrameNames()
    by_frame = {names[item.frame]: item for item in path.items}
    # the table never moves: one instance; the hand moves through 21 distinct poses (the
    # two prefix slices are the same)
    assert by_frame["table"].handle.batched_positions.shape == (1, 3)
    hand = by_frame["l_panda_coll7"]
    assert hand.handle.batched_positions.shape == (21, 3)
    g = names.index("l_panda_coll7")
    np.testing.assert_allclose(hand.handle.batched_positions[-1], X[-1, g, :3], atol=1e-6)
    np.testing.assert_allclose(hand.handle.batched_positions[0], X[0, g, :3], atol=1e-6)
    # the slider browses the same path
    assert path.slider.max == 21 and path.slider.value == -1


def test_komo_view_slice_and_clamping(server, reach):
    C, komo = reach
    X = slices(komo)
    g = C.getFrameNames().index("l_panda_coll7")
    for t, expect in [(5, 5), (0, 0), (21, 21), (100, 21)]:
        assert komo.view_slice(t) == 0
        item = next(i for i in server.path_scene.items if i.frame == g)
        np.testing.assert_allclose(item.handle.batched_positions, X[expect, g, :3][None], atol=1e-6)
        assert f"slice {expect} of 22" in server.message.content
    # the viewer handle's images show the slice shown (here the last)
    np.testing.assert_allclose(komo.get_viewer()._C().getFrame("l_gripper").getPosition(), X[-1, C.getFrameNames().index("l_gripper"), :3], atol=1e-9)
    # the slider moves the display like view_slice
    server.path_scene.on_slider(3)
    item = next(i for i in server.path_scene.items if i.frame == g)
    np.testing.assert_allclose(item.handle.batched_positions, X[3, g, :3][None], atol=1e-6)


def test_komo_view_play_timing_and_frames(server, reach, tmp_path, monkeypatch):
    C, komo = reach
    shown: list[int] = []
    real_show = type(server.path_scene).show
    monkeypatch.setattr(type(server.path_scene), "show", lambda self, t: (shown.append(t), real_show(self, t))[1])
    # nobody watches: no waiting, every slice shown once, ending on the last
    t0 = time.perf_counter()
    assert komo.view_play(False, "play", 1.0) == 0
    assert time.perf_counter() - t0 < 1.5
    assert shown == list(range(22)) and server.path_scene.shown_slice == 21
    # with a browser: the path takes delay · tau · T (here 0.25 · 0.1 · 20 = 0.5 s)
    monkeypatch.setattr(type(server), "clients", lambda self: 1)
    t0 = time.perf_counter()
    komo.view_play(False, None, 0.25)
    elapsed = time.perf_counter() - t0
    assert 0.45 < elapsed < 1.5, elapsed


def test_komo_view_play_writes_one_png_per_slice(server, reach, tmp_path):
    C, komo = reach
    v = komo.get_viewer()
    v.setWindow("small", 48, 40)  # tiny frames: the renderer is slow in debug builds
    old = tmp_path / "000099.png"
    old.write_bytes(b"stale")
    keep = tmp_path / "notes.txt"
    keep.write_text("x")
    komo.view_play(False, None, 0.1, str(tmp_path) + "/")
    files = sorted(p.name for p in tmp_path.iterdir())
    assert files == [f"{i:06d}.png" for i in range(22)] + ["notes.txt"]
    from PIL import Image

    first = np.asarray(Image.open(tmp_path / "000000.png"))
    last = np.asarray(Image.open(tmp_path / "000021.png"))
    assert first.shape == (40, 48, 3)
    assert np.abs(first.astype(int) - last.astype(int)).sum() > 0, "the arm moved between the first and the last slice"
    v.setWindow("back", 600, 500)


def test_komo_view_close_and_shared_viewer(server, reach):
    C, komo = reach
    komo.view()
    komo.view_close()
    assert server.path_scene.items == [] and server.message.content == ""
    # set_viewer(C.get_viewer()) shares C's handle: its camera renders the path
    komo.set_viewer(C.get_viewer())
    assert komo.get_viewer() is C.get_viewer()
    komo.view_slice(21)
    X = slices(komo)
    shown = komo.get_viewer()._C()
    np.testing.assert_allclose(shown.getFrameState()[: X.shape[1]], X[21], atol=1e-9)
    with pytest.raises(TypeError, match="ConfigurationViewer"):
        komo.set_viewer("not a viewer")
    C.view()
    assert server.mode == "config"


def test_animate_and_animate_spline_end_where_they_started(server, monkeypatch):
    C = panda_single()
    q0 = C.getJointState()
    seen: list[np.ndarray] = []
    real_show = type(server).show
    monkeypatch.setattr(type(server), "show", lambda self, C, m: (seen.append(C.getJointState()), real_show(self, C, m))[1])
    assert C.animate() == 0
    np.testing.assert_array_equal(C.getJointState(), q0)
    assert len(seen) == 50 * len(q0) + 1
    lo, hi = C.getJointLimits()
    moves = np.array(seen)
    assert np.all(moves >= lo - 1e-9) and np.all(moves <= hi + 1e-9)
    assert np.ptp(moves[:50, -1]) > 0.9 * (hi[-1] - lo[-1]), "the last dof swings through its range first"
    seen.clear()
    C.animateSpline(2)
    np.testing.assert_allclose(C.getJointState(), q0, atol=1e-12)
    assert len(seen) >= 150 and np.ptp(np.array(seen), axis=0).max() > 0.1


MINI = """
base { X: [0, 0, .5], shape: ssBox, size: [.4, .4, .1, .02], color: [.8, .8, .8] }
arm (base) { joint: hingeX, Q: [0, 0, .1], shape: capsule, size: [.3, .05], color: [1, 0, 0] }
"""


def test_watch_file_reloads_and_keeps_the_last_good_scene(server, tmp_path, capsys):
    f = tmp_path / "mini.g"
    f.write_text(MINI)
    C = ry.Config()
    stop = threading.Event()
    watcher = threading.Thread(target=_animate.watch_file, args=(C, str(f)), kwargs={"interactive": True, "stop": stop, "poll": 0.05})
    watcher.start()
    try:
        deadline = time.monotonic() + 10
        while "waiting" not in server.message.content and time.monotonic() < deadline:
            time.sleep(0.02)
        assert C.getFrameNames() == ["base", "arm"]
        assert "waiting for the file to change" in server.message.content
        # an edit: a third frame appears in C and in the viewer
        f.write_text(MINI + "ball (arm) { Q: [0, 0, .2], shape: sphere, size: [.05] }\n")
        while "re-loaded" not in server.message.content and time.monotonic() < deadline:
            time.sleep(0.02)
        assert C.getFrameNames() == ["base", "arm", "ball"]
        time.sleep(0.1)
        assert len(server.scene.nodes) == 3
        # a broken edit: the error is shown, the last good scene stays
        f.write_text(MINI + "ball (arm) { Q: [0, 0, .2], shape: sphere, size: [.05 }\n")
        while "failed to load" not in server.message.content and time.monotonic() < deadline:
            time.sleep(0.02)
        assert "failed to load" in server.message.content and "mini.g:4:" in server.message.content
        assert C.getFrameNames() == ["base", "arm", "ball"] and len(server.scene.nodes) == 3
    finally:
        stop.set()
        watcher.join(5)
    assert not watcher.is_alive()
    err = capsys.readouterr().err
    assert "re-loading" in err and "mini.g:4:" in err


def test_watch_file_returns_after_one_load_when_not_interactive(server, tmp_path):
    f = tmp_path / "mini.g"
    f.write_text(MINI)
    C = ry.Config()
    t0 = time.perf_counter()
    C.watchFile(str(f))
    assert time.perf_counter() - t0 < 5 and C.getFrameNames() == ["base", "arm"]


def test_botop_sync_updates_the_viewer_from_the_display_thread(server):
    C = panda_single()
    C.view()
    # kinematic: C then ends exactly at q (the physics robot settles towards it)
    bot = ry.BotOp(C, False, timeScale=20, engine="kinematic")
    q = bot.get_qHome()
    q[1] += 0.4
    bot.moveTo(q, 2.0)
    shown_before = _viewer._PUMP.shown
    t0 = time.perf_counter()
    n = 0
    while bot.getTimeToEnd() > 0:
        bot.sync(C, 0.0)
        n += 1
    loop = time.perf_counter() - t0
    bot.sync(C, 0.0)  # the reference has ended by now: C at rest at q
    time.sleep(0.2)
    updates = _viewer._PUMP.shown - shown_before
    assert updates >= 1
    # the display thread runs at most RY_VIEWER_FPS (30) times a second, not once per sync
    assert updates <= 30 * loop + 3 and updates < n
    _viewer.flush()
    # the viewer holds C's final state
    np.testing.assert_allclose(C.getJointState(), q, atol=1e-6)
    np.testing.assert_allclose(server.scene.sent, ry._native._view_rel_poses(C), atol=1e-12)
    del bot


def test_simulation_shows_its_steps_when_verbose(server):
    C = panda_single()
    C.view()
    sim = ry.Simulation(C, ry.SimulationEngine.kinematic, verbose=2)
    before = _viewer._PUMP.shown
    q = C.getJointState()
    t0 = time.perf_counter()
    for _ in range(300):
        q[0] += 0.002
        sim.step(q, 0.01, ry.ControlMode.position)
    dt = time.perf_counter() - t0
    time.sleep(0.1)
    _viewer.flush()
    assert _viewer._PUMP.shown > before
    assert "Kin/Simulation" in server.message.content and "time: 3.000" in server.message.content
    assert _viewer._PUMP.shown - before <= 30 * dt + 3
    quiet = ry.Simulation(C, ry.SimulationEngine.kinematic, verbose=0)
    before = _viewer._PUMP.shown
    quiet.step(q, 0.01, ry.ControlMode.position)
    time.sleep(0.1)
    assert _viewer._PUMP.shown == before


def test_watch_file_raises_when_no_one_can_fix_the_file(server, tmp_path):
    f = tmp_path / "broken.g"
    f.write_text("a { shape: box, size: [1 2 }\n")
    C = ry.Config()
    with pytest.raises(ry.ParseError, match="broken.g:1:"):
        C.watchFile(str(f))
    with pytest.raises(ry.RyError, match="missing.g"):
        C.watchFile(str(tmp_path / "missing.g"))
    assert C.getFrameNames() == []
