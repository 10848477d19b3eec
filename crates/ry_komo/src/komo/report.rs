//! Per-objective error reports of the current path.

use super::{Komo, ObjectiveKind, ObjectiveReport, Result};
use ry_kin::features::Scale;
use ry_optim::{ObjectiveType, SparseJacobian};

fn err_of(ot: ObjectiveType, phi: &[f64]) -> f64 {
    match ot {
        ObjectiveType::Sos => phi.iter().map(|v| v * v).sum(),
        ObjectiveType::Eq => phi.iter().map(|v| v.abs()).sum(),
        ObjectiveType::Ineq | ObjectiveType::IneqB | ObjectiveType::IneqP => {
            phi.iter().map(|v| v.max(0.0)).sum()
        }
        ObjectiveType::F => phi.iter().sum(),
        ObjectiveType::None => 0.0,
    }
}

impl Komo {
    /// Whether the problem has been evaluated through its NLP ([`crate::KomoNlp`]), by a
    /// solver or directly.
    #[must_use]
    pub fn nlp_evaluated(&self) -> bool {
        self.nlp_evaluated
    }

    /// Per-objective errors of the current path.
    ///
    /// # Errors
    /// As [`Komo::evaluate`].
    pub fn report(&mut self) -> Result<Vec<ObjectiveReport>> {
        let mut phi = Vec::new();
        let mut jac = SparseJacobian::default();
        self.evaluate(&mut phi, &mut jac)?;
        let mut row = 0;
        let mut out = Vec::new();
        for o in &self.objectives {
            let len: usize = o.dims.iter().sum();
            let err = err_of(o.ot, &phi[row..row + len]);
            row += len;
            let frames = match (&o.kind, &o.frame_tag) {
                (_, Some(tag)) => tag.clone(),
                (ObjectiveKind::Feature(f), None) => f
                    .frames()
                    .iter()
                    .map(|id| self.original.frames()[id.0].name.clone())
                    .collect(),
                (ObjectiveKind::Control { frames, .. }, None) => frames.clone(),
            };
            let scale = match (&o.kind, &o.scale) {
                // RAI reports a control cost's scale per dof, H included.
                (ObjectiveKind::Control { dofs, .. }, Scale::Scalar(s)) => {
                    dofs.iter().map(|d| s * d.weight).collect()
                }
                (_, Scale::None) => Vec::new(),
                (_, Scale::Scalar(s)) => vec![*s],
                (_, Scale::Vector(v)) => v.clone(),
                (_, Scale::Matrix { data, .. }) => data.clone(),
            };
            // RAI lists the steps of `times` without the shifts of a switch's objectives.
            let slices = o.nominal_slices;
            out.push(ObjectiveReport {
                name: o.name.clone(),
                ot: o.ot,
                order: o.order,
                err,
                times: o.times.clone(),
                slices,
                scale,
                target: o.target.clone(),
                frames,
            });
        }
        Ok(out)
    }

    /// (T × O) per-step errors of every objective.
    ///
    /// # Errors
    /// As [`Komo::evaluate`].
    pub fn error_traces(&mut self) -> Result<Vec<Vec<f64>>> {
        let mut phi = Vec::new();
        let mut jac = SparseJacobian::default();
        self.evaluate(&mut phi, &mut jac)?;
        let mut traces = vec![vec![0.0; self.objectives.len()]; self.steps];
        let mut row = 0;
        for (oi, o) in self.objectives.iter().enumerate() {
            for (&t, &d) in o.steps.iter().zip(&o.dims) {
                traces[t][oi] = err_of(o.ot, &phi[row..row + d]);
                row += d;
            }
        }
        Ok(traces)
    }
}
