//! `_set_rai_path`: the directory `$RAI_PATH` names in file names and `.g` file tokens
//! (set once by the package at import, to its model directory).

use pyo3::prelude::*;

/// Sets the directory `$RAI_PATH` expands to in `.g` file tokens and `addFile` names.
#[pyfunction]
pub(crate) fn _set_rai_path(path: std::path::PathBuf) {
    ry_graph::set_rai_path(Some(path));
}
