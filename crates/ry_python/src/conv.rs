//! Conversions at the Python boundary: array-likes to vectors with shape checks, vectors
//! to numpy arrays, `.g` values to Python objects and back, rotations and poses, feature
//! arguments, spline and path arguments, camera images. Every conversion of the binding
//! lives here; the class files only call them.

use crate::errors::CoreError;
use nalgebra::{Matrix3, Rotation3, UnitQuaternion};
use numpy::{
    PyArray1, PyArray2, PyArray3, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use ry_graph::{Graph, Value};
use ry_kin::features::Scale;
use ry_kin::transform::{quat_normalized, Pose};
use ry_optim::ObjectiveType;
use ry_render::Images;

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
        // In angle brackets, as robotic gives a `.g` file token (`'<…/link1.ply>'`);
        // py_to_value reads that form back as a file.
        Value::File(f) => PyString::new(py, &format!("<{}>", f.resolved.to_string_lossy())).into_any(),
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

/// A frame's attributes as written ([`ry_kin::Config::frame_graph`]) as robotic's
/// `asDict` gives them: `contact` is the shape's integer flag (`1`, `-2`), not a float.
pub(crate) fn frame_dict<'py>(py: Python<'py>, g: &Graph) -> PyResult<Bound<'py, PyDict>> {
    let d = graph_to_dict(py, g)?;
    for n in &g.nodes {
        if let (true, Value::Number(x)) = (n.key == "contact", &n.value) {
            if x.fract() == 0.0 && x.abs() < 1e9 {
                d.set_item(&n.key, *x as i64)?;
            }
        }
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
        let s = s.to_str()?;
        if let Some(path) = s.strip_prefix('<').and_then(|r| r.strip_suffix('>')) {
            return Ok(Value::File(ry_graph::FileToken {
                written: path.to_string(),
                resolved: std::path::PathBuf::from(path),
            }));
        }
        return Ok(Value::String(s.to_string()));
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

// Feature arguments (`scale`, `target`) of `Config.eval` and `KOMO.addObjective`.

/// A `scale` or `target` argument. A bare Python float (or 0-d array) is ignored, as the
/// reference does (it converts it to an empty array), with a warning so that the slip does
/// not go unnoticed; lists and arrays act.
pub(crate) fn bare_scalar(py: Python<'_>, obj: &Bound<'_, PyAny>, what: &str) -> PyResult<bool> {
    let ndim0 = obj.getattr("ndim").ok().and_then(|d| d.extract::<usize>().ok()) == Some(0);
    if obj.is_instance_of::<pyo3::types::PyFloat>() || obj.is_instance_of::<pyo3::types::PyInt>() || ndim0 {
        crate::errors::warn(
            py,
            &format!(
                "{what} given as a bare number is ignored (as in robotic); pass a list, e.g. [{}]",
                obj.str()?
            ),
        );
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

pub(crate) fn nested_list(obj: &Bound<'_, PyAny>) -> bool {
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

// Float lists of KOMO arguments, and rows back to numpy.

pub(crate) fn floats(obj: Option<&Bound<'_, PyAny>>, what: &str) -> PyResult<Vec<f64>> {
    match obj {
        None => Ok(Vec::new()),
        Some(o) if o.is_none() => Ok(Vec::new()),
        Some(o) => vec_f64(o, what),
    }
}

/// The floats of a flat Python list or tuple of numbers, without numpy and without the
/// exceptions the general conversions raise and swallow on the way (the common
/// `addObjective` arguments: `[]`, `[1e1]`, `[0.1, 0.2, 0.3]`); `None` for anything else.
pub(crate) fn flat_floats(obj: &Bound<'_, PyAny>) -> Option<Vec<f64>> {
    use pyo3::types::{PyFloat, PyInt, PyTuple};
    let number = |x: &Bound<'_, PyAny>| -> Option<f64> {
        if x.is_instance_of::<PyFloat>() || x.is_instance_of::<PyInt>() {
            x.extract::<f64>().ok()
        } else {
            None
        }
    };
    if let Ok(l) = obj.cast::<PyList>() {
        return l.iter().map(|x| number(&x)).collect();
    }
    if let Ok(t) = obj.cast::<PyTuple>() {
        return t.iter().map(|x| number(&x)).collect();
    }
    None
}

/// A 1-D float64 numpy array's values (the usual `target`), else `None`.
pub(crate) fn array_floats(obj: &Bound<'_, PyAny>) -> Option<Vec<f64>> {
    obj.cast::<PyArray1<f64>>().ok().and_then(|a| a.to_vec().ok())
}

pub(crate) fn rows_2d<'py>(
    py: Python<'py>,
    rows: &[Vec<f64>],
    cols: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    arr2(py, rows.len(), cols, &flat)
}

pub(crate) fn ot_name(t: ObjectiveType) -> &'static str {
    t.name()
}

// Rotations and poses of `Frame` setters and getters.

pub(crate) fn quat4(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<UnitQuaternion<f64>> {
    let q = vec_n(obj, what, 4)?;
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    if n == 0.0 {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{what}: the zero quaternion is not a rotation"
        )));
    }
    Ok(quat_normalized(q[0], q[1], q[2], q[3]))
}

pub(crate) fn pose7(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Pose> {
    let v = vec_n(obj, what, 7)?;
    if v[3..].iter().all(|x| *x == 0.0) {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{what}: the zero quaternion is not a rotation"
        )));
    }
    Ok(ry_kin::transform::pose_from_7(&[
        v[0], v[1], v[2], v[3], v[4], v[5], v[6],
    ]))
}

pub(crate) fn rot3(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<UnitQuaternion<f64>> {
    let v = vec_n(obj, what, 9)?;
    let m = Matrix3::from_row_slice(&v);
    let det = m.determinant();
    if det.is_nan() || det <= 0.0 {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{what}: not a rotation matrix (determinant {det})"
        )));
    }
    // Rounding (float32 input) is projected away below; a scaled or sheared matrix (2·I)
    // is an error, not a quaternion of norm 1.25.
    let deviation = (m.transpose() * m - Matrix3::identity()).amax();
    if deviation.is_nan() || deviation > 1e-4 {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{what}: not a rotation matrix (RᵀR differs from the identity by {deviation:.3})"
        )));
    }
    // The direct conversion is exact for a rotation matrix; the iteration only projects a
    // slightly non-orthonormal input onto the nearest rotation.
    let guess =
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m)).to_rotation_matrix();
    let r = Rotation3::from_matrix_eps(&m, f64::EPSILON, 100, guess);
    Ok(UnitQuaternion::new_normalize(
        UnitQuaternion::from_rotation_matrix(&r).into_inner(),
    ))
}

pub(crate) fn rot_rows(q: &UnitQuaternion<f64>) -> Vec<f64> {
    let m = q.to_rotation_matrix();
    let m = m.matrix();
    (0..3).flat_map(|r| (0..3).map(move |c| m[(r, c)])).collect()
}

pub(crate) fn transform_rows(p: &Pose) -> Vec<f64> {
    let m = p.to_homogeneous();
    (0..4).flat_map(|r| (0..4).map(move |c| m[(r, c)])).collect()
}

// Spline points, paths and rows of the simulation classes.

/// A points argument of a spline: 2-D `K × n`, or 1-D (K points of dimension 1).
pub(crate) fn spline_points(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<(usize, usize, Vec<f64>)> {
    let np = obj.py().import("numpy")?;
    let arr = np.call_method1("asarray", (obj, "float64"))?;
    let ndim: usize = arr.getattr("ndim")?.extract()?;
    match ndim {
        1 => {
            let v = vec_f64(&arr, what)?;
            Ok((v.len(), 1, v))
        }
        2 => mat_f64(&arr, what),
        d => Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{what}: points must be a K × n array, given {d} dimensions"
        ))),
    }
}

/// An optional velocity argument (None or empty: not given).
pub(crate) fn opt_vec(obj: Option<&Bound<'_, PyAny>>, what: &str) -> PyResult<Option<Vec<f64>>> {
    match obj {
        Some(o) if !o.is_none() => Ok(Some(vec_finite(o, what)?).filter(|v| !v.is_empty())),
        _ => Ok(None),
    }
}

/// A path argument: `K × n` (a 1-D array is one waypoint), checked against n.
pub(crate) fn path_arg(obj: &Bound<'_, PyAny>, n: usize, what: &str) -> PyResult<Vec<f64>> {
    let (rows, cols, data) = mat_f64(obj, what)?;
    if cols != n || rows == 0 {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{what}: path must be K × {n}, given shape ({rows}, {cols})"
        )));
    }
    Ok(data)
}

pub(crate) fn rows<const K: usize>(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<[f64; K]>> {
    let v = vec_finite(obj, what)?;
    if v.len() % K != 0 {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{what}: expected rows of {K} values, given {} values",
            v.len()
        )));
    }
    Ok(v.chunks(K).map(|c| std::array::from_fn(|k| c[k])).collect())
}

pub(crate) fn vel_array<'py>(py: Python<'py>, v: &[[f64; 6]]) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let flat: Vec<f64> = v.iter().flatten().copied().collect();
    PyArray1::from_vec(py, flat).reshape([v.len(), 2, 3])
}

// Camera images to numpy arrays.

pub(crate) fn rgb_array<'py>(py: Python<'py>, img: &Images) -> PyResult<Bound<'py, PyArray3<u8>>> {
    PyArray1::from_slice(py, &img.rgb).reshape([img.height, img.width, 3])
}

pub(crate) fn depth_array<'py>(py: Python<'py>, img: &Images) -> PyResult<Bound<'py, PyArray2<f32>>> {
    PyArray1::from_slice(py, &img.depth).reshape([img.height, img.width])
}

pub(crate) fn seg_array<'py>(py: Python<'py>, img: &Images) -> PyResult<Bound<'py, PyArray2<u32>>> {
    PyArray1::from_slice(py, &img.segmentation).reshape([img.height, img.width])
}

pub(crate) fn seg_image<'py>(py: Python<'py>, img: &Images) -> PyResult<Bound<'py, PyArray3<u8>>> {
    let rgb: Vec<u8> = img
        .segmentation
        .iter()
        .flat_map(|&id| ry_render::segmentation_color(id))
        .collect();
    PyArray1::from_vec(py, rgb).reshape([img.height, img.width, 3])
}

/// A mesh from `vertices` (V × 3) and optional `triangles` (T × 3 vertex indices), for
/// `what` (e.g. `setMesh`). Indices past the vertices are the core's to refuse; here only
/// what does not convert to vertex indices.
pub(crate) fn mesh_arrays(
    vertices: &Bound<'_, PyAny>,
    triangles: Option<&Bound<'_, PyAny>>,
    what: &str,
) -> PyResult<ry_kin::MeshData> {
    let v = vec_f64(vertices, &format!("{what}: vertices"))?;
    if v.len() % 3 != 0 {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{what}: vertices must be V × 3, given {} numbers",
            v.len()
        )));
    }
    let nv = v.len() / 3;
    let t = triangles
        .map(|t| vec_f64(t, &format!("{what}: triangles")))
        .transpose()?
        .unwrap_or_default();
    if t.len() % 3 != 0
        || t.iter()
            .any(|&i| !(0.0..=f64::from(u32::MAX)).contains(&i) || i.fract() != 0.0)
    {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{what}: triangles must be T × 3 indices below {nv}"
        )));
    }
    Ok(ry_kin::MeshData {
        vertices: v
            .chunks_exact(3)
            .map(|p| nalgebra::Point3::new(p[0], p[1], p[2]))
            .collect(),
        triangles: t
            .chunks_exact(3)
            .map(|p| [p[0] as u32, p[1] as u32, p[2] as u32])
            .collect(),
        colors: None,
    })
}

/// A 3-D array of numbers as its dimensions and float32 values in C order.
pub(crate) fn grid3(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<([usize; 3], Vec<f32>)> {
    let np = obj.py().import("numpy")?;
    let arr = np
        .call_method1("ascontiguousarray", (obj, "float32"))
        .map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err(format!(
                "{what}: expected a 3-D array of numbers, given {}",
                type_name(obj)
            ))
        })?;
    let shape: Vec<usize> = arr.getattr("shape")?.extract()?;
    let [d0, d1, d2] = shape[..] else {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{what}: expected a 3-D array, given shape {shape:?}"
        )));
    };
    let flat = arr.call_method0("ravel")?;
    let a: numpy::PyReadonlyArray1<'_, f32> = flat.extract()?;
    Ok(([d0, d1, d2], a.as_array().to_vec()))
}

/// Optional color bytes (0–255, any numeric array; empty when not given).
pub(crate) fn color_bytes(obj: Option<&Bound<'_, PyAny>>, what: &str) -> PyResult<Vec<f64>> {
    match obj {
        Some(o) if !o.is_none() => vec_f64(o, what),
        _ => Ok(Vec::new()),
    }
}

/// Colors as a uint8 numpy array: `rows × 3` per vertex, or 1-D for one color.
pub(crate) fn u8_array<'py>(
    py: Python<'py>,
    rows: Option<usize>,
    bytes: Vec<u8>,
) -> PyResult<Bound<'py, PyAny>> {
    let a = PyArray1::from_vec(py, bytes);
    Ok(match rows {
        Some(r) => a.reshape([r, 3])?.into_any(),
        None => a.into_any(),
    })
}
