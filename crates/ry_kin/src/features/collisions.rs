//! The collision family: [`PairFeature`] (distance, normal, witness points of one pair),
//! [`OpposeFeature`] (`oppose`) and [`AccumulatedCollisionsFeature`]
//! (`accumulatedCollisions`).

use super::common::names;
use super::{Feature, FeatureSymbol};
use crate::collision::{self, PairQuery};
use crate::config::{Config, FrameId};
use crate::Result;
use nalgebra::{DMatrix, Vector3};

/// The pair-collision family on two frames: negDistance, vector, normal, witness points.
#[derive(Debug, Clone)]
pub struct PairFeature {
    pub(super) symbol: FeatureSymbol,
    pub(super) frames: Vec<FrameId>,
}

impl Feature for PairFeature {
    fn name(&self, c: &Config) -> String {
        format!("F_PairCollision[{}]", names(c, &self.frames))
    }
    fn dim(&self, _c: &Config) -> usize {
        match self.symbol {
            FeatureSymbol::NegDistance | FeatureSymbol::PairCollisionNegScalar => 1,
            _ => 3,
        }
    }
    fn eval(&self, c: &Config, y: &mut [f64], j: &mut DMatrix<f64>) -> Result<()> {
        let (a, b) = (self.frames[0], self.frames[1]);
        let q: PairQuery = collision::pair_query(c, a, b)?;
        let n = q.normal;
        match self.symbol {
            FeatureSymbol::NegDistance | FeatureSymbol::PairCollisionNegScalar => {
                y[0] = -q.distance;
                let mut row = vec![0.0; j.ncols()];
                // A shape's distance to itself does not depend on q: its Jacobian is zero
                // (the general expression leaves rounding noise, ~1e-17, where robotic
                // prints zeros).
                if a != b {
                    c.jacobian_dot_into(a, &q.p1.coords, &n, -1.0, &mut row);
                    c.jacobian_dot_into(b, &q.p2.coords, &n, 1.0, &mut row);
                }
                for (k, v) in row.iter().enumerate() {
                    j[(0, k)] = *v;
                }
            }
            other => {
                let which = match other {
                    FeatureSymbol::PairCollisionVector => collision::PairVector::Vector,
                    FeatureSymbol::PairCollisionNormal => collision::PairVector::Normal,
                    FeatureSymbol::PairCollisionP1 => collision::PairVector::P1,
                    _ => collision::PairVector::P2,
                };
                let (v, jv) = collision::pair_vector_jacobian(c, a, b, which)?;
                y[..3].copy_from_slice(v.as_slice());
                j.copy_from(&jv);
            }
        }
        Ok(())
    }
    fn needs_geometry(&self) -> bool {
        true
    }
    fn frames(&self) -> &[FrameId] {
        &self.frames
    }
}

/// `oppose`: D1 + D2 of the core vectors from two fingers to an object.
#[derive(Debug, Clone)]
pub struct OpposeFeature {
    pub(super) frames: Vec<FrameId>,
}

impl Feature for OpposeFeature {
    fn name(&self, c: &Config) -> String {
        format!("F_Oppose[{}]", names(c, &self.frames))
    }
    fn dim(&self, _c: &Config) -> usize {
        3
    }
    fn eval(&self, c: &Config, y: &mut [f64], j: &mut DMatrix<f64>) -> Result<()> {
        let o = self.frames[2];
        let mut total = Vector3::zeros();
        let mut jt = DMatrix::zeros(3, c.joint_dim());
        for &f in &self.frames[..2] {
            let (v, jv) = collision::pair_vector_jacobian(c, f, o, collision::PairVector::CoreVector)?;
            total += v;
            jt += jv;
        }
        y[..3].copy_from_slice(total.as_slice());
        j.copy_from(&jt);
        Ok(())
    }
    fn needs_geometry(&self) -> bool {
        true
    }
    fn frames(&self) -> &[FrameId] {
        &self.frames
    }
}

/// `accumulatedCollisions`: Σ over penetrating proxies of the penetration depth.
#[derive(Debug, Clone)]
pub struct AccumulatedCollisionsFeature;

impl Feature for AccumulatedCollisionsFeature {
    fn name(&self, _c: &Config) -> String {
        "F_AccumulatedCollisions".into()
    }
    fn dim(&self, _c: &Config) -> usize {
        1
    }
    fn eval(&self, c: &Config, y: &mut [f64], j: &mut DMatrix<f64>) -> Result<()> {
        y[0] = 0.0;
        // −nᵀ(J_p1 − J_p2) per penetrating proxy, accumulated along each frame's chain only.
        let mut row = vec![0.0; j.ncols()];
        for p in c.proxies() {
            if p.distance >= 0.0 {
                continue;
            }
            y[0] -= p.distance;
            c.jacobian_dot_into(p.a, &p.p1.coords, &p.normal, -1.0, &mut row);
            c.jacobian_dot_into(p.b, &p.p2.coords, &p.normal, 1.0, &mut row);
        }
        for (k, v) in row.iter().enumerate() {
            j[(0, k)] += v;
        }
        Ok(())
    }
    fn needs_collisions(&self) -> bool {
        true
    }
    fn frames(&self) -> &[FrameId] {
        &[]
    }
}
