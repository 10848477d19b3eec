//! The parts of robotic's API that robotic_rs does not implement: calling one raises
//! `NotImplementedError` naming the call, never an `AttributeError` (README: "Not
//! implemented" lists them). The native `Frame` reaches them through `__getattr__`, which
//! Python asks only for names the class does not define; the Python classes (`Config`,
//! `KOMO`, `BotOp`) define theirs with `_not_implemented.method`.

use pyo3::exceptions::{PyAttributeError, PyNotImplementedError};
use pyo3::prelude::*;
use pyo3::types::{PyCFunction, PyDict, PyTuple};

/// robotic's members per native class that robotic_rs does not implement.
const MISSING: &[(&str, &[&str])] = &[(
    "Frame",
    &["convertDecomposedShapeToChildFrames", "setTextureFile"],
)];

/// The error a call of the unimplemented `call` (`Class.method`) raises.
pub(crate) fn error(call: &str) -> PyErr {
    PyNotImplementedError::new_err(format!(
        "{call} is not implemented in robotic_rs (README: \"Not implemented\")"
    ))
}

/// For `class.__getattr__(name)`: a function that raises [`error`] when called, if
/// robotic has `name` and robotic_rs does not implement it; else the usual
/// `AttributeError`.
pub(crate) fn missing_attr(py: Python<'_>, class: &str, name: &str) -> PyResult<Py<PyAny>> {
    let listed = MISSING
        .iter()
        .any(|(c, names)| *c == class && names.contains(&name));
    if !listed {
        return Err(PyAttributeError::new_err(format!(
            "'{class}' object has no attribute '{name}'"
        )));
    }
    let call = format!("{class}.{name}");
    let f = PyCFunction::new_closure(
        py,
        None,
        None,
        move |_args: &Bound<'_, PyTuple>, _kwargs: Option<&Bound<'_, PyDict>>| -> PyResult<()> {
            Err(error(&call))
        },
    )?;
    Ok(f.into_any().unbind())
}
