//! Objectives: what they evaluate, how they are grounded on the time steps, their names.

use super::{DofMap, Komo, Result};
use crate::KomoError;
use nalgebra::DMatrix;
use ry_kin::features::{make_feature, Feature, FeatureSymbol, Scale};
use ry_kin::{Config, FrameId};
use ry_optim::ObjectiveType;

/// What an objective evaluates.
#[derive(Debug)]
pub enum ObjectiveKind {
    /// A feature of the configuration.
    Feature(Box<dyn Feature>),
    /// A control cost on the joint vector: rows for the dofs with `ctrl_H > 0`, each
    /// `(column, H, q0)`; `integral` adds RAI's √τ factor for order ≥ 1.
    Control {
        /// One per row: which coordinate, its weight and its default.
        dofs: Vec<ControlRow>,
        /// The frames RAI reports: each controlled joint frame and its parent, or `#N`
        /// when there are more than three.
        frames: Vec<String>,
    },
}

/// A row of a control cost: one joint coordinate with `ctrl_H > 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlRow {
    /// Its column in the joint vector q.
    pub column: usize,
    /// The joint's weight `ctrl_H`.
    pub weight: f64,
    /// Its default coordinate `q0` (the target of an order-0 cost without one).
    pub q0: f64,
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
/// RAI's objective name: the order suffix sits between the feature name and its frame
/// list (`F_Position/vel[e]`, `F_qItself/acc[#14]`).
fn with_order_suffix(name: String, order: usize) -> String {
    let suffix = match order {
        0 => return name,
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
/// Takes the names lazily: a robot's joints give more than three, and then no name is
/// copied.
fn frame_tag<'a>(frames: impl Iterator<Item = &'a str> + Clone) -> Vec<String> {
    let count = frames.clone().count();
    if count <= 3 {
        frames.map(str::to_string).collect()
    } else {
        vec![format!("#{count}")]
    }
}

/// A joint frame and its parent (what RAI's tags list for a joint).
fn with_parent(c: &Config, f: usize) -> impl Iterator<Item = usize> + Clone + '_ {
    std::iter::once(f).chain(c.frames()[f].parent.map(|p| p.0))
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

impl Komo {
    /// Adds a feature objective of this order (`None`: the feature's own, 0 or its
    /// minimum).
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
        symbol: FeatureSymbol,
        frames: &[String],
        ot: ObjectiveType,
        scale: Scale,
        target: Vec<f64>,
        order: Option<usize>,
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
        symbol: FeatureSymbol,
        ids: Vec<FrameId>,
        ot: ObjectiveType,
        scale: Scale,
        target: Vec<f64>,
        order: Option<usize>,
        deltas: (i64, i64),
    ) -> Result<usize> {
        super::timing::check_times(times, "addObjective")?;
        let mut frame_tag_of = None;
        let mut joint_list = None;
        let feature: Box<dyn Feature> = if symbol == FeatureSymbol::QItself && ids.is_empty() {
            let base = &self.original;
            let joints: Vec<FrameId> = base
                .layout()
                .active_with_mimics
                .iter()
                .map(|&i| FrameId(i))
                .collect();
            let tag = frame_tag(
                joints
                    .iter()
                    .flat_map(|j| with_parent(base, j.0))
                    .map(|f| base.frames()[f].name.as_str()),
            );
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
        let order = order.unwrap_or_else(|| feature.min_order());
        let name = with_order_suffix(feature.name(base), order);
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
        super::timing::check_times(times, "addControlObjective")?;
        if !scale.is_finite() {
            return Err(KomoError::NotFinite {
                what: "addControlObjective: scale".to_owned(),
                given: scale.to_string(),
            });
        }
        let base = &self.original;
        let mut dofs = Vec::new();
        let mut controlled = Vec::new();
        for &i in &base.layout().active {
            let Some(j) = &base.frames()[i].joint else {
                continue;
            };
            let col = base.layout().q_index[i].unwrap_or(0);
            if j.ctrl_h > 0.0 && j.dim() > 0 {
                controlled.push(i);
            }
            for k in 0..j.dim() {
                if j.ctrl_h > 0.0 {
                    dofs.push(ControlRow {
                        column: col + k,
                        weight: j.ctrl_h,
                        q0: j.q0.get(k).copied().unwrap_or(0.0),
                    });
                }
            }
        }
        let frames = frame_tag(
            controlled
                .iter()
                .flat_map(|&i| with_parent(base, i))
                .map(|f| base.frames()[f].name.as_str()),
        );
        let name = with_order_suffix(format!("F_qItself[{}]", frames.join(",")), order);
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
}
