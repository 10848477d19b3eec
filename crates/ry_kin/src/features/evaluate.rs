//! [`eval`] and [`apply_target_scale`]: a feature's value and Jacobian with `target` and
//! `scale` applied, as `Config.eval` returns them ([`Evaluation`], [`Scale`]).

use super::Feature;
use crate::config::Config;
use crate::{KinError, Result};
use nalgebra::DMatrix;

/// A feature's value and Jacobian after `target` and `scale`, as `Config.eval` returns them.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The value y.
    pub y: Vec<f64>,
    /// ∂y/∂q, `y.len() × n`.
    pub j: DMatrix<f64>,
}

/// A scale as `Config.eval` and KOMO take it: none, one number, a vector, or a matrix.
#[derive(Debug, Clone, PartialEq)]
pub enum Scale {
    /// No scaling.
    None,
    /// Every entry times the number.
    Scalar(f64),
    /// Entry-wise.
    Vector(Vec<f64>),
    /// `y ← S y` with S `rows × d` (row-major data).
    Matrix {
        /// Rows of S (the output dimension).
        rows: usize,
        /// Row-major entries.
        data: Vec<f64>,
    },
}

/// Applies target (first) and scale (second) to a value and Jacobian.
///
/// # Errors
/// A target or scale whose length does not match the feature's dimension.
pub fn apply_target_scale(
    feature: &dyn Feature,
    mut y: Vec<f64>,
    mut j: DMatrix<f64>,
    target: &[f64],
    scale: &Scale,
) -> Result<Evaluation> {
    let d = y.len();
    if !target.is_empty() {
        if target.len() != 1 && target.len() != d {
            return Err(KinError::Shape {
                what: "target".into(),
                expected: format!("1 or {d} values"),
                given: target.len(),
            });
        }
        if feature.flips_to_target() && target.len() == d {
            let dot: f64 = y.iter().zip(target).map(|(a, b)| a * b).sum();
            if dot < 0.0 {
                y.iter_mut().for_each(|v| *v = -*v);
                j.neg_mut();
            }
        }
        for (k, v) in y.iter_mut().enumerate() {
            *v -= if target.len() == 1 { target[0] } else { target[k] };
        }
    }
    match scale {
        Scale::None => {}
        Scale::Scalar(s) => {
            y.iter_mut().for_each(|v| *v *= s);
            j *= *s;
        }
        Scale::Vector(s) => {
            if s.len() == 1 {
                y.iter_mut().for_each(|v| *v *= s[0]);
                j *= s[0];
            } else if s.len() == d {
                for (k, v) in y.iter_mut().enumerate() {
                    *v *= s[k];
                    let mut r = j.row_mut(k);
                    r *= s[k];
                }
            } else {
                return Err(KinError::Shape {
                    what: "scale".into(),
                    expected: format!("1 or {d} values (or an m × {d} matrix)"),
                    given: s.len(),
                });
            }
        }
        Scale::Matrix { rows, data } => {
            if *rows == 0 || data.len() != rows * d {
                return Err(KinError::Shape {
                    what: "scale matrix".into(),
                    expected: format!("m × {d}"),
                    given: data.len(),
                });
            }
            let s = DMatrix::from_row_slice(*rows, d, data);
            let yv = nalgebra::DVector::from_vec(y);
            y = (&s * yv).as_slice().to_vec();
            j = s * j;
        }
    }
    Ok(Evaluation { y, j })
}

/// Evaluates a feature on the configuration (order 0), refreshing kinematics and, for
/// collision features, the proxies.
///
/// # Errors
/// As [`make_feature`](super::make_feature), [`apply_target_scale`], and order ≥ 1 on a single configuration.
pub fn eval(c: &mut Config, feature: &dyn Feature, target: &[f64], scale: &Scale) -> Result<Evaluation> {
    if feature.needs_collisions() {
        c.ensure_kinematics();
        c.ensure_proxies()?;
    } else {
        // Only the chains of the feature's frames (joint-space features read no poses).
        c.ensure_frames(feature.frames());
    }
    if feature.needs_geometry() {
        for &f in feature.frames() {
            c.collider(f)?;
        }
    }
    let d = feature.dim(c);
    let mut y = vec![0.0; d];
    let mut j = DMatrix::zeros(d, c.joint_dim());
    feature.eval(c, &mut y, &mut j)?;
    apply_target_scale(feature, y, j, target, scale)
}
