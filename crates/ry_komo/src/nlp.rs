//! The NLP view of a KOMO problem, for `ry_optim`'s solvers: x is the decision vector of
//! [`Komo::x`] (T·n joint coordinates plus the coordinates of the mode-switch joints).

use crate::{rng, Komo, KomoError};
use ry_optim::{Nlp, ObjectiveType, OptimError, SparseJacobian};

/// A KOMO problem as an [`Nlp`]: x is the path, φ the stacked objectives.
#[derive(Debug)]
pub struct KomoNlp<'a> {
    /// The problem.
    pub komo: &'a mut Komo,
    /// Standard deviation of the initialization noise (RAI: 0.01).
    pub init_noise: f64,
}

impl<'a> KomoNlp<'a> {
    /// The NLP of a problem with RAI's initialization noise.
    pub fn new(komo: &'a mut Komo) -> Self {
        KomoNlp {
            komo,
            init_noise: 0.01,
        }
    }
}

fn to_optim(e: KomoError) -> OptimError {
    match e {
        KomoError::Optim(o) => o,
        other => OptimError::Evaluation {
            message: other.to_string(),
        },
    }
}

impl Nlp for KomoNlp<'_> {
    fn dimension(&self) -> usize {
        self.komo.x_dim()
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        self.komo.bounds()
    }
    fn feature_types(&self) -> Vec<ObjectiveType> {
        self.komo.feature_types()
    }
    fn evaluate(
        &mut self,
        x: &[f64],
        phi: &mut Vec<f64>,
        jac: &mut SparseJacobian,
    ) -> Result<(), OptimError> {
        self.komo.set_x(x).map_err(to_optim)?;
        self.komo.evaluate(phi, jac).map_err(to_optim)?;
        self.komo.nlp_evaluated = true;
        Ok(())
    }
    /// The current path plus Gaussian noise (σ = `init_noise`), clipped to the bounds.
    /// The noise comes from a stream of its own ([`rng::stream`]) keyed by the path, the
    /// problem's size and how often it has drawn before, so that solves running on
    /// several threads give the same results whatever their timing.
    fn initialization(&mut self) -> Vec<f64> {
        let mut x = self.komo.x();
        let (lo, hi) = self.komo.bounds();
        let key = rng::key_of(x.iter().map(|v| v.to_bits()).chain([
            x.len() as u64,
            self.komo.phi_dim() as u64,
            self.komo.init_draws,
        ]));
        self.komo.init_draws += 1;
        let noise = rng::stream(key).gaussian(x.len());
        for (i, v) in x.iter_mut().enumerate() {
            *v += self.init_noise * noise[i];
            if lo[i] <= hi[i] {
                *v = v.clamp(lo[i], hi[i]);
            }
        }
        x
    }
}
