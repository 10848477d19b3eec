//! The classes of the Python package that native calls return (`Config` from `KOMO.getConfig`,
//! `NLP_SolverOptions`, the enums `ST`, `JT`, `OT`). The package hands them over once at
//! import (`_native._register_python_types`), so the native module never imports the
//! package back; before that (the native module imported on its own) the calls return the
//! native class, a dict, or a plain integer.

use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyDict;

static TYPES: PyOnceLock<Py<PyDict>> = PyOnceLock::new();

fn types(py: Python<'_>) -> &Bound<'_, PyDict> {
    TYPES.get_or_init(py, || PyDict::new(py).unbind()).bind(py)
}

/// Registers the package's classes by name (a later registration of a name replaces it).
#[pyfunction]
pub(crate) fn _register_python_types(py: Python<'_>, classes: &Bound<'_, PyDict>) -> PyResult<()> {
    types(py).update(classes.as_mapping())
}

/// The registered class of this name.
pub(crate) fn get<'py>(py: Python<'py>, name: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
    types(py).get_item(name)
}

/// The member of the registered enum `enum_name` (`ST`, `JT`, `OT`) with this value, as the
/// reference returns; the plain integer for values the enum does not list (circleZ, path,
/// direction) or when the enum is not registered.
pub(crate) fn enum_member<'py>(py: Python<'py>, enum_name: &str, v: i64) -> PyResult<Bound<'py, PyAny>> {
    if let Some(cls) = get(py, enum_name)? {
        if let Ok(member) = cls.call1((v,)) {
            return Ok(member);
        }
    }
    Ok(v.into_pyobject(py)?.into_any())
}
