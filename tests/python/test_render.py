"""CameraView (the CPU renderer) and the offscreen viewer: RAI's camera conventions,
closed-form depth, numbers recorded from robotic 0.4.2, point-cloud back-projection.

The robotic numbers below were recorded from robotic 0.4.2's CameraView run under Xvfb
(it aborts without a display): pandaSingle's cameraTop and a calibration scene of boxes
seen by an unrotated camera.
"""

from __future__ import annotations

import struct
import zlib

import numpy as np
import pytest
import robotic_rs as ry

CameraView = getattr(ry, "CameraView", ry._native.CameraView)


def test_camera_view_is_exported():
    assert hasattr(ry, "CameraView"), "robotic_rs/__init__.py should export CameraView = _native.CameraView"


def panda_single() -> ry.Config:
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    return C


def test_panda_top_camera_matches_robotic():
    C = panda_single()
    cam = CameraView(C)
    cam.setCamera(C.getFrame("cameraTop"))
    np.testing.assert_allclose(cam.getFxycxy(), [322.2, 322.2, 320.0, 180.0], atol=1e-9)
    rgb, depth = cam.computeImageAndDepth(C)
    assert rgb.shape == (360, 640, 3) and rgb.dtype == np.uint8
    assert depth.shape == (360, 640) and depth.dtype == np.float32
    # Table top and floor pixels away from the arm; robotic's values.
    recorded = {(180, 320): 1.3267171, (300, 100): 1.0920959, (100, 100): 1.5484986, (0, 0): 3.0639782, (30, 320): 2.8389983, (200, 500): 1.2808548}
    for (v, u), d in recorded.items():
        assert depth[v, u] == pytest.approx(d, abs=1e-4), (v, u)
    seg = cam.computeSegmentationID()
    assert seg.shape == (360, 640) and seg.dtype == np.uint32
    assert seg[180, 320] == C.getFrameNames().index("table")
    # The table (gray 0.3) lit from above: robotic renders (81, 81, 81) at the centre.
    assert np.all(np.abs(rgb[180, 320].astype(int) - 81) <= 10)


def calibration_scene() -> ry.Config:
    C = ry.Config()
    cam = C.addFrame("cam").setPosition([0, 0, 2]).setShape(ry.ST.marker, [0.1])
    cam.setAttributes({"focalLength": 1.0, "width": 200.0, "height": 100.0, "zRange": [0.1, 10.0]})
    C.addFrame("r").setPosition([0.3, 0, 1]).setShape(ry.ST.box, [0.1, 0.1, 0.1]).setColor([1, 0, 0])
    C.addFrame("g").setPosition([0, 0.3, 1]).setShape(ry.ST.box, [0.1, 0.1, 0.1]).setColor([0, 1, 0])
    C.addFrame("b").setPosition([0.3, 0, 3]).setShape(ry.ST.box, [0.1, 0.1, 0.1]).setColor([0, 0, 1])
    C.addFrame("y").setPosition([0, 0.3, 3]).setShape(ry.ST.box, [0.1, 0.1, 0.1]).setColor([1, 1, 0])
    C.addFrame("plane").setPosition([0, 0, 0.5]).setShape(ry.ST.box, [0.4, 0.4, 0.02]).setColor([1, 1, 1, 0.5])
    return C


def test_camera_looks_along_plus_z_with_rows_along_plus_y():
    # robotic: the unrotated camera at z = 2 sees the boxes above it (b, y), not those
    # below (r, g); b (+x) is right of the centre, y (+y) below it.
    C = calibration_scene()
    cam = CameraView(C)
    cam.setCamera(C.getFrame("cam"))
    rgb, depth = cam.computeImageAndDepth(C)
    ids = cam.computeSegmentationID()
    names = C.getFrameNames()
    assert set(np.unique(ids)) == {names.index("b"), names.index("y"), ry._native._SEGMENTATION_BACKGROUND}
    v, u = np.nonzero(ids == names.index("b"))
    assert (v.min(), v.max(), u.min(), u.max()) == (45, 54, 124, 136)
    v, u = np.nonzero(ids == names.index("y"))
    assert v.mean() > 70 and abs(u.mean() - 99.5) < 1
    # Depth is camera z: the front face at 0.95, the side face x = 0.25 seen through the
    # pixel centres of columns 124, 125 (robotic: 1.0204083, 0.98).
    np.testing.assert_allclose(depth[50, 126:137], 0.95, atol=1e-5)
    assert depth[50, 124] == pytest.approx(0.25 * 100 / 24.5, abs=1e-5)
    assert depth[50, 125] == pytest.approx(0.25 * 100 / 25.5, abs=1e-5)
    assert depth[0, 0] == -1.0 and tuple(rgb[0, 0]) == (255, 255, 255)
    seg = cam.computeSegmentationImage()
    assert tuple(seg[50, 130]) == (128, 128, 0)  # frame 3, robotic's color
    assert tuple(seg[80, 100]) == (0, 0, 128)  # frame 4
    assert tuple(seg[0, 0]) == (255, 255, 255)


def test_visuals_only_false_draws_transparent_shapes():
    C = calibration_scene()
    C.getFrame("cam").setPosition([0, 0, 0.2])
    cam = CameraView(C)
    cam.setCamera(C.getFrame("cam"))
    _, depth = cam.computeImageAndDepth(C, visualsOnly=False)
    # The alpha-0.5 plate (lower face at z = 0.49) now occludes the centre.
    assert depth[50, 100] == pytest.approx(0.29, abs=1e-5)
    assert cam.computeSegmentationID()[50, 100] == C.getFrameNames().index("plane")


def test_point_cloud_of_a_plane():
    # A 0.8 × 0.4 plate 1.5 m above an unrotated camera: depthImage2PointCloud gives
    # z = 1.5 and x, y spanning the plate (to a pixel), and the world points lie on it.
    C = ry.Config()
    cam = C.addFrame("cam").setPosition([0.1, -0.2, 1.0]).setShape(ry.ST.marker, [0.1])
    cam.setAttributes({"focalLength": 1.0, "width": 160.0, "height": 120.0, "zRange": [0.1, 10.0]})
    C.addFrame("plate").setPosition([0.1, -0.2, 2.55]).setShape(ry.ST.box, [0.8, 0.4, 0.1]).setColor([1, 1, 1])
    view = CameraView(C)
    view.setCamera(C.getFrame("cam"))
    _, depth = view.computeImageAndDepth(C)
    fxycxy = view.getFxycxy()
    pts = ry.depthImage2PointCloud(depth, fxycxy)
    hit = depth > 0
    assert hit.sum() > 1000
    np.testing.assert_allclose(pts[hit][:, 2], 1.5, atol=1e-5)
    pixel = 1.5 / fxycxy[0]
    assert pts[hit][:, 0].max() == pytest.approx(0.4, abs=pixel)
    assert pts[hit][:, 0].min() == pytest.approx(-0.4, abs=pixel)
    assert pts[hit][:, 1].max() == pytest.approx(0.2, abs=pixel)
    world = pts[hit] + np.array([0.1, -0.2, 1.0])  # the camera frame is unrotated
    np.testing.assert_allclose(world[:, 2], 2.5, atol=1e-5)


def test_camera_follows_its_frame():
    C = calibration_scene()
    cam = CameraView(C)
    cam.setCamera(C.getFrame("cam"))
    b = C.getFrameNames().index("b")
    _, d0 = cam.computeImageAndDepth(C)
    s0 = cam.computeSegmentationID()
    C.getFrame("cam").setPosition([0, 0, 2.5])
    _, d1 = cam.computeImageAndDepth(C)
    s1 = cam.computeSegmentationID()
    # Box b's lower face: 0.95 above the camera at z = 2, 0.45 above it at z = 2.5, and
    # it covers more pixels.
    assert d0[s0 == b].min() == pytest.approx(0.95, abs=1e-5)
    assert d1[s1 == b].min() == pytest.approx(0.45, abs=1e-5)
    assert (s1 == b).sum() > 3 * (s0 == b).sum()


def test_offscreen_viewer_images_and_png(tmp_path):
    C = panda_single()
    assert C.view(offscreen=True) == 0
    V = C.viewer()
    assert V is C.get_viewer()
    rgb, depth = V.getRgb(), V.getDepth()
    assert rgb.shape == (500, 600, 3) and rgb.dtype == np.uint8
    assert depth.shape == (500, 600) and depth.dtype == np.float32
    np.testing.assert_allclose(V.getCamera_fxycxy(), [500 * 3**0.5, 500 * 3**0.5, 300, 250], rtol=1e-9)
    # The table is in view: about half the image is nearer than the far background.
    assert 0.2 < (depth > 0).mean() < 0.95
    path = V.savePng(str(tmp_path / "vid") + "/")
    assert path.endswith("000000.png")
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    w, h = struct.unpack(">II", data[16:24])
    assert (w, h) == (600, 500)
    # The PNG holds exactly the pixels of getRgb.
    idat = data[data.index(b"IDAT") + 4 : data.index(b"IEND") - 8]
    raw = np.frombuffer(zlib.decompress(idat), np.uint8).reshape(500, 1 + 600 * 3)
    np.testing.assert_array_equal(raw[:, 1:].reshape(500, 600, 3), rgb)
    assert V.savePng(str(tmp_path / "one.png")).endswith("one.png")


def test_offscreen_viewer_camera_control():
    C = panda_single()
    C.view(offscreen=True)
    V = C.viewer()
    V.setCamera(C.getFrame("cameraTop"))
    assert V.getRgb().shape == (360, 640, 3)
    np.testing.assert_allclose(V.getCamera_fxycxy(), [322.2, 322.2, 320, 180], atol=1e-9)
    # Straight down onto the table top (z = 0.65) from 2 m: depth 1.35 at the centre.
    V.setWindow("small", 150, 125)
    V.setCameraPose([0.5, 0.5, 2.0, 0, 1, 0, 0])
    np.testing.assert_allclose(V.getCamera_pose(), [0.5, 0.5, 2.0, 0, 1, 0, 0])
    assert V.getRgb().shape == (125, 150, 3)
    assert V.getDepth()[62, 75] == pytest.approx(1.35, abs=1e-4)
    # Moving the arm changes the image only after the next view().
    before = V.getRgb().copy()
    V.setCameraPose([0.0, 0.5, 2.2, 0, 1, 0, 0])
    moved = V.getRgb().copy()
    assert not np.array_equal(before, moved)
    q = C.getJointState()
    C.setJointState(q + 0.3)
    assert np.array_equal(V.getRgb(), moved)
    C.view(offscreen=True)
    assert not np.array_equal(V.getRgb(), moved)


def test_view_snapshot_png():
    C = panda_single()
    snap = C.view_snapshot()
    assert snap._repr_png_()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ValueError):
        C.view_snapshot("gif")


def test_bad_camera_attributes_raise():
    C = ry.Config()
    C.addFrame("cam").setShape(ry.ST.marker, [0.1]).setAttributes({"width": 0.0})
    cam = CameraView(C)
    cam.setCamera("cam")
    with pytest.raises(ValueError, match="width"):
        cam.computeImageAndDepth(C)
    with pytest.raises(RuntimeError):
        CameraView(C).computeSegmentationID()


def test_camera_view_sensor_has_no_constructor_as_in_robotic() -> None:
    # robotic binds the type without a constructor or methods: constructing it is a TypeError.
    with pytest.raises(TypeError, match="No constructor defined"):
        ry.CameraViewSensor()
    assert [m for m in dir(ry.CameraViewSensor) if not m.startswith("_")] == []
