//! The box family ([`BoxFeature`]): `insideBox` and `aboveBox`.

use super::common::names;
use super::{Feature, FeatureSymbol, PoseFeature};
use crate::config::{Config, FrameId};
use crate::{KinError, Result};
use nalgebra::DMatrix;

/// `insideBox` and `aboveBox`: the position of A relative to the ssBox B against its extents.
#[derive(Debug, Clone)]
pub struct BoxFeature {
    pub(super) above: bool,
    pub(super) frames: Vec<FrameId>,
}

impl Feature for BoxFeature {
    fn name(&self, c: &Config) -> String {
        format!(
            "F_{}[{}]",
            if self.above { "AboveBox" } else { "InsideBox" },
            names(c, &self.frames)
        )
    }
    fn dim(&self, _c: &Config) -> usize {
        if self.above {
            4
        } else {
            6
        }
    }
    fn eval(&self, c: &Config, y: &mut [f64], j: &mut DMatrix<f64>) -> Result<()> {
        let b = self.frames[1];
        let shape = c.frames()[b.0]
            .shape
            .as_ref()
            .filter(|s| s.kind == crate::ShapeKind::SsBox && s.size.len() >= 4);
        let Some(s) = shape else {
            return Err(KinError::Invalid {
                frame: c.frames()[b.0].name.clone(),
                message: format!(
                    "{} needs the second frame to be an ssBox",
                    if self.above { "aboveBox" } else { "insideBox" }
                ),
            });
        };
        let rel = PoseFeature {
            symbol: FeatureSymbol::PositionRel,
            frames: self.frames.clone(),
        };
        let (p, jr) = rel.position_rel(c);
        if self.above {
            let r = [s.size[0] / 2.0 - s.size[3], s.size[1] / 2.0 - s.size[3]];
            for k in 0..2 {
                y[k] = p[k] - r[k];
                y[2 + k] = -p[k] - r[k];
                for col in 0..j.ncols() {
                    j[(k, col)] = jr[(k, col)];
                    j[(2 + k, col)] = -jr[(k, col)];
                }
            }
        } else {
            for k in 0..3 {
                let r = (s.size[k] / 2.0 - 0.01).max(0.01);
                y[k] = p[k] - r;
                y[3 + k] = -p[k] - r;
                for col in 0..j.ncols() {
                    j[(k, col)] = jr[(k, col)];
                    j[(3 + k, col)] = -jr[(k, col)];
                }
            }
        }
        Ok(())
    }
    fn frames(&self) -> &[FrameId] {
        &self.frames
    }
}
