//! The functions `robotic_rs._viewer` reads a configuration's frames, poses and meshes
//! with: `_view_signature`, `_view_frames`, `_view_rel_poses`, `_view_mesh`.

use crate::config::PyConfig;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use ry_kin::transform::pose_to_7;
use ry_kin::FrameId;
use ry_render::SEG_BACKGROUND;
use std::hash::{Hash, Hasher};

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
pub(crate) fn _view_signature(config: &Bound<'_, PyConfig>) -> PyResult<u64> {
    Ok(frames_signature(
        &crate::errors::read(config, "the Config")?.inner,
    ))
}

/// One tuple per frame: `(uid, name, parent uid or -1, shape)` with shape `None` or
/// `(type, size, rgba, signature, camera, has_color)` where camera is `None` or
/// `(focalLength, width, height)` and has_color tells an explicit color from the default; and the signature of the whole tree.
#[pyfunction]
pub(crate) fn _view_frames<'py>(
    py: Python<'py>,
    config: &Bound<'py, PyConfig>,
) -> PyResult<(u64, Vec<Bound<'py, PyTuple>>)> {
    let cfg = crate::errors::read(config, "the Config")?;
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
    config: &Bound<'py, PyConfig>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let cfg = crate::errors::read(config, "the Config")?;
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
    config: &Bound<'py, PyConfig>,
    index: usize,
) -> PyResult<Option<Bound<'py, PyTuple>>> {
    let cfg = crate::errors::read(config, "the Config")?;
    let frame = cfg
        .inner
        .frame(FrameId(index))
        .map_err(|e| PyErr::from(crate::errors::CoreError::from(e)))?;
    let Some(shape) = &frame.shape else {
        return Ok(None);
    };
    // Points and line segments: the vertices (with their colors), no triangles.
    let mesh = if matches!(
        shape.kind,
        ry_kin::ShapeKind::PointCloud | ry_kin::ShapeKind::Lines
    ) {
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
