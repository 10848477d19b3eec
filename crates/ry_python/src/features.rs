//! `Config.eval` and the collision calls: argument conversion around `ry_kin::features`.

use crate::config::Config;
use crate::errors::CoreError;
use pyo3::prelude::*;

pub(crate) fn eval<'py>(
    _c: &mut Config,
    _py: Python<'py>,
    fs: i32,
    _frames: Option<&Bound<'_, PyAny>>,
    _scale: Option<&Bound<'_, PyAny>>,
    _target: Option<&Bound<'_, PyAny>>,
    _order: i32,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    Err(CoreError::Runtime(format!("feature {fs}: features land with the features issue")).into())
}

pub(crate) fn compute_collisions(_c: &mut Config) -> PyResult<()> {
    Err(CoreError::Runtime("collisions land with the features issue".into()).into())
}

pub(crate) fn get_collisions(_c: &mut Config, _below: f64) -> PyResult<Vec<(String, String, f64)>> {
    Err(CoreError::Runtime("collisions land with the features issue".into()).into())
}

pub(crate) fn total_violation(_c: &mut Config, _max: bool) -> PyResult<f64> {
    Err(CoreError::Runtime("collisions land with the features issue".into()).into())
}

pub(crate) fn collidable_pairs(_c: &mut Config) -> PyResult<Vec<String>> {
    Err(CoreError::Runtime("collisions land with the features issue".into()).into())
}
