//! Camera images and the viewer's scene data: `CameraView` (RAI's class over the
//! `ry_render` CPU renderer), the internal `_Renderer` of the offscreen viewer, and the
//! functions `robotic_rs._viewer` reads a configuration's frames, poses and meshes with
//! (`_view_signature`, `_view_frames`, `_view_rel_poses`, `_view_mesh`).

use crate::config::{frame_id, Config};
use crate::conv::vec_n;
use crate::frame::Frame;
use numpy::{PyArray1, PyArray2, PyArray3, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use ry_kin::transform::{pose_from_7, pose_to_7};
use ry_kin::FrameId;
use ry_render::{Camera, Images, RenderOptions, Renderer, SEG_BACKGROUND};
use std::hash::{Hash, Hasher};

fn render_err(e: ry_render::RenderError) -> PyErr {
    match e {
        ry_render::RenderError::Kin(k) => PyErr::from(crate::errors::CoreError::from(k)),
        other => pyo3::exceptions::PyValueError::new_err(other.to_string()),
    }
}

fn rgb_array<'py>(py: Python<'py>, img: &Images) -> PyResult<Bound<'py, PyArray3<u8>>> {
    PyArray1::from_slice(py, &img.rgb).reshape([img.height, img.width, 3])
}

fn depth_array<'py>(py: Python<'py>, img: &Images) -> PyResult<Bound<'py, PyArray2<f32>>> {
    PyArray1::from_slice(py, &img.depth).reshape([img.height, img.width])
}

fn seg_array<'py>(py: Python<'py>, img: &Images) -> PyResult<Bound<'py, PyArray2<u32>>> {
    PyArray1::from_slice(py, &img.segmentation).reshape([img.height, img.width])
}

fn seg_image<'py>(py: Python<'py>, img: &Images) -> PyResult<Bound<'py, PyArray3<u8>>> {
    let rgb: Vec<u8> = img
        .segmentation
        .iter()
        .flat_map(|&id| ry_render::segmentation_color(id))
        .collect();
    PyArray1::from_vec(py, rgb).reshape([img.height, img.width, 3])
}

/// Renders with the GIL released; world poses are brought up to date first.
fn render_config(
    py: Python<'_>,
    config: &Bound<'_, Config>,
    renderer: &mut Renderer,
    camera: &Camera,
    options: &RenderOptions,
) -> PyResult<Images> {
    let mut c = config
        .try_borrow_mut()
        .map_err(|e| crate::errors::RyError::new_err(e.to_string()))?;
    c.inner.ensure_kinematics();
    let inner: &ry_kin::Config = &c.inner;
    Ok(py.detach(|| renderer.render(inner, camera, options)))
}

/// Simulated camera images of a configuration (RAI's `CameraView`), drawn on the CPU:
/// RGB, depth (metres, camera-frame z, −1 where nothing is hit) and segmentation (frame
/// IDs). The camera frame's `focalLength` (relative to the image height), `width`,
/// `height` and `zRange` are read at every `computeImageAndDepth`, with its pose, so a
/// camera on the robot follows it. The camera looks along +z of its frame, rows along +y.
#[pyclass(module = "robotic_rs._native", name = "CameraView")]
#[derive(Debug)]
pub struct CameraView {
    renderer: Renderer,
    camera_name: Option<String>,
    camera: Option<Camera>,
    last: Option<Images>,
}

#[pymethods]
impl CameraView {
    /// `CameraView(config, offscreen=True)`; the images are always computed offscreen.
    #[new]
    #[pyo3(signature = (config, offscreen = true))]
    fn new(config: &Bound<'_, Config>, offscreen: bool) -> CameraView {
        let _ = (config, offscreen);
        CameraView {
            renderer: Renderer::new(),
            camera_name: None,
            camera: None,
            last: None,
        }
    }

    /// Uses this frame (a `Frame` or its name) as the camera.
    fn setCamera(&mut self, py: Python<'_>, cameraFrameName: &Bound<'_, PyAny>) -> PyResult<()> {
        let (name, camera) = if let Ok(f) = cameraFrameName.cast::<Frame>() {
            let f = f.borrow();
            let cfg = f.config.bind(py);
            let mut c = cfg
                .try_borrow_mut()
                .map_err(|e| crate::errors::RyError::new_err(e.to_string()))?;
            c.inner.ensure_kinematics();
            let id = frame_id(&c.inner, cameraFrameName)?;
            let name = c
                .inner
                .frame(id)
                .map(|fr| fr.name.clone())
                .map_err(|e| PyErr::from(crate::errors::CoreError::from(e)))?;
            (name, Some(Camera::from_frame(&c.inner, id).map_err(render_err)?))
        } else {
            let name: String = cameraFrameName.extract().map_err(|_| {
                pyo3::exceptions::PyTypeError::new_err(format!(
                    "setCamera: expected a Frame or a frame name, given {}",
                    crate::conv::type_name(cameraFrameName)
                ))
            })?;
            (name, None)
        };
        self.camera_name = Some(name);
        self.camera = camera;
        Ok(())
    }

    /// `(rgb, depth)`: H × W × 3 uint8 and H × W float32 (metres). `visualsOnly=True`
    /// draws only opaque shapes (RAI's collision shapes are transparent); `False` draws
    /// every surface shape as opaque. `simulateDepthNoise` is accepted and ignored.
    #[pyo3(signature = (config, simulateDepthNoise = false, visualsOnly = true))]
    fn computeImageAndDepth<'py>(
        &mut self,
        py: Python<'py>,
        config: &Bound<'py, Config>,
        simulateDepthNoise: bool,
        visualsOnly: bool,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let _ = simulateDepthNoise;
        let camera = {
            let mut c = config
                .try_borrow_mut()
                .map_err(|e| crate::errors::RyError::new_err(e.to_string()))?;
            c.inner.ensure_kinematics();
            match &self.camera_name {
                Some(name) => {
                    let id = c
                        .inner
                        .get(name)
                        .map_err(|e| PyErr::from(crate::errors::CoreError::from(e)))?;
                    Camera::from_frame(&c.inner, id).map_err(render_err)?
                }
                None => Camera::viewer_default(),
            }
        };
        let img = render_config(
            py,
            config,
            &mut self.renderer,
            &camera,
            &RenderOptions::camera(visualsOnly),
        )?;
        let out = PyTuple::new(
            py,
            [rgb_array(py, &img)?.into_any(), depth_array(py, &img)?.into_any()],
        )?;
        self.camera = Some(camera);
        self.last = Some(img);
        Ok(out)
    }

    /// H × W uint32 frame IDs of the last `computeImageAndDepth` (0xFFFFFF: none).
    fn computeSegmentationID<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<u32>>> {
        match &self.last {
            Some(img) => seg_array(py, img),
            None => Err(crate::errors::RyError::new_err(
                "computeSegmentationID: call computeImageAndDepth(C) first",
            )),
        }
    }

    /// H × W × 3 uint8 segmentation colors (PASCAL VOC palette of the frame IDs).
    fn computeSegmentationImage<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<u8>>> {
        match &self.last {
            Some(img) => seg_image(py, img),
            None => Err(crate::errors::RyError::new_err(
                "computeSegmentationImage: call computeImageAndDepth(C) first",
            )),
        }
    }

    /// `[fx, fy, cx, cy]` of the camera in pixels.
    fn getFxycxy<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let cam = self.camera.clone().unwrap_or_else(Camera::viewer_default);
        PyArray1::from_slice(py, &cam.fxycxy())
    }
}

/// The offscreen viewer's renderer (internal: `robotic_rs._viewer` drives it).
#[pyclass(module = "robotic_rs._native", name = "_Renderer")]
#[derive(Debug, Default)]
pub struct PyRenderer {
    renderer: Renderer,
}

#[pymethods]
impl PyRenderer {
    #[new]
    fn new() -> PyRenderer {
        PyRenderer::default()
    }

    /// `(rgb, depth, segmentation)` of `config` seen from the camera `pose` (7-vector,
    /// looking along its +z); `mode` is "viewer" (transparent shapes blended, markers),
    /// "visuals" (opaque shapes) or "all" (every surface opaque).
    #[pyo3(signature = (config, pose, width, height, focalLength, zRange, mode = "viewer", threads = 0))]
    #[allow(
        clippy::too_many_arguments,
        reason = "mirrors the camera attributes one to one"
    )]
    fn render<'py>(
        &mut self,
        py: Python<'py>,
        config: &Bound<'py, Config>,
        pose: &Bound<'py, PyAny>,
        width: usize,
        height: usize,
        focalLength: f64,
        zRange: &Bound<'py, PyAny>,
        mode: &str,
        threads: usize,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let p = vec_n(pose, "pose", 7)?;
        let z = vec_n(zRange, "zRange", 2)?;
        let pose7 = [p[0], p[1], p[2], p[3], p[4], p[5], p[6]];
        let camera =
            Camera::new(pose_from_7(&pose7), width, height, focalLength, [z[0], z[1]]).map_err(render_err)?;
        let mut options = match mode {
            "viewer" => RenderOptions::viewer(),
            "visuals" => RenderOptions::camera(true),
            "all" => RenderOptions::camera(false),
            other => {
                return Err(pyo3::exceptions::PyValueError::new_err(format!(
                    "render: mode must be 'viewer', 'visuals' or 'all', given '{other}'"
                )))
            }
        };
        options.threads = threads;
        let img = render_config(py, config, &mut self.renderer, &camera, &options)?;
        PyTuple::new(
            py,
            [
                rgb_array(py, &img)?.into_any(),
                depth_array(py, &img)?.into_any(),
                seg_array(py, &img)?.into_any(),
            ],
        )
    }
}

/// The color hash of a shape's RGBA (and whether it came from the file).
fn shape_signature(shape: &ry_kin::Shape) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    ry_render::geometry_key(shape).hash(&mut h);
    for c in shape.rgba() {
        c.to_bits().hash(&mut h);
    }
    shape.color.is_some().hash(&mut h);
    h.finish()
}

fn frames_signature(c: &ry_kin::Config) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    for f in c.frames() {
        f.uid.hash(&mut h);
        f.parent
            .map(|p| c.frames().get(p.0).map_or(u64::MAX, |pf| pf.uid))
            .hash(&mut h);
        f.shape.as_ref().map(shape_signature).hash(&mut h);
    }
    h.finish()
}

/// A hash of the frame tree and every shape (not the poses): equal hashes mean the
/// viewer's scene only needs new poses.
#[pyfunction]
pub(crate) fn _view_signature(config: &Bound<'_, Config>) -> u64 {
    frames_signature(&config.borrow().inner)
}

/// One tuple per frame: `(uid, name, parent uid or -1, shape)` with shape `None` or
/// `(type, size, rgba, signature, camera, has_color)` where camera is `None` or
/// `(focalLength, width, height)` and has_color tells an explicit color from the default; and the signature of the whole tree.
#[pyfunction]
pub(crate) fn _view_frames<'py>(
    py: Python<'py>,
    config: &Bound<'py, Config>,
) -> PyResult<(u64, Vec<Bound<'py, PyTuple>>)> {
    let cfg = config.borrow();
    let c = &cfg.inner;
    let mut out = Vec::with_capacity(c.frame_count());
    for f in c.frames() {
        let parent: i64 = f
            .parent
            .and_then(|p| c.frames().get(p.0))
            .map_or(-1, |pf| pf.uid as i64);
        let shape = match &f.shape {
            None => py.None().into_bound(py),
            Some(s) => {
                let cam = match (
                    f.attributes.get("focalLength"),
                    f.attributes.get("width"),
                    f.attributes.get("height"),
                ) {
                    (
                        Some(ry_graph::Value::Number(fl)),
                        Some(ry_graph::Value::Number(w)),
                        Some(ry_graph::Value::Number(h)),
                    ) => (*fl, *w, *h).into_pyobject(py)?.into_any(),
                    _ => py.None().into_bound(py),
                };
                (
                    s.kind.value(),
                    s.size.clone(),
                    s.rgba(),
                    shape_signature(s),
                    cam,
                    s.color.is_some(),
                )
                    .into_pyobject(py)?
                    .into_any()
            }
        };
        out.push((f.uid, f.name.as_str(), parent, shape).into_pyobject(py)?);
    }
    Ok((frames_signature(c), out))
}

/// Relative poses (N × 7, `[x y z qw qx qy qz]`; a root's is its world pose).
#[pyfunction]
pub(crate) fn _view_rel_poses<'py>(
    py: Python<'py>,
    config: &Bound<'py, Config>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let cfg = config.borrow();
    let rel = &cfg.inner.state().rel;
    let flat: Vec<f64> = rel.iter().flat_map(pose_to_7).collect();
    PyArray1::from_vec(py, flat).reshape([rel.len(), 7])
}

/// The mesh the viewer draws for frame `index`: `(positions f32 N×3, triangles u32 M×3,
/// colors u8 N×3 or None)`, the same tessellation the renderer uses; `None` for shapes
/// without a surface. For a `pointCloud` the triangles are empty.
#[pyfunction]
pub(crate) fn _view_mesh<'py>(
    py: Python<'py>,
    config: &Bound<'py, Config>,
    index: usize,
) -> PyResult<Option<Bound<'py, PyTuple>>> {
    let cfg = config.borrow();
    let frame = cfg
        .inner
        .frame(FrameId(index))
        .map_err(|e| PyErr::from(crate::errors::CoreError::from(e)))?;
    let Some(shape) = &frame.shape else {
        return Ok(None);
    };
    let mesh = if shape.kind == ry_kin::ShapeType::PointCloud {
        shape.mesh.as_deref().map(|m| ry_render::TriMesh {
            positions: m
                .vertices
                .iter()
                .map(|p| [p.x as f32, p.y as f32, p.z as f32])
                .collect(),
            colors: m.colors.clone(),
            ..ry_render::TriMesh::default()
        })
    } else {
        ry_render::tessellate::tessellate(shape, ry_render::tessellate::SEGMENTS)
    };
    let Some(mesh) = mesh else { return Ok(None) };
    let n = mesh.positions.len();
    let pos: Vec<f32> = mesh.positions.iter().flatten().copied().collect();
    let tri: Vec<u32> = mesh.triangles.iter().flatten().copied().collect();
    let positions = PyArray1::from_vec(py, pos).reshape([n, 3])?;
    let triangles = PyArray1::from_vec(py, tri).reshape([mesh.triangles.len(), 3])?;
    let colors = match &mesh.colors {
        Some(cs) => {
            let bytes: Vec<u8> = cs
                .iter()
                .flatten()
                .map(|&x| (x.clamp(0.0, 1.0) * 255.0 + 0.5) as u8)
                .collect();
            PyArray1::from_vec(py, bytes).reshape([n, 3])?.into_any()
        }
        None => py.None().into_bound(py),
    };
    Ok(Some(PyTuple::new(
        py,
        [positions.into_any(), triangles.into_any(), colors],
    )?))
}

/// The segmentation value of "no shape" (0xFFFFFF).
pub(crate) const SEGMENTATION_BACKGROUND: u32 = SEG_BACKGROUND;

/// Registers the classes and functions of this module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<CameraView>()?;
    m.add_class::<PyRenderer>()?;
    m.add_function(wrap_pyfunction!(_view_signature, m)?)?;
    m.add_function(wrap_pyfunction!(_view_frames, m)?)?;
    m.add_function(wrap_pyfunction!(_view_rel_poses, m)?)?;
    m.add_function(wrap_pyfunction!(_view_mesh, m)?)?;
    m.add("_SEGMENTATION_BACKGROUND", SEGMENTATION_BACKGROUND)?;
    Ok(())
}
