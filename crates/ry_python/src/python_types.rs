//! What native calls take from the Python package: the classes they return (`Config` from
//! `KOMO.getConfig` & co., `NLP_SolverOptions`, the enums `ST`, `JT`, `OT`) and the
//! functions they call (`params_get`, the viewer's `path_view`). The package hands them
//! over at import (`_native._register_python_types`), so the native module never imports
//! the package back; before that (the native module imported on its own) the calls return
//! the native class, a dict or a plain integer, see no parameters and show nothing.

use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyDict;

static TYPES: PyOnceLock<Py<PyDict>> = PyOnceLock::new();

fn types(py: Python<'_>) -> &Bound<'_, PyDict> {
    TYPES.get_or_init(py, || PyDict::new(py).unbind()).bind(py)
}

/// Registers the package's classes and functions by name (a later registration of a name
/// replaces it).
#[pyfunction]
pub(crate) fn _register_python_types(py: Python<'_>, classes: &Bound<'_, PyDict>) -> PyResult<()> {
    types(py).update(classes.as_mapping())
}

/// The registered object of this name.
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

/// A new configuration holding `c`: an instance of the package's `Config` (with `view()`
/// & co.), or of the native class before the package registered it.
pub(crate) fn new_config(py: Python<'_>, c: ry_kin::Config) -> PyResult<Bound<'_, crate::config::PyConfig>> {
    match get(py, "Config")? {
        Some(cls) => {
            let obj = cls.call0()?.cast_into::<crate::config::PyConfig>()?;
            crate::errors::write(&obj, "the new Config")?.inner = c;
            Ok(obj)
        }
        None => Bound::new(py, crate::config::PyConfig { inner: c }),
    }
}
