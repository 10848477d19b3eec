//! `_Renderer`: the offscreen viewer's renderer (`robotic_rs._viewer` drives it).

use crate::config::PyConfig;
use crate::conv::{depth_array, rgb_array, seg_array, vec_n};
use crate::errors::{guard, CoreError};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use ry_kin::transform::pose_from_7;
use ry_render::{Camera, Images, RenderOptions, Renderer};

/// Renders with the GIL released; world poses are brought up to date first. The Config is
/// borrowed only while the render takes what it needs (poses, shared meshes), not while
/// it rasterizes, so other threads may use it meanwhile.
pub(crate) fn render_config(
    py: Python<'_>,
    config: &Bound<'_, PyConfig>,
    renderer: &mut Renderer,
    camera: &Camera,
    options: &RenderOptions,
) -> PyResult<Images> {
    let prepared = {
        let mut c = crate::errors::write(config, "the Config to render")?;
        guard(|| {
            c.inner.ensure_kinematics();
            Ok(renderer.prepare(&c.inner, camera, options))
        })?
    };
    py.detach(|| guard(|| Ok(prepared.rasterize())))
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
        config: &Bound<'py, PyConfig>,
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
        let camera = Camera::new(pose_from_7(&pose7), width, height, focalLength, [z[0], z[1]])
            .map_err(CoreError::from)?;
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
