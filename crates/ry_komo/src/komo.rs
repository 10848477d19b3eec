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

use crate::KomoError;
use nalgebra::DMatrix;
use ry_kin::features::{apply_target_scale, make_feature, Feature, FeatureSymbol, Scale};
use ry_kin::{Config, FrameId};
use ry_optim::{ObjectiveType, SparseJacobian};

type Result<T> = std::result::Result<T, KomoError>;

/// What an objective evaluates.
#[derive(Debug)]
pub enum ObjectiveKind {
    /// A feature of the configuration.
    Feature(Box<dyn Feature>),
    /// A control cost on the joint vector: rows for the dofs with `ctrl_H > 0`, each
    /// `(column, H, q0)`; `integral` adds RAI's √τ factor for order ≥ 1.
    Control {
        /// `(column in q, weight H, default coordinate q0)` per row.
        dofs: Vec<(usize, f64, f64)>,
        /// The frames RAI reports: each controlled joint frame and its parent, or `#N`
        /// when there are more than three.
        frames: Vec<String>,
    },
}

/// One grounded objective.
#[derive(Debug)]
pub struct Objective {
    /// A readable name (RAI's feature name plus `/vel`, `/acc` for orders 1, 2).
    pub name: String,
    /// The feature or control cost.
    pub kind: ObjectiveKind,
    /// How the entries enter the NLP.
    pub ot: ObjectiveType,
    /// Scale applied after target subtraction.
    pub scale: Scale,
    /// Target subtracted first.
    pub target: Vec<f64>,
    /// Time-difference order.
    pub order: usize,
    /// Active time steps t (0 … T − 1).
    pub steps: Vec<usize>,
    /// The `times` the user gave.
    pub times: Vec<f64>,
    /// Entries per step on the configuration as given.
    pub dim: usize,
    /// Entries at each active step (parallel to `steps`): features that enumerate the
    /// joints of a slice (`jointLimits`, `qQuaternionNorms`) grow where a mode switch
    /// adds a joint.
    pub dims: Vec<usize>,
    /// The `[first, last]` step of `times` before the slice shifts of objectives that
    /// mode switches add (what RAI's report lists).
    pub nominal_slices: [i64; 2],
    /// The frames the report lists when they are not the feature's own (`qItself` on all
    /// joints: the joint frames and their parents, or `#N`).
    pub frame_tag: Option<Vec<String>>,
    /// For `qItself` on all original joints: those joint frames (evaluated without the
    /// generic feature machinery: the rows are coordinates, the Jacobian is a selection).
    pub(crate) joints: Option<Vec<FrameId>>,
}

/// Per-objective error summary (`KOMO.report`).
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectiveReport {
    /// Objective name.
    pub name: String,
    /// Its type.
    pub ot: ObjectiveType,
    /// Its order.
    pub order: usize,
    /// Σφ² (sos), Σ|φ| (eq), Σmax(0, φ) (ineq), Σφ (f).
    pub err: f64,
    /// The times given.
    pub times: Vec<f64>,
    /// First and last active step (`[0, −1]` when empty).
    pub slices: [i64; 2],
    /// Scale as a flat list.
    pub scale: Vec<f64>,
    /// Target.
    pub target: Vec<f64>,
    /// Frame names.
    pub frames: Vec<String>,
}

/// A frame that carries a switch joint in a slice, and the slice index (into all k + T
/// slices) of the mode's first slice, whose coordinates it holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct SwitchJoint {
    pub(crate) frame: usize,
    pub(crate) owner: usize,
}

/// Where each slice's joint coordinates live in the decision vector.
#[derive(Debug, Clone, Default)]
pub(crate) struct DofMap {
    /// Start of each optimized slice's block; T + 1 entries. Before block 0 come the
    /// switch joints owned by a prefix slice (a switch at phase time 0), as in RAI.
    offsets: Vec<usize>,
    /// Per slice (all k + T): the global column of each local joint column; `None` for
    /// coordinates that are not optimized (the original joints of prefix slices).
    cols: Vec<Vec<Option<usize>>>,
    /// The switch joints whose coordinates are variables, as `(frame, owner slice, first
    /// global column, dim)`: those owned by prefix slices, then per optimized slice in
    /// local column order.
    own: Vec<OwnedDofs>,
}

/// Switch-joint coordinates owned by one slice: `(frame, owner slice, first global column, dim)`.
type OwnedDofs = (usize, usize, usize, usize);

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
}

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

/// RAI's objective name: the order suffix sits between the feature name and its frame
/// list (`F_Position/vel[e]`, `F_qItself/acc[#14]`).
fn with_order_suffix(name: &str, order: usize) -> String {
    let suffix = match order {
        0 => String::new(),
        1 => "/vel".to_string(),
        2 => "/acc".to_string(),
        o => format!("/order{o}"),
    };
    match name.split_once('[') {
        Some((head, frames)) => format!("{head}{suffix}[{frames}"),
        None => format!("{name}{suffix}"),
    }
}

/// RAI's short frame tag: the names of up to three frames, else `#N`.
fn frame_tag(frames: &[String]) -> Vec<String> {
    if frames.len() <= 3 {
        frames.to_vec()
    } else {
        vec![format!("#{}", frames.len())]
    }
}

fn binomial_coeffs(order: usize) -> Vec<f64> {
    // c_i = (−1)^i binom(order, i) for φ(x_{t−i}).
    let mut c = vec![1.0];
    for _ in 0..order {
        let mut next = vec![0.0; c.len() + 1];
        for (i, v) in c.iter().enumerate() {
            next[i] += v;
            next[i + 1] -= v;
        }
        c = next;
    }
    c
}

/// `qItself` on an empty frame list inside KOMO: the joints of the configuration as
/// given, not those a mode switch adds to a slice (RAI grounds it on the original joints).
/// Named as RAI names it: by the joint frames and their parents (`F_qItself[#14]`).
#[derive(Debug)]
struct OriginalJointState {
    inner: Box<dyn Feature>,
    tag: Vec<String>,
}

impl Feature for OriginalJointState {
    fn name(&self, _c: &Config) -> String {
        format!("F_qItself[{}]", self.tag.join(","))
    }
    fn dim(&self, c: &Config) -> usize {
        self.inner.dim(c)
    }
    fn eval(&self, c: &Config, y: &mut [f64], j: &mut DMatrix<f64>) -> ry_kin::Result<()> {
        self.inner.eval(c, y, j)
    }
    fn frames(&self) -> &[FrameId] {
        &[]
    }
}

impl DofMap {
    /// The map of the current slice structure.
    fn build(
        k: usize,
        steps: usize,
        original: &Config,
        slices: &[Config],
        switch_joints: &[Vec<SwitchJoint>],
    ) -> DofMap {
        let n = original.joint_dim();
        // The switch joints of slice s owned by slices in `owners`, in local column order.
        let owned_in = |s: usize, owners: &dyn Fn(usize) -> bool| -> Vec<(usize, usize, usize)> {
            let Some(c) = slices.get(s) else { return Vec::new() };
            let mut v: Vec<(usize, usize, usize, usize)> = switch_joints[s]
                .iter()
                .filter(|sj| owners(sj.owner))
                .filter_map(|sj| {
                    let col = c.layout().q_index.get(sj.frame).copied().flatten()?;
                    let d = c.frames().get(sj.frame)?.joint.as_ref()?.dim();
                    Some((sj.owner, col, sj.frame, d))
                })
                .collect();
            v.sort_unstable();
            v.into_iter().map(|(o, _, f, d)| (f, o, d)).collect()
        };
        let mut own = Vec::new();
        let mut g = 0;
        // Prefix-owned switch joints that reach the optimized slices are variables too.
        if steps > 0 {
            for (f, o, d) in owned_in(k, &|o| o < k) {
                own.push((f, o, g, d));
                g += d;
            }
        }
        let mut offsets = Vec::with_capacity(steps + 1);
        for t in 0..steps {
            offsets.push(g);
            g += n;
            for (f, o, d) in owned_in(k + t, &|o| o == k + t) {
                own.push((f, o, g, d));
                g += d;
            }
        }
        offsets.push(g);
        let own_start = |owner: usize, frame: usize| -> Option<usize> {
            own.iter().find(|e| e.0 == frame && e.1 == owner).map(|e| e.2)
        };
        let mut cols = Vec::with_capacity(slices.len());
        for (s, c) in slices.iter().enumerate() {
            let mut map = vec![None; c.joint_dim()];
            for &i in &c.layout().active {
                let (Some(col), Some(j)) = (c.layout().q_index[i], c.frames()[i].joint.as_ref()) else {
                    continue;
                };
                let start = match switch_joints[s].iter().find(|sj| sj.frame == i) {
                    Some(sj) => own_start(sj.owner, i),
                    None => s.checked_sub(k).and_then(|t| {
                        Some(offsets[t] + original.layout().q_index.get(i).copied().flatten()?)
                    }),
                };
                if let Some(start) = start {
                    for d in 0..j.dim() {
                        if let Some(m) = map.get_mut(col + d) {
                            *m = Some(start + d);
                        }
                    }
                }
            }
            cols.push(map);
        }
        DofMap { offsets, cols, own }
    }

    /// The owned switch joints whose columns lie in `[lo, hi)`.
    fn own_between(&self, lo: usize, hi: usize) -> impl Iterator<Item = &OwnedDofs> {
        self.own.iter().filter(move |e| e.2 >= lo && e.2 < hi)
    }
}

impl Komo {
    /// A path problem of `ceil(phases · slices_per_phase)` slices over a copy of `config`;
    /// the time step is `duration_per_phase / slices_per_phase`.
    ///
    /// # Errors
    /// `slices_per_phase == 0` or non-positive phases.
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
        let steps = (phases * slices_per_phase as f64 - 1e-9).ceil().max(1.0) as usize;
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
        })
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

    /// RAI's map from a phase time to a step: `floor(t·S + 0.500001) − 1`.
    #[must_use]
    pub fn step_of(&self, time: f64) -> i64 {
        (time * self.slices_per_phase as f64 + 0.500_001).floor() as i64 - 1
    }

    /// The active steps of a `times` list (RAI's conventions; see komo.md §1.1).
    pub fn steps_of(&mut self, times: &[f64]) -> Vec<usize> {
        self.steps_shifted(times, 0, 0)
    }

    /// The active steps of `times` with the first and last step shifted before clipping
    /// (RAI's `deltaFromStep`, `deltaToStep` of `addObjective`).
    pub(crate) fn steps_shifted(&mut self, times: &[f64], delta_from: i64, delta_to: i64) -> Vec<usize> {
        let last = self.steps as i64 - 1;
        let (from, to) = self.raw_steps(times);
        if from > last {
            self.warnings.push(format!(
                "objective times {times:?} are beyond the time horizon ({} phases)",
                self.phases
            ));
        }
        let (from, to) = ((from + delta_from).max(0), (to + delta_to).min(last));
        if from > to {
            return Vec::new();
        }
        (from as usize..=to as usize).collect()
    }

    /// First and last step of `times` before clipping.
    fn raw_steps(&self, times: &[f64]) -> (i64, i64) {
        let last = self.steps as i64 - 1;
        match times {
            [] => (0, last),
            [t0] => {
                let s = if *t0 < 0.0 { last } else { self.step_of(*t0) };
                (s, s)
            }
            [t0, t1, ..] => (
                if *t0 < 0.0 { last } else { self.step_of(*t0) },
                if *t1 < 0.0 { last } else { self.step_of(*t1) },
            ),
        }
    }

    /// Adds a feature objective. `order < 0` means the feature's own (0, or its minimum).
    ///
    /// # Errors
    /// Unknown frames, a bad feature, an order above the k-order, a bad target/scale.
    #[allow(
        clippy::too_many_arguments,
        reason = "mirrors addObjective(times, feature, frames, type, scale, target, order)"
    )]
    pub fn add_objective(
        &mut self,
        times: &[f64],
        symbol: i32,
        frames: &[String],
        ot: ObjectiveType,
        scale: Scale,
        target: Vec<f64>,
        order: i32,
    ) -> Result<usize> {
        let ids: Vec<FrameId> = frames
            .iter()
            .map(|f| self.original.get(f))
            .collect::<std::result::Result<_, _>>()?;
        self.add_objective_ids(times, symbol, ids, ot, scale, target, order, (0, 0))
    }

    /// [`Komo::add_objective`] on frame IDs, with RAI's `(deltaFromStep, deltaToStep)`.
    #[allow(
        clippy::too_many_arguments,
        reason = "addObjective's arguments plus the step shifts"
    )]
    pub(crate) fn add_objective_ids(
        &mut self,
        times: &[f64],
        symbol: i32,
        ids: Vec<FrameId>,
        ot: ObjectiveType,
        scale: Scale,
        target: Vec<f64>,
        order: i32,
        deltas: (i64, i64),
    ) -> Result<usize> {
        let mut frame_tag_of = None;
        let mut joint_list = None;
        let feature: Box<dyn Feature> = if symbol == FeatureSymbol::QItself as i32 && ids.is_empty() {
            let base = &self.original;
            let joints: Vec<FrameId> = base
                .layout()
                .active_with_mimics
                .iter()
                .map(|&i| FrameId(i))
                .collect();
            let mut names = Vec::new();
            for j in &joints {
                names.push(base.frames()[j.0].name.clone());
                if let Some(p) = base.frames()[j.0].parent {
                    names.push(base.frames()[p.0].name.clone());
                }
            }
            let tag = frame_tag(&names);
            frame_tag_of = Some(tag.clone());
            joint_list = Some(joints.clone());
            Box::new(OriginalJointState {
                inner: make_feature(symbol, joints)?,
                tag,
            })
        } else {
            make_feature(symbol, ids)?
        };
        let base = &self.original;
        let order = if order < 0 {
            feature.min_order()
        } else {
            order as usize
        };
        let name = with_order_suffix(&feature.name(base), order);
        if order > self.k_order {
            return Err(KomoError::Order {
                name,
                order,
                k_order: self.k_order,
            });
        }
        if feature.min_order() > order {
            return Err(KomoError::Invalid(format!(
                "{name}: this feature needs order ≥ {}",
                feature.min_order()
            )));
        }
        let d = feature.dim(base);
        let dim = self.output_dim(d, &scale, &target, &name)?;
        let nominal = self.nominal(times);
        let steps = self.steps_shifted(times, deltas.0, deltas.1);
        let mut o = Objective {
            name,
            kind: ObjectiveKind::Feature(feature),
            ot,
            scale,
            target,
            order,
            steps,
            times: times.to_vec(),
            dim,
            dims: Vec::new(),
            nominal_slices: nominal,
            frame_tag: frame_tag_of,
            joints: joint_list,
        };
        o.dims = self.ground_dims(&o);
        self.objectives.push(o);
        Ok(self.objectives.len() - 1)
    }

    /// The clipped `[first, last]` step of `times` (no shifts).
    fn nominal(&self, times: &[f64]) -> [i64; 2] {
        let (from, to) = self.raw_steps(times);
        let (from, to) = (from.max(0), to.min(self.steps as i64 - 1));
        if from > to {
            [0, -1]
        } else {
            [from, to]
        }
    }

    fn output_dim(&self, d: usize, scale: &Scale, target: &[f64], name: &str) -> Result<usize> {
        if !target.is_empty() && target.len() != 1 && target.len() != d {
            return Err(KomoError::Shape {
                what: format!("{name}: target"),
                expected: format!("1 or {d} values"),
                given: target.len().to_string(),
            });
        }
        Ok(match scale {
            Scale::Matrix { rows, data } => {
                if data.len() != rows * d {
                    return Err(KomoError::Shape {
                        what: format!("{name}: scale matrix"),
                        expected: format!("m × {d}"),
                        given: format!("{} values", data.len()),
                    });
                }
                *rows
            }
            Scale::Vector(v) if v.len() != 1 && v.len() != d => {
                return Err(KomoError::Shape {
                    what: format!("{name}: scale"),
                    expected: format!("1 or {d} values"),
                    given: v.len().to_string(),
                });
            }
            _ => d,
        })
    }

    /// Entries of an objective at each of its steps on the current slice structure.
    fn ground_dims(&self, o: &Objective) -> Vec<usize> {
        o.steps
            .iter()
            .map(|&t| match (&o.kind, &o.scale) {
                (ObjectiveKind::Control { dofs, .. }, _) => dofs.len(),
                (ObjectiveKind::Feature(_), Scale::Matrix { rows, .. }) => *rows,
                (ObjectiveKind::Feature(f), _) => {
                    self.slices.get(self.k_order + t).map_or(o.dim, |c| f.dim(c))
                }
            })
            .collect()
    }

    /// Recomputes the decision-vector layout and every objective's entries after the
    /// slice structure changed.
    pub(crate) fn structure_changed(&mut self) {
        self.dofs = DofMap::build(
            self.k_order,
            self.steps,
            &self.original,
            &self.slices,
            &self.switch_joints,
        );
        let dims: Vec<Vec<usize>> = self.objectives.iter().map(|o| self.ground_dims(o)).collect();
        for (o, d) in self.objectives.iter_mut().zip(dims) {
            o.dims = d;
        }
    }

    /// Adds a control cost (sos) on the joint vector of order 0 (`H·(q − q0)`) or k ≥ 1
    /// (`H·Δ^k q / τ^k · √τ`).
    ///
    /// # Errors
    /// An order above the k-order, or a target of the wrong length.
    pub fn add_control_objective(
        &mut self,
        times: &[f64],
        order: usize,
        scale: f64,
        target: Vec<f64>,
        delta_from: i64,
        delta_to: i64,
    ) -> Result<usize> {
        let base = &self.original;
        let mut dofs = Vec::new();
        let mut frame_names = Vec::new();
        for &i in &base.layout().active {
            let Some(j) = &base.frames()[i].joint else {
                continue;
            };
            let col = base.layout().q_index[i].unwrap_or(0);
            if j.ctrl_h > 0.0 && j.dim() > 0 {
                frame_names.push(base.frames()[i].name.clone());
                if let Some(p) = base.frames()[i].parent {
                    frame_names.push(base.frames()[p.0].name.clone());
                }
            }
            for k in 0..j.dim() {
                if j.ctrl_h > 0.0 {
                    dofs.push((col + k, j.ctrl_h, j.q0.get(k).copied().unwrap_or(0.0)));
                }
            }
        }
        let frames = frame_tag(&frame_names);
        let name = with_order_suffix(&format!("F_qItself[{}]", frames.join(",")), order);
        if order > self.k_order {
            return Err(KomoError::Order {
                name,
                order,
                k_order: self.k_order,
            });
        }
        if !target.is_empty() && target.len() != dofs.len() && target.len() != 1 {
            return Err(KomoError::Shape {
                what: "addControlObjective: target".into(),
                expected: format!("{} values", dofs.len()),
                given: target.len().to_string(),
            });
        }
        let nominal = self.nominal(times);
        let mut steps = self.steps_of(times);
        // deltaFromSlice/deltaToSlice shift the first/last step.
        if delta_from != 0 || delta_to != 0 {
            if let (Some(&a), Some(&b)) = (steps.first(), steps.last()) {
                let a = (a as i64 + delta_from).max(0);
                let b = (b as i64 + delta_to).min(self.steps as i64 - 1);
                steps = if a <= b {
                    (a as usize..=b as usize).collect()
                } else {
                    Vec::new()
                };
            }
        }
        let dim = dofs.len();
        let dims = vec![dim; steps.len()];
        self.objectives.push(Objective {
            name,
            kind: ObjectiveKind::Control { dofs, frames },
            ot: ObjectiveType::Sos,
            scale: Scale::Scalar(scale),
            target,
            order,
            steps,
            times: times.to_vec(),
            dim,
            dims,
            nominal_slices: nominal,
            frame_tag: None,
            joints: None,
        });
        Ok(self.objectives.len() - 1)
    }

    /// Total number of φ entries.
    #[must_use]
    pub fn phi_dim(&self) -> usize {
        self.objectives.iter().map(|o| o.dims.iter().sum::<usize>()).sum()
    }

    /// The type of every φ entry.
    #[must_use]
    pub fn feature_types(&self) -> Vec<ObjectiveType> {
        self.objectives
            .iter()
            .flat_map(|o| std::iter::repeat_n(o.ot, o.dims.iter().sum()))
            .collect()
    }

    /// One name per φ entry.
    #[must_use]
    pub fn feature_names(&self) -> Vec<String> {
        self.objectives
            .iter()
            .flat_map(|o| std::iter::repeat_n(o.name.clone(), o.dims.iter().sum()))
            .collect()
    }

    /// Box bounds of the decision vector (joint limits per slice; lo > hi: none).
    #[must_use]
    pub fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let (lo, hi) = self.original.joint_limits();
        let nx = self.x_dim();
        let mut l = Vec::with_capacity(nx);
        let mut h = Vec::with_capacity(nx);
        let push_own = |l: &mut Vec<f64>, h: &mut Vec<f64>, a: usize, b: usize| {
            for &(f, owner, _, d) in self.dofs.own_between(a, b) {
                let j = self
                    .slices
                    .get(owner)
                    .and_then(|c| c.frames().get(f))
                    .and_then(|fr| fr.joint.as_ref());
                for i in 0..d {
                    let (a, b) = j.and_then(|j| j.limit(i)).unwrap_or((0.0, -1.0));
                    l.push(a);
                    h.push(b);
                }
            }
        };
        push_own(&mut l, &mut h, 0, self.dofs.offsets[0]);
        for t in 0..self.steps {
            l.extend_from_slice(&lo);
            h.extend_from_slice(&hi);
            push_own(
                &mut l,
                &mut h,
                self.dofs.offsets[t] + self.n,
                self.dofs.offsets[t + 1],
            );
        }
        (l, h)
    }

    /// The coordinates of the original joints in slice index s (of all k + T).
    pub(crate) fn original_q(&self, s: usize) -> Vec<f64> {
        let c = &self.slices[s];
        let mut q = Vec::with_capacity(self.n);
        for &i in &self.original.layout().active {
            q.extend(c.frame_joint_state(FrameId(i)));
        }
        q
    }

    /// Sets the original joints of slice index s; switch joints keep their coordinates.
    fn set_original_q(&mut self, s: usize, q: &[f64]) -> Result<()> {
        if self.switch_joints[s].is_empty() {
            return Ok(self.slices[s].set_joint_state(q)?);
        }
        let ids: Vec<FrameId> = self
            .original
            .layout()
            .active
            .iter()
            .map(|&i| FrameId(i))
            .collect();
        ry_kin::check_vector("joint state", q, self.n)?;
        Ok(self.slices[s].set_joint_state_of(q, &ids)?)
    }

    /// The decision vector of the current path.
    #[must_use]
    pub fn x(&self) -> Vec<f64> {
        let mut x = vec![0.0; self.x_dim()];
        // Latest slice first, so that a mode's first slice (the owner) writes last.
        for s in (0..self.slices.len()).rev() {
            let map = &self.dofs.cols[s];
            if map.iter().all(Option::is_none) {
                continue;
            }
            let q = self.slices[s].joint_state();
            for (g, v) in map.iter().zip(&q) {
                if let Some(g) = g {
                    x[*g] = *v;
                }
            }
        }
        x
    }

    /// Sets the path from a decision vector.
    ///
    /// # Errors
    /// Wrong length or non-finite values.
    pub fn set_x(&mut self, x: &[f64]) -> Result<()> {
        if x.len() != self.x_dim() {
            return Err(KomoError::Shape {
                what: "decision vector".into(),
                expected: format!("{} = T·n + switch dofs", self.x_dim()),
                given: x.len().to_string(),
            });
        }
        for s in 0..self.slices.len() {
            let map = &self.dofs.cols[s];
            if map.iter().all(Option::is_none) {
                continue;
            }
            let mut q = self.slices[s].joint_state();
            for (g, v) in map.iter().zip(q.iter_mut()) {
                if let Some(g) = g {
                    *v = x[*g];
                }
            }
            self.slices[s].set_joint_state(&q)?;
        }
        Ok(())
    }

    /// The path as T rows of n (the joints of the configuration as given).
    #[must_use]
    pub fn path(&self) -> Vec<Vec<f64>> {
        (0..self.steps)
            .map(|t| self.original_q(self.k_order + t))
            .collect()
    }

    /// The decision variables of each optimized slice: its n original joints, then the
    /// coordinates of the switch joints whose mode starts there (RAI's `getPath_qAll`;
    /// switch joints owned by the prefix are in none of the rows).
    #[must_use]
    pub fn path_all(&self) -> Vec<Vec<f64>> {
        let x = self.x();
        (0..self.steps)
            .map(|t| x[self.dofs.offsets[t]..self.dofs.offsets[t + 1]].to_vec())
            .collect()
    }

    /// Every slice set to q.
    ///
    /// # Errors
    /// q of the wrong length.
    pub fn init_with_constant(&mut self, q: &[f64]) -> Result<()> {
        for t in 0..self.steps {
            self.set_original_q(self.k_order + t, q)?;
        }
        Ok(())
    }

    /// The slices set from a T × n path.
    ///
    /// # Errors
    /// Wrong shape.
    pub fn init_with_path(&mut self, path: &[Vec<f64>]) -> Result<()> {
        if path.len() != self.steps {
            return Err(KomoError::Shape {
                what: "initWithPath".into(),
                expected: format!("{} rows", self.steps),
                given: path.len().to_string(),
            });
        }
        for (t, q) in path.iter().enumerate() {
            self.set_original_q(self.k_order + t, q)?;
        }
        Ok(())
    }

    /// Waypoint i sits at phase time (i + 1)/waypoint_slices_per_phase; the slices up to it
    /// hold it (or interpolate linearly from the previous waypoint, the first from the
    /// initial state); slices after the last waypoint keep it.
    ///
    /// # Errors
    /// Waypoints of the wrong length.
    pub fn init_with_waypoints(
        &mut self,
        waypoints: &[Vec<f64>],
        waypoint_slices_per_phase: usize,
        interpolate: bool,
    ) -> Result<()> {
        let wsp = waypoint_slices_per_phase.max(1) as f64;
        let mut prev_q = self.original_q(self.k_order.saturating_sub(1).min(self.slices.len() - 1));
        let mut prev_step: i64 = -1;
        for (i, w) in waypoints.iter().enumerate() {
            let step = self.step_of((i + 1) as f64 / wsp).min(self.steps as i64 - 1);
            if step <= prev_step {
                continue;
            }
            for s in (prev_step + 1)..=step {
                let q: Vec<f64> = if interpolate {
                    let a = (s - prev_step) as f64 / (step - prev_step) as f64;
                    prev_q.iter().zip(w).map(|(p, q)| p + a * (q - p)).collect()
                } else {
                    w.clone()
                };
                self.set_original_q(self.k_order + s as usize, &q)?;
            }
            prev_q.clone_from(w);
            prev_step = step;
        }
        if let Some(last) = waypoints.last() {
            for s in (prev_step + 1).max(0)..self.steps as i64 {
                self.set_original_q(self.k_order + s as usize, last)?;
            }
        }
        Ok(())
    }

    /// Copies the poses of C's frames that hang rigidly (no joint on the way) below a root
    /// into every slice, prefix included: a moved target or obstacle enters the problem.
    /// In slices where a mode switch has re-parented such a frame under a joint (an
    /// object in a gripper) the slice keeps its own pose.
    ///
    /// # Errors
    /// A configuration whose frames do not match the problem's.
    pub fn update_root_objects(&mut self, c: &mut Config) -> Result<()> {
        if c.frame_count() != self.original.frame_count() {
            return Err(KomoError::Invalid(format!(
                "updateRootObjects: the configuration has {} frames, the KOMO problem {}",
                c.frame_count(),
                self.original.frame_count()
            )));
        }
        c.ensure_kinematics();
        let rigid_below_root = |frames: &[ry_kin::Frame], i: usize| -> bool {
            let mut cur = Some(i);
            while let Some(f) = cur {
                let Some(fr) = frames.get(f) else { return false };
                if fr.joint.as_ref().is_some_and(|j| j.dim() > 0) {
                    return false;
                }
                cur = fr.parent.map(|p| p.0);
            }
            true
        };
        let movers: Vec<usize> = (0..c.frame_count())
            .filter(|&i| rigid_below_root(c.frames(), i))
            .collect();
        for s in &mut self.slices {
            let here: Vec<usize> = movers
                .iter()
                .copied()
                .filter(|&i| rigid_below_root(s.frames(), i))
                .collect();
            for i in here {
                s.set_world(FrameId(i), c.world_cached(FrameId(i)))?;
            }
        }
        Ok(())
    }

    /// Evaluates φ and its Jacobian at the current path (call [`Komo::set_x`] first).
    ///
    /// # Errors
    /// A feature that fails on a slice.
    pub fn evaluate(&mut self, phi: &mut Vec<f64>, jac: &mut SparseJacobian) -> Result<()> {
        let m = self.phi_dim();
        let nx = self.x_dim();
        phi.clear();
        phi.resize(m, 0.0);
        jac.reset(m, nx);
        let needs_coll = self
            .objectives
            .iter()
            .any(|o| matches!(&o.kind, ObjectiveKind::Feature(f) if f.needs_collisions()));
        for (s, c) in self.slices.iter_mut().enumerate() {
            c.ensure_kinematics();
            if needs_coll {
                if self.enable_collisions && s >= self.k_order {
                    c.compute_proxies(0.0)?;
                } else {
                    c.clear_proxies();
                }
            }
            for o in &self.objectives {
                if let ObjectiveKind::Feature(f) = &o.kind {
                    for &fr in f.frames() {
                        c.collider(fr)?;
                    }
                }
            }
        }
        let mut row = 0;
        for o in &self.objectives {
            for (&t, &d) in o.steps.iter().zip(&o.dims) {
                self.eval_objective(o, t, &mut phi[row..row + d], jac, row)?;
                row += d;
            }
        }
        Ok(())
    }

    /// A feature on a tuple of consecutive slices (oldest first): its value of the given
    /// order and one Jacobian block per slice (`d × n_slice`, local columns).
    fn tuple_value(
        &self,
        f: &dyn Feature,
        cs: &[&Config],
        ord: usize,
    ) -> Result<(Vec<f64>, Vec<DMatrix<f64>>)> {
        let Some(last) = cs.last() else {
            return Err(KomoError::Invalid("an objective needs at least one slice".into()));
        };
        let min = f.min_order();
        if min > 0 && ord > min {
            // RAI's finite-difference reduction: the order-(o−1) values on the newer and the
            // older sub-tuple, differenced and divided by τ.
            let (y1, b1) = self.tuple_value(f, &cs[1..], ord - 1)?;
            let (y0, b0) = self.tuple_value(f, &cs[..cs.len() - 1], ord - 1)?;
            if y0.len() != y1.len() {
                return Err(KomoError::Invalid(format!(
                    "feature dimension differs over the slices of a tuple ({} vs {})",
                    y0.len(),
                    y1.len()
                )));
            }
            let inv = 1.0 / self.tau;
            let y = y1.iter().zip(&y0).map(|(a, b)| (a - b) * inv).collect();
            let blocks = (0..cs.len())
                .map(|i| {
                    let mut b = DMatrix::zeros(y0.len(), cs[i].joint_dim());
                    if let Some(old) = b0.get(i) {
                        b -= old * inv;
                    }
                    if let Some(new) = i.checked_sub(1).and_then(|j| b1.get(j)) {
                        b += new * inv;
                    }
                    b
                })
                .collect();
            return Ok((y, blocks));
        }
        let d = f.dim(last);
        let mut y = vec![0.0; d];
        let mut blocks: Vec<DMatrix<f64>> = cs.iter().map(|c| DMatrix::zeros(d, c.joint_dim())).collect();
        if let Some(r) = f.eval_tuple(cs, self.tau, &mut y, &mut blocks) {
            r?;
            return Ok((y, blocks));
        }
        let mut phis = Vec::with_capacity(ord + 1);
        for c in cs {
            let di = f.dim(c);
            if di != d {
                return Err(KomoError::Invalid(format!(
                    "{}: feature dimension differs over the slices of a tuple ({di} vs {d})",
                    f.name(c)
                )));
            }
            let mut yi = vec![0.0; d];
            let mut ji = DMatrix::zeros(d, c.joint_dim());
            f.eval(c, &mut yi, &mut ji)?;
            phis.push((yi, ji));
        }
        if let Some(rows) = f.quaternion_rows() {
            // Align each older quaternion with the next newer one before differencing.
            for i in (0..ord).rev() {
                let dot: f64 = rows.clone().map(|r| phis[i].0[r] * phis[i + 1].0[r]).sum();
                if dot < 0.0 {
                    for r in rows.clone() {
                        phis[i].0[r] = -phis[i].0[r];
                        let mut jr = phis[i].1.row_mut(r);
                        jr.neg_mut();
                    }
                }
            }
        }
        let coeffs = binomial_coeffs(ord);
        let scale = self.tau.powi(-(ord as i32));
        for (i, (yi, ji)) in phis.iter().enumerate() {
            // phis[i] is time t − ord + i, i.e. coefficient index ord − i.
            let c = coeffs[ord - i] * scale;
            for (a, b) in y.iter_mut().zip(yi) {
                *a += c * b;
            }
            blocks[i] = ji * c;
        }
        Ok((y, blocks))
    }

    /// Evaluates one objective at step t into `out` and the Jacobian rows starting at `row`.
    fn eval_objective(
        &self,
        o: &Objective,
        t: usize,
        out: &mut [f64],
        jac: &mut SparseJacobian,
        row: usize,
    ) -> Result<()> {
        let k = self.k_order;
        let ord = o.order;
        if ord == 0 {
            if let ObjectiveKind::Feature(f) = &o.kind {
                if let Some(joints) = &o.joints {
                    if self.eval_joint_state(o, joints, t, out, jac, row)? {
                        return Ok(());
                    }
                }
                return self.eval_order0(o, f.as_ref(), t, out, jac, row);
            }
        }
        // Slice indices of the tuple, oldest first: s = k + t − ord … k + t.
        let first = k + t - ord;
        // Column offset of each slice's block in the tuple's Jacobian, and its global map.
        let widths: Vec<usize> = (first..=k + t).map(|s| self.slices[s].joint_dim()).collect();
        let (y, jfull): (Vec<f64>, DMatrix<f64>) = match &o.kind {
            ObjectiveKind::Feature(f) => {
                let cs: Vec<&Config> = self.slices[first..=k + t].iter().collect();
                let (y, blocks) = self.tuple_value(f.as_ref(), &cs, ord)?;
                let mut jfull = DMatrix::zeros(y.len(), widths.iter().sum());
                let mut c0 = 0;
                for b in &blocks {
                    jfull.view_mut((0, c0), (b.nrows(), b.ncols())).copy_from(b);
                    c0 += b.ncols();
                }
                let ev = apply_target_scale(f.as_ref(), y, jfull, &o.target, &o.scale)?;
                (ev.y, ev.j)
            }
            ObjectiveKind::Control { dofs, .. } => return self.eval_control(o, dofs, t, out, jac, row),
        };
        if y.len() != out.len() {
            return Err(KomoError::Invalid(format!(
                "{}: {} entries at step {t}, grounded with {}",
                o.name,
                y.len(),
                out.len()
            )));
        }
        out.copy_from_slice(&y);
        // Scatter every slice's block through its column map; a switch joint seen by
        // several slices of the tuple adds up in one global column.
        let mut entries: Vec<(usize, usize, f64)> = Vec::new();
        let mut c0 = 0;
        for (i, &w) in widths.iter().enumerate() {
            let map = &self.dofs.cols[first + i];
            for c in 0..w {
                let Some(g) = map.get(c).copied().flatten() else {
                    continue;
                };
                for r in 0..jfull.nrows() {
                    let v = jfull[(r, c0 + c)];
                    if v != 0.0 {
                        entries.push((row + r, g, v));
                    }
                }
            }
            c0 += w;
        }
        if ord > 0 {
            entries.sort_unstable_by_key(|&(r, c, _)| (r, c));
            entries.dedup_by(|b, a| {
                if a.0 == b.0 && a.1 == b.1 {
                    a.2 += b.2;
                    true
                } else {
                    false
                }
            });
        }
        for (r, c, v) in entries {
            jac.push(r, c, v);
        }
        Ok(())
    }

    /// An order-0 feature at step t: its one block scattered straight into `jac`.
    fn eval_order0(
        &self,
        o: &Objective,
        f: &dyn Feature,
        t: usize,
        out: &mut [f64],
        jac: &mut SparseJacobian,
        row: usize,
    ) -> Result<()> {
        let s = self.k_order + t;
        let (y, mut blocks) = self.tuple_value(f, &[&self.slices[s]], 0)?;
        let j = blocks.pop().unwrap_or_else(|| DMatrix::zeros(y.len(), 0));
        let ev = apply_target_scale(f, y, j, &o.target, &o.scale)?;
        if ev.y.len() != out.len() {
            return Err(KomoError::Invalid(format!(
                "{}: {} entries at step {t}, grounded with {}",
                o.name,
                ev.y.len(),
                out.len()
            )));
        }
        out.copy_from_slice(&ev.y);
        let map = &self.dofs.cols[s];
        for c in 0..ev.j.ncols() {
            let Some(g) = map.get(c).copied().flatten() else {
                continue;
            };
            for (r, &v) in ev.j.column(c).iter().enumerate() {
                if v != 0.0 {
                    jac.push(row + r, g, v);
                }
            }
        }
        Ok(())
    }

    /// `qItself` on the original joints at step t (order 0): the coordinates, minus the
    /// target, times the scale; the Jacobian selects the columns. `false` (nothing
    /// written) for a matrix scale or a grounding that does not match, which the generic
    /// path then handles.
    fn eval_joint_state(
        &self,
        o: &Objective,
        joints: &[FrameId],
        t: usize,
        out: &mut [f64],
        jac: &mut SparseJacobian,
        row: usize,
    ) -> Result<bool> {
        let s = self.k_order + t;
        let c = &self.slices[s];
        let map = &self.dofs.cols[s];
        let q = &c.state().q;
        let d = out.len();
        let scale_of = |r: usize| -> Option<f64> {
            match &o.scale {
                Scale::None => Some(1.0),
                Scale::Scalar(v) => Some(*v),
                Scale::Vector(v) if v.len() == 1 => Some(v[0]),
                Scale::Vector(v) if v.len() == d => Some(v[r]),
                _ => None,
            }
        };
        if scale_of(0).is_none() || !(o.target.is_empty() || o.target.len() == 1 || o.target.len() == d) {
            return Ok(false);
        }
        // First pass: the grounding must match (else the generic path reports it).
        let mut r = 0;
        for &jf in joints {
            if let Some(jt) = c.frames().get(jf.0).and_then(|fr| fr.joint.as_ref()) {
                r += jt.dim();
            }
        }
        if r != d {
            return Ok(false);
        }
        let mut r = 0;
        for &jf in joints {
            let i = jf.0;
            let Some(jt) = c.frames().get(i).and_then(|fr| fr.joint.as_ref()) else {
                continue;
            };
            let jscale = if jt.mimic.is_some() { jt.scale } else { 1.0 };
            let col = c.layout().q_index.get(i).copied().flatten();
            for kk in 0..jt.dim() {
                let sr = scale_of(r).unwrap_or(1.0);
                let target = match o.target.len() {
                    0 => 0.0,
                    1 => o.target[0],
                    _ => o.target[r],
                };
                let qv = q.get(i).and_then(|v| v.get(kk)).copied().unwrap_or(0.0) * jscale;
                out[r] = sr * (qv - target);
                if let Some(g) = col.and_then(|col| map.get(col + kk).copied().flatten()) {
                    if sr * jscale != 0.0 {
                        jac.push(row + r, g, sr * jscale);
                    }
                }
                r += 1;
            }
        }
        Ok(true)
    }

    /// A control cost at step t: on the original joints, columns `offsets[time] + col`.
    fn eval_control(
        &self,
        o: &Objective,
        dofs: &[(usize, f64, f64)],
        t: usize,
        out: &mut [f64],
        jac: &mut SparseJacobian,
        row: usize,
    ) -> Result<()> {
        let k = self.k_order;
        let ord = o.order;
        let first = k + t - ord;
        let s = match o.scale {
            Scale::Scalar(s) => s,
            _ => 1.0,
        };
        let qs: Vec<Vec<f64>> = (first..=k + t).map(|i| self.original_q(i)).collect();
        // Global column of original dof `col` in tuple slice i (None in the prefix).
        let gcol = |i: usize, col: usize| -> Option<usize> {
            let time = (t + i).checked_sub(ord)?;
            Some(self.dofs.offsets.get(time)? + col)
        };
        if out.len() != dofs.len() {
            return Err(KomoError::Invalid(format!(
                "{}: {} entries at step {t}, grounded with {}",
                o.name,
                dofs.len(),
                out.len()
            )));
        }
        if ord == 0 {
            for (r, &(col, h, q0)) in dofs.iter().enumerate() {
                let target = match o.target.len() {
                    0 => q0,
                    1 => o.target[0],
                    _ => o.target[r],
                };
                out[r] = s * h * (qs[0].get(col).copied().unwrap_or(0.0) - target);
                if let Some(g) = gcol(0, col) {
                    jac.push(row + r, g, s * h);
                }
            }
        } else {
            let coeffs = binomial_coeffs(ord);
            let f = self.tau.powi(-(ord as i32)) * self.tau.sqrt();
            for (r, &(col, h, _)) in dofs.iter().enumerate() {
                let mut y = 0.0;
                for (i, q) in qs.iter().enumerate() {
                    let c = coeffs[ord - i] * f * s * h;
                    y += c * q.get(col).copied().unwrap_or(0.0);
                    if let Some(g) = gcol(i, col) {
                        if c != 0.0 {
                            jac.push(row + r, g, c);
                        }
                    }
                }
                if !o.target.is_empty() {
                    y -= s
                        * h
                        * if o.target.len() == 1 {
                            o.target[0]
                        } else {
                            o.target[r]
                        };
                }
                out[r] = y;
            }
        }
        Ok(())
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
                    dofs.iter().map(|&(_, h, _)| s * h).collect()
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
