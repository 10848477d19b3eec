//! `Quaternion`: RAI's quaternion value type (the core is `ry_kin::Quat`). Setters change
//! the object and return it, so calls chain as in robotic: `Quaternion().set(q).normalize()`.

use crate::conv::{arr1, arr2, mat_f64, vec_f64};
use crate::errors::{guard, CoreError};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use ry_kin::Quat;
use ry_optim::format_g;

/// A quaternion `[w, x, y, z]` (RAI's `Quaternion`; not necessarily normalized).
#[pyclass(module = "robotic_rs._native", name = "Quaternion", skip_from_py_object)]
#[derive(Clone, Copy, Debug, Default)]
pub struct PyQuaternion {
    pub(crate) q: Quat,
}

fn three(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<[f64; 3]> {
    let v = vec_f64(obj, what)?;
    <[f64; 3]>::try_from(v.as_slice()).map_err(|_| {
        pyo3::exceptions::PyValueError::new_err(format!("{what}: expected 3 numbers, given {}", v.len()))
    })
}

fn finite(q: Option<Quat>, what: &str) -> PyResult<Quat> {
    q.filter(|q| q.is_finite()).ok_or_else(|| {
        pyo3::exceptions::PyValueError::new_err(format!("{what}: the result is not a finite rotation"))
    })
}

#[pymethods]
impl PyQuaternion {
    /// All zeros until set (RAI's is uninitialized).
    #[new]
    fn new() -> Self {
        PyQuaternion::default()
    }

    /// The identity `[1, 0, 0, 0]`.
    fn setZero(mut slf: PyRefMut<'_, Self>) -> PyRefMut<'_, Self> {
        slf.q = Quat::identity();
        slf
    }

    /// Sets `[w, x, y, z]` as given (no normalization).
    fn set<'py>(mut slf: PyRefMut<'py, Self>, q: &Bound<'_, PyAny>) -> PyResult<PyRefMut<'py, Self>> {
        let v = vec_f64(q, "Quaternion.set")?;
        let a = <[f64; 4]>::try_from(v.as_slice()).map_err(|_| {
            pyo3::exceptions::PyValueError::new_err(format!(
                "Quaternion.set: expected 4 numbers [w, x, y, z], given {}",
                v.len()
            ))
        })?;
        slf.q = Quat::from_array(a);
        Ok(slf)
    }

    /// A rotation drawn uniformly (a normalized Gaussian 4-vector from the generator
    /// `rnd_seed` seeds).
    fn setRandom(mut slf: PyRefMut<'_, Self>) -> PyResult<PyRefMut<'_, Self>> {
        let q = guard(|| {
            let g = ry_komo::rng::gaussian(4);
            let a: [f64; 4] = g
                .try_into()
                .map_err(|_| CoreError::Runtime("random draw".into()))?;
            Quat::from_array(a)
                .normalized()
                .ok_or_else(|| CoreError::Runtime("random draw of length zero".into()))
        })?;
        slf.q = q;
        Ok(slf)
    }

    /// The exponential map: rotation by `|w|` radians about `w`.
    fn setExp<'py>(
        mut slf: PyRefMut<'py, Self>,
        vector_w: &Bound<'_, PyAny>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let w = three(vector_w, "Quaternion.setExp")?;
        slf.q = guard(|| Ok(Quat::exp(w)))?;
        Ok(slf)
    }

    /// Rotation by `radians` about `axis` (any length).
    fn setRad<'py>(
        mut slf: PyRefMut<'py, Self>,
        radians: f64,
        axis: &Bound<'_, PyAny>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let a = three(axis, "Quaternion.setRad: axis")?;
        slf.q = guard(|| Ok(Quat::from_axis_angle(radians, a)))?;
        Ok(slf)
    }

    /// From a 3 × 3 rotation matrix (9 numbers, row-major); normalized.
    fn setMatrix<'py>(mut slf: PyRefMut<'py, Self>, R: &Bound<'_, PyAny>) -> PyResult<PyRefMut<'py, Self>> {
        let (_, _, m) = mat_f64(R, "Quaternion.setMatrix")?;
        if m.len() != 9 {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "Quaternion.setMatrix: expected a 3 × 3 matrix, given {} numbers",
                m.len()
            )));
        }
        let rows = [[m[0], m[1], m[2]], [m[3], m[4], m[5]], [m[6], m[7], m[8]]];
        slf.q = finite(guard(|| Ok(Quat::from_matrix(rows)))?, "Quaternion.setMatrix")?;
        Ok(slf)
    }

    /// Euler angles `[α, β, γ]` (z-x-z): `Z(α)·X(β)·Z(γ)`.
    fn setEuler<'py>(
        mut slf: PyRefMut<'py, Self>,
        euler_zxz: &Bound<'_, PyAny>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let e = three(euler_zxz, "Quaternion.setEuler")?;
        slf.q = guard(|| Ok(Quat::from_euler_zxz(e)))?;
        Ok(slf)
    }

    /// `X(roll)·Y(pitch)·Z(yaw)`, or `Z·Y·X` with `reverse`.
    #[pyo3(signature = (roll_pitch_yaw, reverse = false))]
    fn setRollPitchYaw<'py>(
        mut slf: PyRefMut<'py, Self>,
        roll_pitch_yaw: &Bound<'_, PyAny>,
        reverse: bool,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let r = three(roll_pitch_yaw, "Quaternion.setRollPitchYaw")?;
        slf.q = guard(|| Ok(Quat::from_roll_pitch_yaw(r, reverse)))?;
        Ok(slf)
    }

    /// The shortest rotation turning direction `from` into direction `to`.
    #[pyo3(signature = (r#from, /, to))]
    fn setDiff<'py>(
        mut slf: PyRefMut<'py, Self>,
        r#from: &Bound<'_, PyAny>,
        to: &Bound<'_, PyAny>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let a = three(r#from, "Quaternion.setDiff: from")?;
        let b = three(to, "Quaternion.setDiff: to")?;
        slf.q = finite(
            guard(|| Ok(Quat::between(a, b)))?,
            "Quaternion.setDiff (zero direction?)",
        )?;
        Ok(slf)
    }

    /// Linear interpolation of the 4-vectors (sign aligned), normalized.
    #[pyo3(signature = (t, r#from, /, to))]
    fn setInterpolateEmbedded<'py>(
        mut slf: PyRefMut<'py, Self>,
        t: f64,
        r#from: PyRef<'_, PyQuaternion>,
        to: PyRef<'_, PyQuaternion>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let (a, b) = (r#from.q, to.q);
        slf.q = finite(
            guard(|| Ok(Quat::interpolate_embedded(t, a, b)))?,
            "Quaternion.setInterpolateEmbedded",
        )?;
        Ok(slf)
    }

    /// Geodesic interpolation `from · exp(t · log(from⁻¹ · to))`.
    #[pyo3(signature = (t, r#from, /, to))]
    fn setInterpolateProper<'py>(
        mut slf: PyRefMut<'py, Self>,
        t: f64,
        r#from: PyRef<'_, PyQuaternion>,
        to: PyRef<'_, PyQuaternion>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let (a, b) = (r#from.q, to.q);
        slf.q = guard(|| Ok(Quat::interpolate_geodesic(t, a, b)))?;
        Ok(slf)
    }

    /// `[w, x, y, z]` as a numpy array.
    fn asArr<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, &self.q.to_array())
    }

    /// The rotation vector (length ≤ π).
    fn getLog<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = self.q;
        Ok(arr1(py, &guard(|| Ok(q.log()))?))
    }

    /// The 3 × 3 rotation matrix.
    fn getMatrix<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let m = self.q.to_matrix();
        arr2(py, 3, 3, m.as_flattened())
    }

    /// The rotation angle in [0, 2π].
    fn getRad(&self) -> f64 {
        self.q.angle()
    }

    /// `[roll, pitch, yaw]`.
    fn getRollPitchYaw<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, &self.q.roll_pitch_yaw())
    }

    /// The 3 × 4 Jacobian of the angular velocity with respect to `[w, x, y, z]`.
    fn getJacobian<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let j = self.q.angular_velocity_jacobian();
        arr2(py, 3, 4, j.as_flattened())
    }

    /// Inverts the rotation (conjugate).
    fn invert(mut slf: PyRefMut<'_, Self>) -> PyRefMut<'_, Self> {
        slf.q = slf.q.conjugate();
        slf
    }

    /// Negates all four entries (the same rotation).
    fn flipSign(mut slf: PyRefMut<'_, Self>) -> PyRefMut<'_, Self> {
        slf.q = slf.q.flip_sign();
        slf
    }

    /// Scales to unit length (ValueError for the zero quaternion).
    fn normalize(mut slf: PyRefMut<'_, Self>) -> PyResult<PyRefMut<'_, Self>> {
        slf.q = finite(slf.q.normalized(), "Quaternion.normalize (zero quaternion?)")?;
        Ok(slf)
    }

    /// `self = self * q`.
    fn append<'py>(mut slf: PyRefMut<'py, Self>, q: PyRef<'_, PyQuaternion>) -> PyRefMut<'py, Self> {
        slf.q = slf.q * q.q;
        slf
    }

    /// Makes this `f` times the rotation (same axis).
    fn multiply(&mut self, f: f64) {
        self.q = self.q.scaled_rotation(f);
    }

    /// `w² + x² + y² + z²`.
    fn sqrNorm(&self) -> f64 {
        self.q.sqr_norm()
    }

    /// Rotates the rows of an n × 3 float64 numpy array in place (robotic's binding works
    /// on a copy and leaves the array unchanged; behaviour.md §A).
    fn applyOnPointArray(&self, pts: &Bound<'_, PyAny>) -> PyResult<()> {
        let arr = pts.cast::<PyArray2<f64>>().map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err(format!(
                "Quaternion.applyOnPointArray: expected an n × 3 float64 numpy array, given {}",
                crate::conv::type_name(pts)
            ))
        })?;
        if arr.shape()[1] != 3 {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "Quaternion.applyOnPointArray: expected n × 3 points, given {:?}",
                arr.shape()
            )));
        }
        let mut view = arr.try_readwrite().map_err(|e| {
            pyo3::exceptions::PyValueError::new_err(format!(
                "Quaternion.applyOnPointArray: the array cannot be written in place ({e})"
            ))
        })?;
        let q = self.q;
        for mut row in view.as_array_mut().rows_mut() {
            let p = q.rotate([row[0], row[1], row[2]]);
            row[0] = p[0];
            row[1] = p[1];
            row[2] = p[2];
        }
        Ok(())
    }

    /// The scalar part.
    #[getter]
    fn get_w(&self) -> f64 {
        self.q.w
    }
    #[setter]
    fn set_w(&mut self, v: f64) {
        self.q.w = v;
    }
    /// The `i` component.
    #[getter]
    fn get_x(&self) -> f64 {
        self.q.x
    }
    #[setter]
    fn set_x(&mut self, v: f64) {
        self.q.x = v;
    }
    /// The `j` component.
    #[getter]
    fn get_y(&self) -> f64 {
        self.q.y
    }
    #[setter]
    fn set_y(&mut self, v: f64) {
        self.q.y = v;
    }
    /// The `k` component.
    #[getter]
    fn get_z(&self) -> f64 {
        self.q.z
    }
    #[setter]
    fn set_z(&mut self, v: f64) {
        self.q.z = v;
    }

    /// Concatenation (quaternion product): rotate by `other`, then by `self`.
    fn __mul__(&self, other: PyRef<'_, PyQuaternion>) -> PyQuaternion {
        PyQuaternion { q: self.q * other.q }
    }

    /// The inverse rotation.
    fn __neg__(&self) -> PyQuaternion {
        PyQuaternion { q: -self.q }
    }

    /// `[w, x, y, z]` with 6 significant digits, as robotic prints it.
    fn __str__(&self) -> String {
        let [w, x, y, z] = self.q.to_array();
        format!(
            "[{}, {}, {}, {}]",
            format_g(w),
            format_g(x),
            format_g(y),
            format_g(z)
        )
    }
}
