//! Helpers every feature family uses: frame names, position/angular/quaternion
//! Jacobians, and writing a block of y and J.

use crate::config::{Config, FrameId};
use nalgebra::{DMatrix, Quaternion, Vector3};

pub(super) fn names(c: &Config, frames: &[FrameId]) -> String {
    frames
        .iter()
        .map(|f| c.frames().get(f.0).map_or("?", |fr| fr.name.as_str()))
        .collect::<Vec<_>>()
        .join(",")
}

/// Position Jacobian of the origin of `f` plus angular Jacobian.
pub(super) fn jac_pw(c: &Config, f: FrameId, point: &Vector3<f64>) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = c.joint_dim();
    let mut jp = DMatrix::zeros(3, n);
    let mut jw = DMatrix::zeros(3, n);
    c.jacobian_into(f, point, Some(&mut jp), Some(&mut jw));
    (jp, jw)
}

pub(super) fn jac_p(c: &Config, f: FrameId, point: &Vector3<f64>) -> DMatrix<f64> {
    let mut jp = DMatrix::zeros(3, c.joint_dim());
    c.jacobian_into(f, point, Some(&mut jp), None);
    jp
}

pub(super) fn jac_w(c: &Config, f: FrameId) -> DMatrix<f64> {
    let mut jw = DMatrix::zeros(3, c.joint_dim());
    c.jacobian_into(f, &Vector3::zeros(), None, Some(&mut jw));
    jw
}

/// Column-wise cross product `J × v` (each column `J[:,i] × v`).
pub(super) fn cross_cols(jw: &DMatrix<f64>, v: &Vector3<f64>) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(3, jw.ncols());
    for i in 0..jw.ncols() {
        let w = Vector3::new(jw[(0, i)], jw[(1, i)], jw[(2, i)]);
        let r = w.cross(v);
        out[(0, i)] = r.x;
        out[(1, i)] = r.y;
        out[(2, i)] = r.z;
    }
    out
}

/// `R · J` for a 3 × 3 rotation and a dynamic 3 × n Jacobian, as a dynamic matrix.
pub(super) fn rot_times(r: &nalgebra::Matrix3<f64>, j: &DMatrix<f64>) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(3, j.ncols());
    for c in 0..j.ncols() {
        let v = r * Vector3::new(j[(0, c)], j[(1, c)], j[(2, c)]);
        out[(0, c)] = v.x;
        out[(1, c)] = v.y;
        out[(2, c)] = v.z;
    }
    out
}

pub(super) fn put(y: &mut [f64], j: &mut DMatrix<f64>, row: usize, v: &[f64], jv: &DMatrix<f64>) {
    for (k, x) in v.iter().enumerate() {
        if let Some(s) = y.get_mut(row + k) {
            *s = *x;
        }
    }
    let rows = jv.nrows().min(j.nrows().saturating_sub(row));
    let cols = jv.ncols().min(j.ncols());
    j.view_mut((row, 0), (rows, cols))
        .copy_from(&jv.view((0, 0), (rows, cols)));
}

pub(super) fn quat_of(c: &Config, f: FrameId) -> Quaternion<f64> {
    c.world_cached(f).rotation.into_inner()
}

/// Jacobian of a world quaternion: column i = ½ (0, J_w[:,i]) ⊗ q.
pub(super) fn jac_quat(jw: &DMatrix<f64>, q: &Quaternion<f64>) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(4, jw.ncols());
    for i in 0..jw.ncols() {
        let w = Quaternion::new(0.0, jw[(0, i)], jw[(1, i)], jw[(2, i)]);
        let d = w * q * 0.5;
        out[(0, i)] = d.w;
        out[(1, i)] = d.i;
        out[(2, i)] = d.j;
        out[(3, i)] = d.k;
    }
    out
}

pub(super) fn q4(q: &Quaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k]
}
