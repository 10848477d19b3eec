//! The KOMO problem: slices, objectives, evaluation of φ and its sparse Jacobian.
//!
//! The decision vector is laid out slice by slice: optimized slice t owns the block
//! `offsets[t] .. offsets[t + 1]`, which holds the n joints of the original configuration
//! (in its joint order) followed by the coordinates of the switch joints whose mode starts
//! at t (see `switch`). Each slice maps its own joint vector (its local columns) onto
//! global columns ([`DofMap`]); a switch joint in a later slice of its mode maps onto the
//! columns of the mode's first slice, so its coordinates are one set of variables for the
//! whole mode. Feature Jacobians are computed per slice in local columns and scattered
//! through these maps, so the assembly stays linear in T.
//!
//! Map: this file holds [`Komo`] itself (construction, sizes, slices); `objective`
//! (what objectives evaluate and how they are grounded on steps), `timing` (phase times
//! to steps), `dofs` (the decision-vector layout), `decision` (bounds, reading and
//! writing the path, initializations, moved root objects), `evaluate` (φ and its sparse
//! Jacobian), `report` (per-objective errors).

mod decision;
mod dofs;
mod evaluate;
mod objective;
mod report;
mod timing;

pub(crate) use dofs::{DofMap, SwitchJoint};
pub use objective::{ControlRow, Objective, ObjectiveKind, ObjectiveReport};
pub(crate) use timing::check_times;

use crate::KomoError;
use ry_kin::Config;

type Result<T> = std::result::Result<T, KomoError>;

/// The most memory the time slices of one KOMO problem may take (2 GiB): each of the
/// `kOrder + T` slices is a copy of the configuration, so `KOMO(C, 1e9, 1, 2, False)`
/// would ask for terabytes. [`Komo::new`] checks the estimate
/// ([`Config::approx_clone_bytes`] per slice: its own state, the frame tree being shared)
/// before copying anything.
pub const MAX_SLICE_BYTES: usize = 2 << 30;

/// A KOMO path problem (see the crate doc).
#[derive(Debug)]
pub struct Komo {
    /// The configuration as given: frame names, the original joints (the columns of the
    /// path), their limits and defaults. Switches never touch it.
    pub(crate) original: Config,
    pub(crate) slices: Vec<Config>,
    pub(crate) k_order: usize,
    pub(crate) steps: usize,
    tau: f64,
    phases: f64,
    slices_per_phase: usize,
    enable_collisions: bool,
    pub(crate) objectives: Vec<Objective>,
    n: usize,
    /// Per slice (all k + T): the frames carrying a switch joint.
    pub(crate) switch_joints: Vec<Vec<SwitchJoint>>,
    pub(crate) dofs: DofMap,
    /// Non-fatal diagnostics (objectives beyond the end of time, ...).
    pub warnings: Vec<String>,
    /// How many initializations this problem has drawn: the key of its next noise stream
    /// includes it, so repeated solves draw new noise while staying reproducible.
    pub(crate) init_draws: u64,
    /// Whether the problem was evaluated through its NLP (by a solver or the user): RAI's
    /// report lists per-objective errors and totals only then.
    pub(crate) nlp_evaluated: bool,
}
impl Komo {
    /// A path problem of `ceil(phases · slices_per_phase)` slices over a copy of `config`;
    /// the time step is `duration_per_phase / slices_per_phase`.
    ///
    /// # Errors
    /// `slices_per_phase == 0` or non-positive phases; [`KomoError::TooLarge`] when the
    /// slices would take more than [`MAX_SLICE_BYTES`].
    pub fn new(
        config: &Config,
        phases: f64,
        slices_per_phase: usize,
        k_order: usize,
        enable_collisions: bool,
        duration_per_phase: f64,
    ) -> Result<Komo> {
        if slices_per_phase == 0 || phases.is_nan() || phases <= 0.0 || !phases.is_finite() {
            return Err(KomoError::Invalid(format!(
                "KOMO needs phases > 0 and slicesPerPhase ≥ 1 (given {phases}, {slices_per_phase})"
            )));
        }
        let steps = (phases * slices_per_phase as f64 - 1e-9).ceil().max(1.0);
        let slices = steps + k_order as f64;
        let bytes_per_slice = config.approx_clone_bytes();
        let bytes = slices * bytes_per_slice as f64;
        if bytes > MAX_SLICE_BYTES as f64 {
            return Err(KomoError::TooLarge {
                phases,
                slices_per_phase,
                k_order,
                slices,
                bytes,
                bytes_per_slice,
                limit: MAX_SLICE_BYTES,
            });
        }
        // In range: bytes ≤ 2 GiB and every slice takes at least one byte.
        let steps = steps as usize;
        let mut base = config.clone();
        base.ensure_kinematics();
        let slices = vec![base.clone(); k_order + steps];
        let switch_joints = vec![Vec::new(); slices.len()];
        let dofs = DofMap::build(k_order, steps, &base, &slices, &switch_joints);
        Ok(Komo {
            n: config.joint_dim(),
            original: base,
            slices,
            k_order,
            steps,
            tau: duration_per_phase / slices_per_phase as f64,
            phases,
            slices_per_phase,
            enable_collisions,
            objectives: Vec::new(),
            switch_joints,
            dofs,
            warnings: Vec::new(),
            init_draws: 0,
            nlp_evaluated: false,
        })
    }

    /// How many initialization noise draws this problem has made (solves draw one each).
    #[must_use]
    pub fn init_draws(&self) -> u64 {
        self.init_draws
    }

    /// Sets the count of [`Komo::init_draws`]: a rebuilt copy of a problem then draws the
    /// noise the original would draw next.
    pub fn set_init_draws(&mut self, draws: u64) {
        self.init_draws = draws;
    }

    /// Sets whether the problem counts as evaluated ([`Komo::nlp_evaluated`]): a rebuilt
    /// copy of an evaluated problem then reports its errors as the original does.
    pub fn set_nlp_evaluated(&mut self, evaluated: bool) {
        self.nlp_evaluated = evaluated;
    }

    /// Number of optimized slices T.
    #[must_use]
    pub fn t(&self) -> usize {
        self.steps
    }
    /// The k-order.
    #[must_use]
    pub fn k_order(&self) -> usize {
        self.k_order
    }
    /// The time step τ.
    #[must_use]
    pub fn tau(&self) -> f64 {
        self.tau
    }
    /// Phases.
    #[must_use]
    pub fn phases(&self) -> f64 {
        self.phases
    }
    /// Slices per phase.
    #[must_use]
    pub fn slices_per_phase(&self) -> usize {
        self.slices_per_phase
    }
    /// Whether collisions are computed at each evaluation.
    #[must_use]
    pub fn collisions_enabled(&self) -> bool {
        self.enable_collisions
    }
    /// Joint dimension n of the configuration as given: the columns of [`Komo::path`].
    #[must_use]
    pub fn n(&self) -> usize {
        self.n
    }
    /// Dimension of the decision vector: T·n plus the coordinates of the switch joints
    /// (one set per mode).
    #[must_use]
    pub fn x_dim(&self) -> usize {
        self.dofs.offsets.last().copied().unwrap_or(0)
    }
    /// The columns `[start, end)` of optimized slice t in the decision vector (the n
    /// original joints first, then the switch joints whose mode starts at t).
    #[must_use]
    pub fn slice_columns(&self, t: usize) -> Option<(usize, usize)> {
        Some((*self.dofs.offsets.get(t)?, *self.dofs.offsets.get(t + 1)?))
    }
    /// Number of frames of the configuration as given (slices may hold more: the
    /// `<object>_origin` frames of `stableOn` switches are appended).
    #[must_use]
    pub fn frame_count(&self) -> usize {
        self.original.frame_count()
    }
    /// The configuration as given (no switches applied).
    #[must_use]
    pub fn original(&self) -> &Config {
        &self.original
    }
    /// The objectives, in order of addition.
    #[must_use]
    pub fn objectives(&self) -> &[Objective] {
        &self.objectives
    }
    /// Removes all objectives.
    pub fn clear_objectives(&mut self) {
        self.objectives.clear();
    }

    /// The configuration of time step t (negative: prefix).
    ///
    /// # Errors
    /// t out of range.
    pub fn slice(&self, t: i64) -> Result<&Config> {
        let s = t + self.k_order as i64;
        usize::try_from(s)
            .ok()
            .and_then(|s| self.slices.get(s))
            .ok_or_else(|| {
                KomoError::Invalid(format!(
                    "slice {t} out of range (−{} … {})",
                    self.k_order,
                    self.steps - 1
                ))
            })
    }

    /// Mutable configuration of time step t.
    ///
    /// # Errors
    /// t out of range.
    pub fn slice_mut(&mut self, t: i64) -> Result<&mut Config> {
        let s = t + self.k_order as i64;
        let (k, steps) = (self.k_order, self.steps);
        usize::try_from(s)
            .ok()
            .and_then(|s| self.slices.get_mut(s))
            .ok_or_else(|| KomoError::Invalid(format!("slice {t} out of range (−{k} … {})", steps - 1)))
    }
}
