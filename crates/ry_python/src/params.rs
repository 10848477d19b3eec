//! `_read_params_file`: a `.g` file of parameters (`rai.cfg`, `params_file`) as a dict, for
//! the parameter registry of `robotic_rs._params`.

use crate::conv::graph_to_dict;
use crate::errors::{guard, CoreError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The nodes of a `.g` file as `{name: value}` (numbers as floats, arrays as lists,
/// sub-graphs as dicts); parse errors name file, line and column.
#[pyfunction]
pub(crate) fn _read_params_file<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
) -> PyResult<Bound<'py, PyDict>> {
    let graph = guard(|| ry_graph::read_file(&path).map_err(CoreError::from))?;
    graph_to_dict(py, &graph)
}
