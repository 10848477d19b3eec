//! `Config.eval` and the collision calls: argument conversion around `ry_kin::features`
//! and `ry_kin::collision`.

use crate::config::{frame_ids, Config};
use crate::conv::{arr1, arr2_with, mat_f64, vec_f64};
use crate::errors::{guard, CoreError};
use pyo3::prelude::*;
use ry_kin::features::{self, Scale};

/// A `scale` or `target` argument. A bare Python float (or 0-d array) is ignored, as the
/// reference does (it converts it to an empty array), with a warning so that the slip does
/// not go unnoticed; lists and arrays act.
pub(crate) fn bare_scalar(py: Python<'_>, obj: &Bound<'_, PyAny>, what: &str) -> PyResult<bool> {
    let ndim0 = obj.getattr("ndim").ok().and_then(|d| d.extract::<usize>().ok()) == Some(0);
    if obj.is_instance_of::<pyo3::types::PyFloat>() || obj.is_instance_of::<pyo3::types::PyInt>() || ndim0 {
        let warnings = py.import("warnings")?;
        warnings.call_method1(
            "warn",
            (format!(
                "{what} given as a bare number is ignored (as in robotic); pass a list, e.g. [{}]",
                obj.str()?
            ),),
        )?;
        return Ok(true);
    }
    Ok(false)
}

pub(crate) fn scale_arg(py: Python<'_>, scale: Option<&Bound<'_, PyAny>>) -> PyResult<Scale> {
    let Some(s) = scale.filter(|s| !s.is_none()) else {
        return Ok(Scale::None);
    };
    if bare_scalar(py, s, "scale")? {
        return Ok(Scale::None);
    }
    let (rows, cols, data) = mat_f64(s, "scale")?;
    ry_kin::check_vector("scale", &data, data.len()).map_err(|e| PyErr::from(CoreError::from(e)))?;
    let ndim: usize = s
        .getattr("ndim")
        .ok()
        .and_then(|d| d.extract().ok())
        .unwrap_or_else(|| if rows > 1 || nested_list(s) { 2 } else { 1 });
    Ok(match (ndim, rows, cols) {
        (_, _, 0) => Scale::None,
        (2, r, _) => Scale::Matrix { rows: r, data },
        _ => Scale::Vector(data),
    })
}

fn nested_list(obj: &Bound<'_, PyAny>) -> bool {
    obj.get_item(0).is_ok_and(|first| {
        first.is_instance_of::<pyo3::types::PyList>() || first.is_instance_of::<pyo3::types::PyTuple>()
    })
}

pub(crate) fn target_arg(py: Python<'_>, target: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<f64>> {
    let Some(t) = target.filter(|t| !t.is_none()) else {
        return Ok(Vec::new());
    };
    if bare_scalar(py, t, "target")? {
        return Ok(Vec::new());
    }
    let v = vec_f64(t, "target")?;
    ry_kin::check_vector("target", &v, v.len()).map_err(|e| PyErr::from(CoreError::from(e)))?;
    Ok(v)
}

pub(crate) fn eval<'py>(
    c: &mut Config,
    py: Python<'py>,
    fs: i32,
    frames: Option<&Bound<'_, PyAny>>,
    scale: Option<&Bound<'_, PyAny>>,
    target: Option<&Bound<'_, PyAny>>,
    order: i32,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let ids = match frames {
        Some(f) => frame_ids(&c.inner, f)?,
        None => Vec::new(),
    };
    let scale = scale_arg(py, scale)?;
    let target = target_arg(py, target)?;
    let ev = guard(|| {
        let f = features::make_feature(fs, ids)?;
        if order > 0 || f.min_order() > 0 {
            return Err(CoreError::Runtime(format!(
                "{}: order {} needs several configurations (use it in KOMO); Config.eval evaluates order 0 only",
                f.name(&c.inner),
                order.max(i32::try_from(f.min_order()).unwrap_or(1))
            )));
        }
        Ok(features::eval(&mut c.inner, f.as_ref(), &target, &scale)?)
    })?;
    let (d, n) = (ev.y.len(), ev.j.ncols());
    if d == 0 || n == 0 {
        // The reference returns an empty array for degenerate Jacobians.
        return Ok((arr1(py, &ev.y).into_any(), arr1(py, &[]).into_any()));
    }
    // nalgebra is column-major; numpy wants rows.
    let j = arr2_with(py, d, n, |out| {
        for (k, col) in ev.j.column_iter().enumerate() {
            for (r, v) in col.iter().enumerate() {
                out[r * n + k] = *v;
            }
        }
    })?;
    Ok((arr1(py, &ev.y).into_any(), j.into_any()))
}

pub(crate) fn compute_collisions(c: &mut Config) -> PyResult<()> {
    guard(|| Ok(c.inner.compute_proxies(0.0)?))
}

pub(crate) fn get_collisions(c: &mut Config, below: f64) -> PyResult<Vec<(String, String, f64)>> {
    guard(|| {
        c.inner.compute_proxies(below.max(0.0))?;
        let names = c.inner.frames();
        Ok(c.inner
            .proxies()
            .iter()
            .filter(|p| p.distance <= below)
            .map(|p| (names[p.a.0].name.clone(), names[p.b.0].name.clone(), p.distance))
            .collect())
    })
}

pub(crate) fn total_violation(c: &mut Config, max: bool) -> PyResult<f64> {
    guard(|| Ok(c.inner.total_violation(max)?))
}

pub(crate) fn collidable_pairs(c: &mut Config) -> PyResult<Vec<String>> {
    guard(|| {
        let pairs = c.inner.collidable_pairs();
        let f = c.inner.frames();
        Ok(pairs
            .into_iter()
            .flat_map(|(a, b)| [f[a.0].name.clone(), f[b.0].name.clone()])
            .collect())
    })
}
