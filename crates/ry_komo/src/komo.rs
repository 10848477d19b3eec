//! The KOMO problem: slices, objectives, evaluation of φ and its sparse Jacobian.

use crate::KomoError;
use nalgebra::DMatrix;
use ry_kin::features::{apply_target_scale, make_feature, Feature, Scale};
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
    /// Entries per step.
    pub dim: usize,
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

/// A KOMO path problem (see the crate doc).
#[derive(Debug)]
pub struct Komo {
    slices: Vec<Config>,
    k_order: usize,
    steps: usize,
    tau: f64,
    phases: f64,
    slices_per_phase: usize,
    enable_collisions: bool,
    objectives: Vec<Objective>,
    n: usize,
    /// Non-fatal diagnostics (objectives beyond the end of time, ...).
    pub warnings: Vec<String>,
}

fn err_of(ot: ObjectiveType, phi: &[f64]) -> f64 {
    match ot {
        ObjectiveType::Sos => phi.iter().map(|v| v * v).sum(),
        ObjectiveType::Eq => phi.iter().map(|v| v.abs()).sum(),
        ObjectiveType::Ineq | ObjectiveType::IneqB | ObjectiveType::IneqP => phi.iter().map(|v| v.max(0.0)).sum(),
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

impl Komo {
    /// A path problem of `ceil(phases · slices_per_phase)` slices over a copy of `config`;
    /// the time step is `duration_per_phase / slices_per_phase`.
    ///
    /// # Errors
    /// `slices_per_phase == 0` or non-positive phases.
    pub fn new(config: &Config, phases: f64, slices_per_phase: usize, k_order: usize, enable_collisions: bool, duration_per_phase: f64) -> Result<Komo> {
        if slices_per_phase == 0 || !(phases > 0.0) || !phases.is_finite() {
            return Err(KomoError::Invalid(format!("KOMO needs phases > 0 and slicesPerPhase ≥ 1 (given {phases}, {slices_per_phase})")));
        }
        let steps = (phases * slices_per_phase as f64 - 1e-9).ceil().max(1.0) as usize;
        let mut base = config.clone();
        base.ensure_kinematics();
        let slices = vec![base; k_order + steps];
        Ok(Komo {
            n: config.joint_dim(),
            slices,
            k_order,
            steps,
            tau: duration_per_phase / slices_per_phase as f64,
            phases,
            slices_per_phase,
            enable_collisions,
            objectives: Vec::new(),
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
    /// Joint dimension of one slice.
    #[must_use]
    pub fn n(&self) -> usize {
        self.n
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
        usize::try_from(s).ok().and_then(|s| self.slices.get(s)).ok_or_else(|| KomoError::Invalid(format!("slice {t} out of range (−{} … {})", self.k_order, self.steps - 1)))
    }

    /// Mutable configuration of time step t.
    ///
    /// # Errors
    /// t out of range.
    pub fn slice_mut(&mut self, t: i64) -> Result<&mut Config> {
        let s = t + self.k_order as i64;
        let (k, steps) = (self.k_order, self.steps);
        usize::try_from(s).ok().and_then(|s| self.slices.get_mut(s)).ok_or_else(|| KomoError::Invalid(format!("slice {t} out of range (−{k} … {})", steps - 1)))
    }

    /// RAI's map from a phase time to a step: `floor(t·S + 0.500001) − 1`.
    #[must_use]
    pub fn step_of(&self, time: f64) -> i64 {
        (time * self.slices_per_phase as f64 + 0.500_001).floor() as i64 - 1
    }

    /// The active steps of a `times` list (RAI's conventions; see komo.md §1.1).
    pub fn steps_of(&mut self, times: &[f64]) -> Vec<usize> {
        let last = self.steps as i64 - 1;
        let (from, to) = match times {
            [] => (0, last),
            [t0] => {
                let s = if *t0 < 0.0 { last } else { self.step_of(*t0) };
                (s, s)
            }
            [t0, t1, ..] => (if *t0 < 0.0 { last } else { self.step_of(*t0) }, if *t1 < 0.0 { last } else { self.step_of(*t1) }),
        };
        if from > last {
            self.warnings.push(format!("objective times {times:?} are beyond the time horizon ({} phases)", self.phases));
        }
        let (from, to) = (from.max(0), to.min(last));
        if from > to {
            return Vec::new();
        }
        (from as usize..=to as usize).collect()
    }

    /// Adds a feature objective. `order < 0` means the feature's own (0, or its minimum).
    ///
    /// # Errors
    /// Unknown frames, a bad feature, an order above the k-order, a bad target/scale.
    #[allow(clippy::too_many_arguments, reason = "mirrors addObjective(times, feature, frames, type, scale, target, order)")]
    pub fn add_objective(&mut self, times: &[f64], symbol: i32, frames: &[String], ot: ObjectiveType, scale: Scale, target: Vec<f64>, order: i32) -> Result<usize> {
        let base = &self.slices[0];
        let ids: Vec<FrameId> = frames.iter().map(|f| base.get(f)).collect::<std::result::Result<_, _>>()?;
        let feature = make_feature(symbol, ids)?;
        let order = if order < 0 { feature.min_order() } else { order as usize };
        let name = with_order_suffix(&feature.name(base), order);
        if order > self.k_order {
            return Err(KomoError::Order { name, order, k_order: self.k_order });
        }
        if feature.min_order() > order {
            return Err(KomoError::Invalid(format!("{name}: this feature needs order ≥ {}", feature.min_order())));
        }
        let d = feature.dim(base);
        let dim = self.output_dim(d, &scale, &target, &name)?;
        let steps = self.steps_of(times);
        self.objectives.push(Objective { name, kind: ObjectiveKind::Feature(feature), ot, scale, target, order, steps, times: times.to_vec(), dim });
        Ok(self.objectives.len() - 1)
    }

    fn output_dim(&self, d: usize, scale: &Scale, target: &[f64], name: &str) -> Result<usize> {
        if !target.is_empty() && target.len() != 1 && target.len() != d {
            return Err(KomoError::Shape { what: format!("{name}: target"), expected: format!("1 or {d} values"), given: target.len().to_string() });
        }
        Ok(match scale {
            Scale::Matrix { rows, data } => {
                if data.len() != rows * d {
                    return Err(KomoError::Shape { what: format!("{name}: scale matrix"), expected: format!("m × {d}"), given: format!("{} values", data.len()) });
                }
                *rows
            }
            Scale::Vector(v) if v.len() != 1 && v.len() != d => {
                return Err(KomoError::Shape { what: format!("{name}: scale"), expected: format!("1 or {d} values"), given: v.len().to_string() });
            }
            _ => d,
        })
    }

    /// Adds a control cost (sos) on the joint vector of order 0 (`H·(q − q0)`) or k ≥ 1
    /// (`H·Δ^k q / τ^k · √τ`).
    ///
    /// # Errors
    /// An order above the k-order, or a target of the wrong length.
    pub fn add_control_objective(&mut self, times: &[f64], order: usize, scale: f64, target: Vec<f64>, delta_from: i64, delta_to: i64) -> Result<usize> {
        let base = &self.slices[0];
        let mut dofs = Vec::new();
        let mut frame_names = Vec::new();
        for &i in &base.layout().active {
            let Some(j) = &base.frames()[i].joint else { continue };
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
            return Err(KomoError::Order { name, order, k_order: self.k_order });
        }
        if !target.is_empty() && target.len() != dofs.len() && target.len() != 1 {
            return Err(KomoError::Shape { what: "addControlObjective: target".into(), expected: format!("{} values", dofs.len()), given: target.len().to_string() });
        }
        let mut steps = self.steps_of(times);
        // deltaFromSlice/deltaToSlice shift the first/last step.
        if delta_from != 0 || delta_to != 0 {
            if let (Some(&a), Some(&b)) = (steps.first(), steps.last()) {
                let a = (a as i64 + delta_from).max(0);
                let b = (b as i64 + delta_to).min(self.steps as i64 - 1);
                steps = if a <= b { (a as usize..=b as usize).collect() } else { Vec::new() };
            }
        }
        let dim = dofs.len();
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
        });
        Ok(self.objectives.len() - 1)
    }

    /// Total number of φ entries.
    #[must_use]
    pub fn phi_dim(&self) -> usize {
        self.objectives.iter().map(|o| o.dim * o.steps.len()).sum()
    }

    /// The type of every φ entry.
    #[must_use]
    pub fn feature_types(&self) -> Vec<ObjectiveType> {
        self.objectives.iter().flat_map(|o| std::iter::repeat_n(o.ot, o.dim * o.steps.len())).collect()
    }

    /// One name per φ entry.
    #[must_use]
    pub fn feature_names(&self) -> Vec<String> {
        self.objectives.iter().flat_map(|o| std::iter::repeat_n(o.name.clone(), o.dim * o.steps.len())).collect()
    }

    /// Box bounds of the decision vector (joint limits per slice; lo > hi: none).
    #[must_use]
    pub fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let (lo, hi) = self.slices[0].joint_limits();
        let mut l = Vec::with_capacity(self.steps * self.n);
        let mut h = Vec::with_capacity(self.steps * self.n);
        for _ in 0..self.steps {
            l.extend_from_slice(&lo);
            h.extend_from_slice(&hi);
        }
        (l, h)
    }

    /// The decision vector of the current path.
    #[must_use]
    pub fn x(&self) -> Vec<f64> {
        (0..self.steps).flat_map(|t| self.slices[self.k_order + t].joint_state()).collect()
    }

    /// Sets the path from a decision vector.
    ///
    /// # Errors
    /// Wrong length or non-finite values.
    pub fn set_x(&mut self, x: &[f64]) -> Result<()> {
        if x.len() != self.steps * self.n {
            return Err(KomoError::Shape { what: "decision vector".into(), expected: format!("{} = T·n", self.steps * self.n), given: x.len().to_string() });
        }
        for t in 0..self.steps {
            self.slices[self.k_order + t].set_joint_state(&x[t * self.n..(t + 1) * self.n])?;
        }
        Ok(())
    }

    /// The path as T rows of n.
    #[must_use]
    pub fn path(&self) -> Vec<Vec<f64>> {
        (0..self.steps).map(|t| self.slices[self.k_order + t].joint_state()).collect()
    }

    /// Every slice set to q.
    ///
    /// # Errors
    /// q of the wrong length.
    pub fn init_with_constant(&mut self, q: &[f64]) -> Result<()> {
        for t in 0..self.steps {
            self.slices[self.k_order + t].set_joint_state(q)?;
        }
        Ok(())
    }

    /// The slices set from a T × n path.
    ///
    /// # Errors
    /// Wrong shape.
    pub fn init_with_path(&mut self, path: &[Vec<f64>]) -> Result<()> {
        if path.len() != self.steps {
            return Err(KomoError::Shape { what: "initWithPath".into(), expected: format!("{} rows", self.steps), given: path.len().to_string() });
        }
        for (t, q) in path.iter().enumerate() {
            self.slices[self.k_order + t].set_joint_state(q)?;
        }
        Ok(())
    }

    /// Waypoint i sits at phase time (i + 1)/waypoint_slices_per_phase; the slices up to it
    /// hold it (or interpolate linearly from the previous waypoint, the first from the
    /// initial state); slices after the last waypoint keep it.
    ///
    /// # Errors
    /// Waypoints of the wrong length.
    pub fn init_with_waypoints(&mut self, waypoints: &[Vec<f64>], waypoint_slices_per_phase: usize, interpolate: bool) -> Result<()> {
        let wsp = waypoint_slices_per_phase.max(1) as f64;
        let mut prev_q = self.slices[self.k_order.saturating_sub(1).min(self.slices.len() - 1)].joint_state();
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
                self.slices[self.k_order + s as usize].set_joint_state(&q)?;
            }
            prev_q.clone_from(w);
            prev_step = step;
        }
        if let Some(last) = waypoints.last() {
            for s in (prev_step + 1).max(0)..self.steps as i64 {
                self.slices[self.k_order + s as usize].set_joint_state(last)?;
            }
        }
        Ok(())
    }

    /// Copies the poses of C's frames that hang rigidly (no joint on the way) below a root
    /// into every slice, prefix included: a moved target or obstacle enters the problem.
    ///
    /// # Errors
    /// A configuration whose frames do not match the problem's.
    pub fn update_root_objects(&mut self, c: &mut Config) -> Result<()> {
        if c.frame_count() != self.slices[0].frame_count() {
            return Err(KomoError::Invalid(format!("updateRootObjects: the configuration has {} frames, the KOMO problem {}", c.frame_count(), self.slices[0].frame_count())));
        }
        c.ensure_kinematics();
        let frames = c.frames().to_vec();
        let rigid_below_root: Vec<usize> = (0..frames.len())
            .filter(|&i| {
                let mut cur = Some(i);
                while let Some(f) = cur {
                    if frames[f].joint.as_ref().is_some_and(|j| j.dim() > 0) {
                        return false;
                    }
                    cur = frames[f].parent.map(|p| p.0);
                }
                true
            })
            .collect();
        for s in &mut self.slices {
            for &i in &rigid_below_root {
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
        let nx = self.steps * self.n;
        phi.clear();
        phi.resize(m, 0.0);
        jac.reset(m, nx);
        let needs_coll = self.objectives.iter().any(|o| matches!(&o.kind, ObjectiveKind::Feature(f) if f.needs_collisions()));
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
            for &t in &o.steps {
                self.eval_objective(o, t, &mut phi[row..row + o.dim], jac, row)?;
                row += o.dim;
            }
        }
        Ok(())
    }

    /// Evaluates one objective at step t into `out` and the Jacobian rows starting at `row`.
    fn eval_objective(&self, o: &Objective, t: usize, out: &mut [f64], jac: &mut SparseJacobian, row: usize) -> Result<()> {
        let k = self.k_order;
        let n = self.n;
        let ord = o.order;
        // Slice indices of the tuple, oldest first: s = k + t − ord … k + t.
        let first = k + t - ord;
        let (y, j_blocks): (Vec<f64>, DMatrix<f64>) = match &o.kind {
            ObjectiveKind::Feature(f) => {
                let d = f.dim(&self.slices[first]);
                let mut jfull = DMatrix::zeros(d, (ord + 1) * n);
                let mut y = vec![0.0; d];
                let cs: Vec<&Config> = self.slices[first..=k + t].iter().collect();
                let mut blocks: Vec<DMatrix<f64>> = vec![DMatrix::zeros(d, n); ord + 1];
                if let Some(r) = f.eval_tuple(&cs, self.tau, &mut y, &mut blocks) {
                    r?;
                } else {
                    let mut phis = Vec::with_capacity(ord + 1);
                    for c in &cs {
                        let mut yi = vec![0.0; d];
                        let mut ji = DMatrix::zeros(d, n);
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
                }
                for (i, b) in blocks.iter().enumerate() {
                    jfull.view_mut((0, i * n), (d, n)).copy_from(b);
                }
                let ev = apply_target_scale(f.as_ref(), y, jfull, &o.target, &o.scale)?;
                (ev.y, ev.j)
            }
            ObjectiveKind::Control { dofs, .. } => {
                let d = dofs.len();
                let mut y = vec![0.0; d];
                let mut jfull = DMatrix::zeros(d, (ord + 1) * n);
                let s = match o.scale {
                    Scale::Scalar(s) => s,
                    _ => 1.0,
                };
                let qs: Vec<Vec<f64>> = (first..=k + t).map(|i| self.slices[i].joint_state()).collect();
                if ord == 0 {
                    for (r, &(col, h, q0)) in dofs.iter().enumerate() {
                        let target = match o.target.len() {
                            0 => q0,
                            1 => o.target[0],
                            _ => o.target[r],
                        };
                        y[r] = s * h * (qs[0].get(col).copied().unwrap_or(0.0) - target);
                        jfull[(r, col)] = s * h;
                    }
                } else {
                    let coeffs = binomial_coeffs(ord);
                    let f = self.tau.powi(-(ord as i32)) * self.tau.sqrt();
                    for (r, &(col, h, _)) in dofs.iter().enumerate() {
                        for (i, q) in qs.iter().enumerate() {
                            let c = coeffs[ord - i] * f * s * h;
                            y[r] += c * q.get(col).copied().unwrap_or(0.0);
                            jfull[(r, i * n + col)] = c;
                        }
                        if !o.target.is_empty() {
                            y[r] -= s * h * if o.target.len() == 1 { o.target[0] } else { o.target[r] };
                        }
                    }
                }
                (y, jfull)
            }
        };
        out.copy_from_slice(&y[..out.len()]);
        // Scatter: block i belongs to slice first + i, i.e. time t − ord + i; prefix has no columns.
        for i in 0..=ord {
            let time = (t + i) as i64 - ord as i64;
            if time < 0 {
                continue;
            }
            let col0 = time as usize * n;
            for r in 0..j_blocks.nrows() {
                for c in 0..n {
                    let v = j_blocks[(r, i * n + c)];
                    if v != 0.0 {
                        jac.push(row + r, col0 + c, v);
                    }
                }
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
            let len = o.dim * o.steps.len();
            let err = err_of(o.ot, &phi[row..row + len]);
            row += len;
            let frames = match &o.kind {
                ObjectiveKind::Feature(f) => f.frames().iter().map(|id| self.slices[0].frames()[id.0].name.clone()).collect(),
                ObjectiveKind::Control { frames, .. } => frames.clone(),
            };
            let scale = match (&o.kind, &o.scale) {
                // RAI reports a control cost's scale per dof, H included.
                (ObjectiveKind::Control { dofs, .. }, Scale::Scalar(s)) => dofs.iter().map(|&(_, h, _)| s * h).collect(),
                (_, Scale::None) => Vec::new(),
                (_, Scale::Scalar(s)) => vec![*s],
                (_, Scale::Vector(v)) => v.clone(),
                (_, Scale::Matrix { data, .. }) => data.clone(),
            };
            let slices = match (o.steps.first(), o.steps.last()) {
                (Some(a), Some(b)) => [*a as i64, *b as i64],
                _ => [0, -1],
            };
            out.push(ObjectiveReport { name: o.name.clone(), ot: o.ot, order: o.order, err, times: o.times.clone(), slices, scale, target: o.target.clone(), frames });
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
            for &t in &o.steps {
                traces[t][oi] = err_of(o.ot, &phi[row..row + o.dim]);
                row += o.dim;
            }
        }
        Ok(traces)
    }
}
