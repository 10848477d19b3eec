//! The inspection calls `NLP` and `NLP_Factory` share (robotic's `NLP` base class):
//! `report`, `getUniformSample`, `eval_scalar`, `getFHessian`, `checkHessian`, and the
//! solver's `reportLagrangeGradients`. The numerics are `ry_optim::analysis`; here they
//! meet Python values.

use crate::conv::{arr1, arr2, ot_name, Vec1, Vec2};
use crate::errors::CoreError;
use crate::nlp::{with_nlp, NlpSource};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use ry_optim::{format_g, ObjectiveType, SparseJacobian};

/// robotic's text: `NLP of type '<T>' dimension:<n> #objectives: <m>` and, from verbose
/// 2 on, a blank line, the entry types and the bounds (lower, then upper after `,\n `).
/// `<T>` is the Python problem's class name, `KOMO` for a KOMO's NLP.
pub(crate) fn report(py: Python<'_>, src: &NlpSource, verbose: i32) -> PyResult<String> {
    let kind = match src {
        NlpSource::Komo(_) => "KOMO".to_string(),
        NlpSource::Python(obj) => obj.bind(py).get_type().name()?.to_string(),
    };
    with_nlp(py, src, |n| {
        let types = n.feature_types();
        let mut s = format!(
            "NLP of type '{kind}' dimension:{} #objectives: {}\n",
            n.dimension(),
            types.len()
        );
        if verbose > 1 {
            let (lo, hi) = n.bounds();
            let names: Vec<&str> = types.iter().map(|t| ot_name(*t)).collect();
            let g = |v: &[f64]| v.iter().map(|x| format_g(*x)).collect::<Vec<_>>().join(", ");
            s.push_str(&format!(
                "\n  featureTypes: [{}]\n  bounds: [{},\n {}]\n",
                names.join(", "),
                g(&lo),
                g(&hi)
            ));
        }
        Ok(s)
    })
}

/// A point uniform within the bounds; an unbounded coordinate (lower > upper, or an
/// infinite side) is drawn from [-1, 1].
pub(crate) fn uniform_sample<'py>(py: Python<'py>, src: &NlpSource) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let (n, lo, hi) = with_nlp(py, src, |nlp| {
        let (lo, hi) = nlp.bounds();
        Ok((nlp.dimension(), lo, hi))
    })?;
    let u = ry_komo::rng::uniform(n);
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let (l, h) = (
                lo.get(i).copied().unwrap_or(0.0),
                hi.get(i).copied().unwrap_or(-1.0),
            );
            if l <= h && l.is_finite() && h.is_finite() {
                l + u[i] * (h - l)
            } else {
                -1.0 + 2.0 * u[i]
            }
        })
        .collect();
    Ok(arr1(py, &x))
}

/// `(cost, gradient, Hessian)` of a problem with only f and sos entries.
pub(crate) fn eval_scalar<'py>(
    py: Python<'py>,
    src: &NlpSource,
    x: Vec<f64>,
) -> PyResult<(f64, Vec1<'py>, Vec2<'py>)> {
    let (f, g, h) = with_nlp(py, src, |n| {
        ry_optim::analysis::eval_scalar(n, &x).map_err(|e| CoreError::from(e).into())
    })?;
    let d = g.len();
    Ok((f, arr1(py, &g), arr2(py, d, d, &h)?))
}

/// The Hessian of the f entries' sum at x (n × n), or an empty array when the problem
/// has no f entries or gives no Hessian (zero).
pub(crate) fn f_hessian<'py>(py: Python<'py>, src: &NlpSource, x: Vec<f64>) -> PyResult<Bound<'py, PyAny>> {
    let h = with_nlp(py, src, |n| {
        if !n.feature_types().contains(&ObjectiveType::F) {
            return Ok(None);
        }
        let d = n.dimension();
        if x.len() != d {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "getFHessian: x must have {d} entries, given {}",
                x.len()
            )));
        }
        let mut phi = Vec::new();
        let mut jac = SparseJacobian::new(n.feature_types().len(), d);
        n.evaluate(&x, &mut phi, &mut jac).map_err(CoreError::from)?;
        match n.f_hessian(&x) {
            Some(m) => {
                let m = ry_optim::SparseMatrix {
                    rows: d,
                    cols: d,
                    ..m
                };
                Ok(Some((d, m.to_dense().map_err(CoreError::from)?)))
            }
            None => Ok(None),
        }
    })?;
    match h {
        Some((d, values)) => Ok(arr2(py, d, d, &values)?.into_any()),
        None => Ok(arr1(py, &[]).into_any()),
    }
}

/// Whether the f-Hessian agrees with finite differences of the f-gradient; a problem
/// without f entries passes (with a warning, as robotic's).
pub(crate) fn check_hessian(py: Python<'_>, src: &NlpSource, x: Vec<f64>, tolerance: f64) -> PyResult<bool> {
    let r = with_nlp(py, src, |n| {
        ry_optim::analysis::check_hessian(n, &x, tolerance).map_err(|e| CoreError::from(e).into())
    })?;
    if !r.has_f {
        let warnings = py.import("warnings")?;
        warnings.call_method1(
            "warn",
            ("checkHessian: the problem has no f entries: nothing to check",),
        )?;
    }
    Ok(r.passed)
}

/// `reportLagrangeGradients`: per objective (entries grouped by name; without names
/// `phi<i>_<type>` per entry) its error, the size of its Lagrangian gradient term at x
/// and its type, largest gradient first.
pub(crate) fn lagrange_gradients<'py>(
    py: Python<'py>,
    src: &NlpSource,
    x: &[f64],
    dual: &[f64],
    names: Vec<String>,
) -> PyResult<Bound<'py, PyDict>> {
    let terms = with_nlp(py, src, |n| {
        let types = n.feature_types();
        if x.len() != n.dimension() {
            return Err(crate::errors::RyError::new_err(
                "reportLagrangeGradients: no solution yet (call solve first)",
            ));
        }
        let mut phi = Vec::new();
        let mut jac = SparseJacobian::new(types.len(), x.len());
        n.evaluate(x, &mut phi, &mut jac).map_err(CoreError::from)?;
        jac.rows = types.len();
        jac.cols = x.len();
        let names = if names.is_empty() {
            types
                .iter()
                .enumerate()
                .map(|(i, t)| format!("phi{i}_{}", ot_name(*t)))
                .collect()
        } else {
            names.clone()
        };
        if names.len() != types.len() {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "reportLagrangeGradients: {} feature names for the problem's {} entries (komo.getFeatureNames() gives them)",
                names.len(),
                types.len()
            )));
        }
        ry_optim::analysis::lagrange_gradients(&names, &types, &phi, &jac, dual)
            .map_err(|e| CoreError::from(e).into())
    })?;
    let d = PyDict::new(py);
    for t in terms {
        let e = PyDict::new(py);
        e.set_item("err", t.err)?;
        e.set_item("grad", t.grad)?;
        e.set_item("type", ot_name(t.kind))?;
        d.set_item(t.name, e)?;
    }
    Ok(d)
}
