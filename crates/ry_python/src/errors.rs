//! The exception tree of `robotic_rs` and the mapping of core errors onto it.
//!
//! `RyError` derives from `RuntimeError` because that is what the reference raises, so
//! `except RuntimeError` keeps working. Shape and NaN errors are `ValueError`s (with
//! expected versus given); a deleted frame handle is a `RyError`. Core errors pass through
//! the local wrapper [`CoreError`] because the orphan rule forbids `From<KinError> for
//! PyErr` here; its one `From<CoreError> for PyErr` is the map of every core error type
//! (`GraphError`, `KinError`, `KomoError`, `OptimError`, `PlanError`, `RenderError`, `SimError`) onto
//! the exceptions.

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    robotic_rs,
    RyError,
    PyRuntimeError,
    "Base of every robotic_rs error (a RuntimeError, as the reference raises)."
);
pyo3::create_exception!(
    robotic_rs,
    FrameNotFoundError,
    RyError,
    "A frame name that is not in the configuration."
);
pyo3::create_exception!(
    robotic_rs,
    ParseError,
    RyError,
    "A .g file or text that does not parse (message has file:line:column)."
);
pyo3::create_exception!(
    robotic_rs,
    SolverError,
    RyError,
    "An optimization problem that cannot be solved as posed."
);

/// Any error of the core crates, on its way to Python.
#[derive(Debug)]
pub(crate) enum CoreError {
    Kin(ry_kin::KinError),
    Graph(ry_graph::GraphError),
    Komo(ry_komo::KomoError),
    Optim(ry_optim::OptimError),
    Render(ry_render::RenderError),
    Sim(ry_sim::SimError),
    Plan(ry_plan::PlanError),
    Runtime(String),
}

impl From<ry_kin::KinError> for CoreError {
    fn from(e: ry_kin::KinError) -> Self {
        CoreError::Kin(e)
    }
}

impl From<ry_graph::GraphError> for CoreError {
    fn from(e: ry_graph::GraphError) -> Self {
        CoreError::Graph(e)
    }
}

impl From<ry_komo::KomoError> for CoreError {
    fn from(e: ry_komo::KomoError) -> Self {
        CoreError::Komo(e)
    }
}

impl From<ry_optim::OptimError> for CoreError {
    fn from(e: ry_optim::OptimError) -> Self {
        CoreError::Optim(e)
    }
}

impl From<ry_render::RenderError> for CoreError {
    fn from(e: ry_render::RenderError) -> Self {
        CoreError::Render(e)
    }
}

impl From<ry_sim::SimError> for CoreError {
    fn from(e: ry_sim::SimError) -> Self {
        CoreError::Sim(e)
    }
}

impl From<ry_plan::PlanError> for CoreError {
    fn from(e: ry_plan::PlanError) -> Self {
        CoreError::Plan(e)
    }
}

impl From<CoreError> for PyErr {
    fn from(e: CoreError) -> PyErr {
        use ry_kin::KinError as K;
        match e {
            CoreError::Kin(K::FrameNotFound { name }) => {
                FrameNotFoundError::new_err(format!("frame name '{name}' doesn't exist"))
            }
            CoreError::Kin(K::Graph(g)) | CoreError::Graph(g) => graph_err(&g),
            CoreError::Kin(e @ (K::Shape { .. } | K::NotFinite { .. } | K::InvalidArgument { .. })) => {
                PyValueError::new_err(e.to_string())
            }
            CoreError::Kin(e) => RyError::new_err(e.to_string()),
            CoreError::Komo(ry_komo::KomoError::Kin(k))
            | CoreError::Render(ry_render::RenderError::Kin(k))
            | CoreError::Sim(ry_sim::SimError::Kin(k))
            | CoreError::Plan(ry_plan::PlanError::Kin(k)) => PyErr::from(CoreError::Kin(k)),
            CoreError::Komo(
                e @ (ry_komo::KomoError::TooLarge { .. }
                | ry_komo::KomoError::NotFinite { .. }
                | ry_komo::KomoError::Shape { .. }),
            ) => PyValueError::new_err(e.to_string()),
            CoreError::Plan(e) => PyValueError::new_err(e.to_string()),
            CoreError::Komo(e) => RyError::new_err(e.to_string()),
            CoreError::Optim(e) => SolverError::new_err(e.to_string()),
            CoreError::Render(e) => PyValueError::new_err(e.to_string()),
            CoreError::Sim(e @ ry_sim::SimError::Invalid { .. }) => PyValueError::new_err(e.to_string()),
            CoreError::Sim(e) => RyError::new_err(e.to_string()),
            CoreError::Runtime(m) => RyError::new_err(m),
        }
    }
}

fn graph_err(g: &ry_graph::GraphError) -> PyErr {
    match g {
        ry_graph::GraphError::Io { .. } => RyError::new_err(g.to_string()),
        _ => ParseError::new_err(g.to_string()),
    }
}

/// Runs core code so that neither an error nor a panic escapes as anything but a Python
/// exception of this module: a panic (a bug of ours) becomes a `RyError` naming it.
pub(crate) fn guard<T>(f: impl FnOnce() -> Result<T, CoreError>) -> PyResult<T> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(r) => r.map_err(PyErr::from),
        Err(payload) => {
            let msg = payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Err(RyError::new_err(format!(
                "internal error in robotic_rs (please report): {msg}"
            )))
        }
    }
}

/// The error for one of our objects that another thread is using right now.
pub(crate) fn busy(what: &str) -> PyErr {
    RyError::new_err(format!(
        "{what} is in use by another thread (a call on it, such as a render or a solve, is still running); call again when that call has returned"
    ))
}

/// Borrows one of our Python objects for reading. If another thread holds it for writing,
/// this raises a `RyError` naming `what` (PyO3's `borrow` would panic).
pub(crate) fn read<'py, T: pyo3::PyClass>(obj: &Bound<'py, T>, what: &str) -> PyResult<PyRef<'py, T>> {
    obj.try_borrow().map_err(|_| busy(what))
}

/// Borrows one of our Python objects for writing; like [`read`].
pub(crate) fn write<'py, T>(obj: &Bound<'py, T>, what: &str) -> PyResult<PyRefMut<'py, T>>
where
    T: pyo3::PyClass<Frozen = pyo3::pyclass::boolean_struct::False>,
{
    obj.try_borrow_mut().map_err(|_| busy(what))
}

/// Runs core simulation code under the panic guard, mapping its errors.
pub(crate) fn guard_sim<T>(f: impl FnOnce() -> ry_sim::Result<T>) -> PyResult<T> {
    guard(|| f().map_err(CoreError::from))
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("RyError", py.get_type::<RyError>())?;
    m.add("FrameNotFoundError", py.get_type::<FrameNotFoundError>())?;
    m.add("ParseError", py.get_type::<ParseError>())?;
    m.add("SolverError", py.get_type::<SolverError>())?;
    Ok(())
}

/// Writes a warning the one way this module warns: a line `-- robotic_rs warning: ...` on
/// Python's `sys.stderr` (so a notebook shows it and a redirected stderr receives it), as
/// the reference prints its warnings. Not `warnings.warn`: a warning must not become an
/// exception where warnings are errors (`pytest -W error`), as the reference's do not.
pub(crate) fn warn(py: Python<'_>, message: &str) {
    let line = format!("-- robotic_rs warning: {message}\n");
    let written = py
        .import("sys")
        .and_then(|sys| sys.getattr("stderr"))
        .and_then(|err| {
            err.call_method1("write", (line.as_str(),))?;
            err.call_method0("flush")
        });
    if written.is_err() {
        // No usable sys.stderr (pythonw, closed): the process's stderr.
        eprint!("{line}");
    }
}
