//! Conversions at the Python boundary: array-likes to vectors with shape checks, vectors
//! to numpy arrays, `.g` values to Python objects and back.

use crate::errors::CoreError;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use ry_graph::{Graph, Value};

/// A float64 numpy vector handed to Python.
pub(crate) type Vec1<'py> = Bound<'py, PyArray1<f64>>;
/// A float64 numpy matrix handed to Python.
pub(crate) type Vec2<'py> = Bound<'py, PyArray2<f64>>;

/// Any array-like (numpy array, list, tuple, scalar) as a flat f64 vector.
pub(crate) fn vec_f64(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<f64>> {
    // The common case, a contiguous float64 vector: copied at once. `to_vec` skips the
    // borrow tracker that `PyReadonlyArray` registers with (a third of the cost of a
    // `setJointState` call); the copy happens under the GIL, so it is safe.
    if let Ok(a) = obj.cast::<PyArray1<f64>>() {
        if let Ok(v) = a.to_vec() {
            return Ok(v);
        }
    }
    if let Ok(a) = obj.extract::<PyReadonlyArray1<'_, f64>>() {
        return Ok(a.as_array().to_vec());
    }
    if let Ok(a) = obj.extract::<PyReadonlyArray2<'_, f64>>() {
        return Ok(a.as_array().iter().copied().collect());
    }
    if let Ok(v) = obj.extract::<Vec<f64>>() {
        return Ok(v);
    }
    if let Ok(x) = obj.extract::<f64>() {
        return Ok(vec![x]);
    }
    // Anything numpy can turn into floats (nested lists, integer arrays, ...).
    let np = obj.py().import("numpy")?;
    let arr = np.call_method1("asarray", (obj, "float64")).map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(format!(
            "{what}: expected an array of numbers, given {}",
            type_name(obj)
        ))
    })?;
    let flat = arr.call_method0("ravel")?;
    let a: PyReadonlyArray1<'_, f64> = flat.extract()?;
    Ok(a.as_array().to_vec())
}

/// Like [`vec_f64`] but checks the length and finiteness (ValueError with expected vs given).
pub(crate) fn vec_n(obj: &Bound<'_, PyAny>, what: &str, n: usize) -> PyResult<Vec<f64>> {
    let v = vec_f64(obj, what)?;
    ry_kin::check_vector(what, &v, n).map_err(|e| PyErr::from(CoreError::from(e)))?;
    Ok(v)
}

/// A finite vector of any length.
pub(crate) fn vec_finite(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<f64>> {
    let v = vec_f64(obj, what)?;
    ry_kin::check_vector(what, &v, v.len()).map_err(|e| PyErr::from(CoreError::from(e)))?;
    Ok(v)
}

/// A 2-D array as (rows, cols, row-major data); a 1-D input is one row.
pub(crate) fn mat_f64(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<(usize, usize, Vec<f64>)> {
    if let Ok(a) = obj.extract::<PyReadonlyArray2<'_, f64>>() {
        let s = a.shape();
        return Ok((s[0], s[1], a.as_array().iter().copied().collect()));
    }
    let np = obj.py().import("numpy")?;
    let arr = np.call_method1("asarray", (obj, "float64"))?;
    let ndim: usize = arr.getattr("ndim")?.extract()?;
    match ndim {
        0 | 1 => {
            let v = vec_f64(&arr, what)?;
            Ok((1, v.len(), v))
        }
        2 => {
            let a: PyReadonlyArray2<'_, f64> = arr.extract()?;
            let s = a.shape();
            Ok((s[0], s[1], a.as_array().iter().copied().collect()))
        }
        d => Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{what}: expected a 1-D or 2-D array, given {d} dimensions"
        ))),
    }
}

pub(crate) fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into())
}

pub(crate) fn arr1<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// A row-major `rows × cols` numpy array.
pub(crate) fn arr2<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    data: &[f64],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    if data.len() != rows * cols {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "array of {} values is not {rows} × {cols}",
            data.len()
        )));
    }
    arr2_with(py, rows, cols, |out| out.copy_from_slice(data))
}

/// A new C-contiguous `rows × cols` numpy array whose row-major data `fill` writes (every
/// entry: the array starts uninitialized). One numpy allocation, no owner object.
#[allow(unsafe_code, reason = "filling a freshly created numpy array; see SAFETY")]
pub(crate) fn arr2_with<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    fill: impl FnOnce(&mut [f64]),
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    // SAFETY: the array was just created, so nothing else references its buffer; it is
    // C-contiguous and aligned (numpy's allocator), hence `as_slice_mut` succeeds and
    // `fill` initializes every element before the array is handed to Python.
    unsafe {
        let a = PyArray2::<f64>::new(py, [rows, cols], false);
        let s = a
            .as_slice_mut()
            .map_err(|e| pyo3::exceptions::PyValueError::new_err(format!("new array: {e}")))?;
        fill(s);
        Ok(a)
    }
}

/// A `.g` value as a Python object.
pub(crate) fn value_to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(x) => PyFloat::new(py, *x).into_any(),
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::File(f) => PyString::new(py, &f.resolved.to_string_lossy()).into_any(),
        Value::Numbers(xs) => PyList::new(py, xs)?.into_any(),
        Value::Strings(xs) | Value::Refs(xs) => PyList::new(py, xs)?.into_any(),
        Value::Arrays(a) => PyList::new(py, a)?.into_any(),
        Value::Graph(g) => graph_to_dict(py, g)?.into_any(),
    })
}

pub(crate) fn graph_to_dict<'py>(py: Python<'py>, g: &Graph) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for n in &g.nodes {
        d.set_item(&n.key, value_to_py(py, &n.value)?)?;
    }
    Ok(d)
}

/// A Python object as a `.g` value.
pub(crate) fn py_to_value(obj: &Bound<'_, PyAny>) -> PyResult<Value> {
    if obj.is_instance_of::<PyBool>() {
        return Ok(Value::Bool(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() || obj.is_instance_of::<PyFloat>() {
        return Ok(Value::Number(obj.extract()?));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Value::String(s.to_str()?.to_string()));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        return Ok(Value::Graph(dict_to_graph(d)?));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() || obj.hasattr("__array__")? {
        if let Ok(v) = obj.extract::<Vec<String>>() {
            return Ok(Value::Strings(v));
        }
        if let Ok(v) = vec_f64(obj, "attribute") {
            return Ok(Value::Numbers(v));
        }
    }
    if let Ok(x) = obj.extract::<f64>() {
        return Ok(Value::Number(x));
    }
    Err(pyo3::exceptions::PyTypeError::new_err(format!(
        "cannot store a {} as a frame attribute",
        type_name(obj)
    )))
}

pub(crate) fn dict_to_graph(d: &Bound<'_, PyDict>) -> PyResult<Graph> {
    let mut g = Graph::default();
    for (k, v) in d.iter() {
        let key: String = k.str()?.to_str()?.to_string();
        g.push(key, py_to_value(&v)?);
    }
    Ok(g)
}
