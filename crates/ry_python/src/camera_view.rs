//! `CameraView`: simulated camera images of a configuration, over the `ry_render` CPU
//! renderer.

use crate::config::{frame_id, PyConfig};
use crate::conv::{depth_array, rgb_array, seg_array, seg_image};
use crate::errors::CoreError;
use crate::frame::PyFrame;
use crate::renderer::render_config;
use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use ry_render::{Camera, Images, RenderOptions, Renderer};

/// Simulated camera images of a configuration (RAI's `CameraView`), drawn on the CPU:
/// RGB, depth (metres, camera-frame z, −1 where nothing is hit) and segmentation (frame
/// IDs). The camera frame's `focalLength` (relative to the image height), `width`,
/// `height` and `zRange` are read at every `computeImageAndDepth`, with its pose, so a
/// camera on the robot follows it. The camera looks along +z of its frame, rows along +y.
#[pyclass(module = "robotic_rs._native", name = "CameraView")]
#[derive(Debug)]
pub struct PyCameraView {
    renderer: Renderer,
    camera_name: Option<String>,
    camera: Option<Camera>,
    last: Option<Images>,
}

#[pymethods]
impl PyCameraView {
    /// `CameraView(config, offscreen=True)`; the images are always computed offscreen.
    #[new]
    #[pyo3(signature = (config, offscreen = true))]
    fn new(config: &Bound<'_, PyConfig>, offscreen: bool) -> PyCameraView {
        let _ = (config, offscreen);
        PyCameraView {
            renderer: Renderer::new(),
            camera_name: None,
            camera: None,
            last: None,
        }
    }

    /// Uses this frame (a `Frame` or its name) as the camera.
    fn setCamera(&mut self, py: Python<'_>, cameraFrameName: &Bound<'_, PyAny>) -> PyResult<()> {
        let (name, camera) = if let Ok(f) = cameraFrameName.cast::<PyFrame>() {
            let f = f.get();
            let cfg = f.config.bind(py);
            let mut c = crate::errors::write(cfg, "the Config of the camera frame")?;
            c.inner.ensure_kinematics();
            let id = frame_id(&c.inner, cameraFrameName)?;
            let name = c
                .inner
                .frame(id)
                .map(|fr| fr.name.clone())
                .map_err(|e| PyErr::from(crate::errors::CoreError::from(e)))?;
            (
                name,
                Some(Camera::from_frame(&c.inner, id).map_err(CoreError::from)?),
            )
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
        config: &Bound<'py, PyConfig>,
        simulateDepthNoise: bool,
        visualsOnly: bool,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let _ = simulateDepthNoise;
        let camera = {
            let mut c = crate::errors::write(config, "the Config to render")?;
            c.inner.ensure_kinematics();
            match &self.camera_name {
                Some(name) => {
                    let id = c
                        .inner
                        .get(name)
                        .map_err(|e| PyErr::from(crate::errors::CoreError::from(e)))?;
                    Camera::from_frame(&c.inner, id).map_err(CoreError::from)?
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
