//! Differentiable features (RAI's `FS`): a value y(q) and its exact Jacobian ∂y/∂q.
//!
//! Every feature implements [`Feature`]; [`make_feature`] is the catalog that maps an
//! `FS` symbol and a frame list onto an implementation. [`eval`] applies `target` and
//! `scale` as `Config.eval` does. Features of order ≥ 1 (velocities) are evaluated by KOMO
//! on tuples of configurations through [`Feature::eval_tuple`] or by finite differencing
//! of [`Feature::eval`].
//!
//! Notation: for frame A, p_A is its world position, R_A its rotation, q_A its quaternion
//! (sign as composed), J_p(A) and J_w(A) the position and angular Jacobians (3 × n).
//! Sign conventions are RAI's: positionDiff is A − B, negDistance is positive in
//! penetration, quaternionRel carries RAI's minus sign.
//!
//! Files, one per family: `pose` (position, quaternion, vectors, scalar products, gaze),
//! `joints` (joint state, limits, quaternion norms), `boxes` (insideBox, aboveBox),
//! `collisions` (pair distance and witness points, oppose, accumulated collisions),
//! `velocity` (angularVel, linangVel), `align` (alignX/YWithDiff, two slices); `symbol` holds [`FeatureSymbol`], `catalog` the
//! symbol-to-feature map [`make_feature`], `evaluate` target and scale ([`eval`]),
//! `common` the Jacobian helpers the families share.

mod align;
mod boxes;
mod catalog;
mod collisions;
mod common;
mod evaluate;
mod joints;
mod pose;
mod symbol;
mod velocity;

pub use boxes::BoxFeature;
pub use catalog::make_feature;
pub use collisions::{AccumulatedCollisionsFeature, OpposeFeature, PairFeature};
pub use evaluate::{apply_target_scale, eval, Evaluation, Scale};
pub use joints::{JointLimitsFeature, JointStateFeature, QuaternionNormsFeature};
pub use pose::PoseFeature;
pub use symbol::{FeatureSymbol, FS_NAMES};
pub use velocity::VelocityFeature;

use crate::config::{Config, FrameId};
use crate::Result;
use nalgebra::DMatrix;

/// A differentiable feature of one configuration.
pub trait Feature: Send + Sync + std::fmt::Debug {
    /// A readable name such as `F_Position[l_gripper]` (KOMO's feature names).
    fn name(&self, c: &Config) -> String;
    /// The output dimension on this configuration.
    fn dim(&self, c: &Config) -> usize;
    /// Writes y (length `dim`) and J (`dim × n`, zeroed by the caller) at order 0.
    /// Requires [`Config::ensure_kinematics`] (and fresh collisions where relevant).
    ///
    /// # Errors
    /// Features that only exist at order ≥ 1, or a frame that is not suitable.
    fn eval(&self, c: &Config, y: &mut [f64], j: &mut DMatrix<f64>) -> Result<()>;
    /// Rows that hold quaternions: their sign is aligned before differencing in KOMO.
    fn quaternion_rows(&self) -> Option<std::ops::Range<usize>> {
        None
    }
    /// Whether a target with negative dot product flips y and J (quaternion, quaternionRel).
    fn flips_to_target(&self) -> bool {
        false
    }
    /// The lowest order at which the feature is defined (angularVel: 1).
    fn min_order(&self) -> usize {
        0
    }
    /// Features defined on a tuple of consecutive configurations (velocities): y and one
    /// Jacobian block per configuration (each `dim × n_k`). `None` for ordinary features,
    /// which KOMO differences itself.
    fn eval_tuple(
        &self,
        _cs: &[&Config],
        _tau: f64,
        _y: &mut [f64],
        _js: &mut [DMatrix<f64>],
    ) -> Option<Result<()>> {
        None
    }
    /// Whether the feature reads collision proxies (KOMO then refreshes them).
    fn needs_collisions(&self) -> bool {
        false
    }
    /// Whether the feature queries its frames' collision geometry (their colliders are
    /// then built, and cached, before evaluation).
    fn needs_geometry(&self) -> bool {
        false
    }
    /// The frames the feature refers to.
    fn frames(&self) -> &[FrameId];
}
