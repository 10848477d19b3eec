//! [`make_feature`]: the catalog mapping an `FS` symbol and a frame list onto a feature.

use super::align::AlignWithDiff;
use super::{
    AccumulatedCollisionsFeature, BoxFeature, JointLimitsFeature, JointStateFeature, OpposeFeature,
    PairFeature, PoseFeature, QuaternionNormsFeature, VelocityFeature,
};
use super::{Feature, FeatureSymbol};
use crate::config::FrameId;
use crate::{KinError, Result};

/// The catalog: a feature object for an `FS` symbol and a frame list.
///
/// # Errors
/// The wrong number of frames, or a feature RAI itself does not provide (standingAbove,
/// the obsolete and the force features).
pub fn make_feature(fs: FeatureSymbol, frames: Vec<FrameId>) -> Result<Box<dyn Feature>> {
    use FeatureSymbol as F;
    let need = |k: usize| -> Result<()> {
        if frames.len() == k {
            Ok(())
        } else {
            Err(KinError::Shape {
                what: format!("feature {fs:?}: frames"),
                expected: format!("{k} frame names"),
                given: frames.len(),
            })
        }
    };
    Ok(match fs {
        F::Position | F::Quaternion | F::Pose | F::VectorX | F::VectorY | F::VectorZ => {
            need(1)?;
            Box::new(PoseFeature { symbol: fs, frames })
        }
        F::PositionDiff
        | F::PositionRel
        | F::QuaternionDiff
        | F::QuaternionRel
        | F::PoseDiff
        | F::PoseRel
        | F::VectorXDiff
        | F::VectorXRel
        | F::VectorYDiff
        | F::VectorYRel
        | F::VectorZDiff
        | F::VectorZRel
        | F::ScalarProductXX
        | F::ScalarProductXY
        | F::ScalarProductXZ
        | F::ScalarProductYX
        | F::ScalarProductYY
        | F::ScalarProductYZ
        | F::ScalarProductZZ
        | F::GazeAt => {
            need(2)?;
            Box::new(PoseFeature { symbol: fs, frames })
        }
        F::QItself => Box::new(JointStateFeature { frames }),
        F::JointLimits => Box::new(JointLimitsFeature),
        F::QQuaternionNorms => Box::new(QuaternionNormsFeature),
        F::AccumulatedCollisions => Box::new(AccumulatedCollisionsFeature),
        F::NegDistance
        | F::PairCollisionNegScalar
        | F::PairCollisionVector
        | F::PairCollisionNormal
        | F::PairCollisionP1
        | F::PairCollisionP2 => {
            need(2)?;
            Box::new(PairFeature { symbol: fs, frames })
        }
        F::InsideBox | F::AboveBox => {
            need(2)?;
            Box::new(BoxFeature {
                above: fs == F::AboveBox,
                frames,
            })
        }
        F::Oppose => {
            need(3)?;
            Box::new(OpposeFeature { frames })
        }
        F::AngularVel | F::LinAngVel => {
            need(1)?;
            Box::new(VelocityFeature {
                linear_too: fs == F::LinAngVel,
                frames,
            })
        }
        F::StandingAbove => {
            return Err(KinError::Unsupported(
                "standingAbove is not provided (RAI 0.4.2 has no implementation of it either)".into(),
            ))
        }
        F::TransAccelerations | F::TransVelocities => {
            return Err(KinError::Unsupported(format!("{fs:?} is obsolete (as in RAI)")))
        }
        F::AlignXWithDiff | F::AlignYWithDiff => {
            need(2)?;
            Box::new(AlignWithDiff {
                axis: usize::from(fs == F::AlignYWithDiff),
                frames,
            })
        }
        other => {
            return Err(KinError::Unsupported(format!(
                "{other:?} needs RAI's force-exchange model, which robotic_rs does not provide"
            )))
        }
    })
}
