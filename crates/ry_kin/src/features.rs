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

use crate::collision::{self, PairQuery};
use crate::config::{Config, FrameId};
use crate::{KinError, Result};
use nalgebra::{DMatrix, Quaternion, Vector3};

/// RAI's feature symbols with the integer values of `ry.FS`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[expect(
    missing_docs,
    reason = "the variants are RAI's FS names; see the module doc and the catalog"
)]
pub enum FeatureSymbol {
    Position = 0,
    PositionDiff = 1,
    PositionRel = 2,
    Quaternion = 3,
    QuaternionDiff = 4,
    QuaternionRel = 5,
    Pose = 6,
    PoseDiff = 7,
    PoseRel = 8,
    VectorX = 9,
    VectorXDiff = 10,
    VectorXRel = 11,
    VectorY = 12,
    VectorYDiff = 13,
    VectorYRel = 14,
    VectorZ = 15,
    VectorZDiff = 16,
    VectorZRel = 17,
    ScalarProductXX = 18,
    ScalarProductXY = 19,
    ScalarProductXZ = 20,
    ScalarProductYX = 21,
    ScalarProductYY = 22,
    ScalarProductYZ = 23,
    ScalarProductZZ = 24,
    GazeAt = 25,
    AngularVel = 26,
    AccumulatedCollisions = 27,
    JointLimits = 28,
    NegDistance = 29,
    Oppose = 30,
    QItself = 31,
    AboveBox = 33,
    InsideBox = 34,
    PairCollisionNegScalar = 35,
    PairCollisionVector = 36,
    PairCollisionNormal = 37,
    PairCollisionP1 = 38,
    PairCollisionP2 = 39,
    StandingAbove = 40,
    TotalForce = 41,
    Physics = 42,
    ContactConstraints = 43,
    Energy = 44,
    EqCenterOfMass = 45,
    TransAccelerations = 46,
    TransVelocities = 47,
    QQuaternionNorms = 48,
    OpposeCentral = 49,
    LinAngVel = 50,
    AlignXWithDiff = 51,
    AlignYWithDiff = 52,
}

impl FeatureSymbol {
    /// The symbol of an `ry.FS` integer.
    #[must_use]
    pub fn from_value(v: i32) -> Option<FeatureSymbol> {
        use FeatureSymbol as F;
        const ALL: [FeatureSymbol; 52] = [
            F::Position,
            F::PositionDiff,
            F::PositionRel,
            F::Quaternion,
            F::QuaternionDiff,
            F::QuaternionRel,
            F::Pose,
            F::PoseDiff,
            F::PoseRel,
            F::VectorX,
            F::VectorXDiff,
            F::VectorXRel,
            F::VectorY,
            F::VectorYDiff,
            F::VectorYRel,
            F::VectorZ,
            F::VectorZDiff,
            F::VectorZRel,
            F::ScalarProductXX,
            F::ScalarProductXY,
            F::ScalarProductXZ,
            F::ScalarProductYX,
            F::ScalarProductYY,
            F::ScalarProductYZ,
            F::ScalarProductZZ,
            F::GazeAt,
            F::AngularVel,
            F::AccumulatedCollisions,
            F::JointLimits,
            F::NegDistance,
            F::Oppose,
            F::QItself,
            F::AboveBox,
            F::InsideBox,
            F::PairCollisionNegScalar,
            F::PairCollisionVector,
            F::PairCollisionNormal,
            F::PairCollisionP1,
            F::PairCollisionP2,
            F::StandingAbove,
            F::TotalForce,
            F::Physics,
            F::ContactConstraints,
            F::Energy,
            F::EqCenterOfMass,
            F::TransAccelerations,
            F::TransVelocities,
            F::QQuaternionNorms,
            F::OpposeCentral,
            F::LinAngVel,
            F::AlignXWithDiff,
            F::AlignYWithDiff,
        ];
        ALL.into_iter().find(|s| *s as i32 == v)
    }
}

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

fn names(c: &Config, frames: &[FrameId]) -> String {
    frames
        .iter()
        .map(|f| c.frames().get(f.0).map_or("?", |fr| fr.name.as_str()))
        .collect::<Vec<_>>()
        .join(",")
}

/// Position Jacobian of the origin of `f` plus angular Jacobian.
fn jac_pw(c: &Config, f: FrameId, point: &Vector3<f64>) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = c.joint_dim();
    let mut jp = DMatrix::zeros(3, n);
    let mut jw = DMatrix::zeros(3, n);
    c.jacobian_into(f, point, Some(&mut jp), Some(&mut jw));
    (jp, jw)
}

fn jac_p(c: &Config, f: FrameId, point: &Vector3<f64>) -> DMatrix<f64> {
    let mut jp = DMatrix::zeros(3, c.joint_dim());
    c.jacobian_into(f, point, Some(&mut jp), None);
    jp
}

fn jac_w(c: &Config, f: FrameId) -> DMatrix<f64> {
    let mut jw = DMatrix::zeros(3, c.joint_dim());
    c.jacobian_into(f, &Vector3::zeros(), None, Some(&mut jw));
    jw
}

/// Column-wise cross product `J × v` (each column `J[:,i] × v`).
fn cross_cols(jw: &DMatrix<f64>, v: &Vector3<f64>) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(3, jw.ncols());
    for i in 0..jw.ncols() {
        let w = Vector3::new(jw[(0, i)], jw[(1, i)], jw[(2, i)]);
        let r = w.cross(v);
        out[(0, i)] = r.x;
        out[(1, i)] = r.y;
        out[(2, i)] = r.z;
    }
    out
}

/// `R · J` for a 3 × 3 rotation and a dynamic 3 × n Jacobian, as a dynamic matrix.
fn rot_times(r: &nalgebra::Matrix3<f64>, j: &DMatrix<f64>) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(3, j.ncols());
    for c in 0..j.ncols() {
        let v = r * Vector3::new(j[(0, c)], j[(1, c)], j[(2, c)]);
        out[(0, c)] = v.x;
        out[(1, c)] = v.y;
        out[(2, c)] = v.z;
    }
    out
}

fn put(y: &mut [f64], j: &mut DMatrix<f64>, row: usize, v: &[f64], jv: &DMatrix<f64>) {
    for (k, x) in v.iter().enumerate() {
        if let Some(s) = y.get_mut(row + k) {
            *s = *x;
        }
    }
    let rows = jv.nrows().min(j.nrows().saturating_sub(row));
    let cols = jv.ncols().min(j.ncols());
    j.view_mut((row, 0), (rows, cols))
        .copy_from(&jv.view((0, 0), (rows, cols)));
}

fn quat_of(c: &Config, f: FrameId) -> Quaternion<f64> {
    c.world_cached(f).rotation.into_inner()
}

/// Jacobian of a world quaternion: column i = ½ (0, J_w[:,i]) ⊗ q.
fn jac_quat(jw: &DMatrix<f64>, q: &Quaternion<f64>) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(4, jw.ncols());
    for i in 0..jw.ncols() {
        let w = Quaternion::new(0.0, jw[(0, i)], jw[(1, i)], jw[(2, i)]);
        let d = w * q * 0.5;
        out[(0, i)] = d.w;
        out[(1, i)] = d.i;
        out[(2, i)] = d.j;
        out[(3, i)] = d.k;
    }
    out
}

fn q4(q: &Quaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k]
}

/// Pose-type features: position, quaternion, vectors, scalar products, gaze.
#[derive(Debug, Clone)]
pub struct PoseFeature {
    symbol: FeatureSymbol,
    frames: Vec<FrameId>,
}

fn axis_of(s: FeatureSymbol) -> Vector3<f64> {
    use FeatureSymbol as F;
    match s {
        F::VectorX | F::VectorXDiff | F::VectorXRel => Vector3::x(),
        F::VectorY | F::VectorYDiff | F::VectorYRel => Vector3::y(),
        _ => Vector3::z(),
    }
}

impl PoseFeature {
    fn a(&self) -> FrameId {
        self.frames.first().copied().unwrap_or(FrameId(0))
    }
    fn b(&self) -> FrameId {
        self.frames.get(1).copied().unwrap_or(FrameId(0))
    }

    fn position(&self, c: &Config) -> (Vec<f64>, DMatrix<f64>) {
        let pa = c.world_cached(self.a()).translation.vector;
        (pa.as_slice().to_vec(), jac_p(c, self.a(), &pa))
    }

    fn position_diff(&self, c: &Config) -> (Vec<f64>, DMatrix<f64>) {
        let pa = c.world_cached(self.a()).translation.vector;
        let pb = c.world_cached(self.b()).translation.vector;
        let j = jac_p(c, self.a(), &pa) - jac_p(c, self.b(), &pb);
        ((pa - pb).as_slice().to_vec(), j)
    }

    fn position_rel(&self, c: &Config) -> (Vec<f64>, DMatrix<f64>) {
        let xa = c.world_cached(self.a());
        let xb = c.world_cached(self.b());
        let d = xa.translation.vector - xb.translation.vector;
        let rbt = xb.rotation.inverse().to_rotation_matrix();
        let (jpb, jwb) = jac_pw(c, self.b(), &xb.translation.vector);
        let jpa = jac_p(c, self.a(), &xa.translation.vector);
        let inner = jpa - jpb - cross_cols(&jwb, &d);
        let j = rot_times(rbt.matrix(), &inner);
        ((rbt * d).as_slice().to_vec(), j)
    }

    fn quaternion(&self, c: &Config) -> (Vec<f64>, DMatrix<f64>) {
        let q = quat_of(c, self.a());
        (q4(&q).to_vec(), jac_quat(&jac_w(c, self.a()), &q))
    }

    fn quaternion_diff(&self, c: &Config) -> (Vec<f64>, DMatrix<f64>) {
        let qa = quat_of(c, self.a());
        let qb = quat_of(c, self.b());
        let sigma = if qa.coords.dot(&qb.coords) >= 0.0 {
            1.0
        } else {
            -1.0
        };
        let y = qa.coords - qb.coords * sigma;
        let j = jac_quat(&jac_w(c, self.a()), &qa) - jac_quat(&jac_w(c, self.b()), &qb) * sigma;
        (vec![y[3], y[0], y[1], y[2]], j)
    }

    fn quaternion_rel(&self, c: &Config) -> (Vec<f64>, DMatrix<f64>) {
        let qa = quat_of(c, self.a());
        let qb = quat_of(c, self.b());
        // RAI returns −(conj(q_B) ⊗ q_A) except when q_B.w is exactly 1 (verified quirk).
        let sign = if qb.w == 1.0 { 1.0 } else { -1.0 };
        let y = qb.conjugate() * qa * sign;
        let ja = jac_quat(&jac_w(c, self.a()), &qa);
        let jb = jac_quat(&jac_w(c, self.b()), &qb);
        let n = ja.ncols();
        let mut j = DMatrix::zeros(4, n);
        for i in 0..n {
            let dqa = Quaternion::new(ja[(0, i)], ja[(1, i)], ja[(2, i)], ja[(3, i)]);
            let dqb = Quaternion::new(jb[(0, i)], jb[(1, i)], jb[(2, i)], jb[(3, i)]);
            let d = (dqb.conjugate() * qa + qb.conjugate() * dqa) * sign;
            j[(0, i)] = d.w;
            j[(1, i)] = d.i;
            j[(2, i)] = d.j;
            j[(3, i)] = d.k;
        }
        (q4(&y).to_vec(), j)
    }

    fn vector(&self, c: &Config, f: FrameId, axis: &Vector3<f64>) -> (Vector3<f64>, DMatrix<f64>) {
        let v = c.world_cached(f).rotation * axis;
        (v, cross_cols(&jac_w(c, f), &v))
    }

    fn compute(&self, c: &Config) -> Result<(Vec<f64>, DMatrix<f64>)> {
        use FeatureSymbol as F;
        let stack = |a: (Vec<f64>, DMatrix<f64>), b: (Vec<f64>, DMatrix<f64>)| {
            let mut y = a.0;
            y.extend(b.0);
            let n = a.1.ncols();
            let mut j = DMatrix::zeros(y.len(), n);
            j.view_mut((0, 0), (a.1.nrows(), n)).copy_from(&a.1);
            j.view_mut((a.1.nrows(), 0), (b.1.nrows(), n)).copy_from(&b.1);
            (y, j)
        };
        Ok(match self.symbol {
            F::Position => self.position(c),
            F::PositionDiff => self.position_diff(c),
            F::PositionRel => self.position_rel(c),
            F::Quaternion => self.quaternion(c),
            F::QuaternionDiff => self.quaternion_diff(c),
            F::QuaternionRel => self.quaternion_rel(c),
            F::Pose => stack(self.position(c), self.quaternion(c)),
            F::PoseDiff => stack(self.position_diff(c), self.quaternion_diff(c)),
            F::PoseRel => stack(self.position_rel(c), self.quaternion_rel(c)),
            F::VectorX | F::VectorY | F::VectorZ => {
                let (v, j) = self.vector(c, self.a(), &axis_of(self.symbol));
                (v.as_slice().to_vec(), j)
            }
            F::VectorXDiff | F::VectorYDiff | F::VectorZDiff => {
                let e = axis_of(self.symbol);
                let (va, ja) = self.vector(c, self.a(), &e);
                let (vb, jb) = self.vector(c, self.b(), &e);
                ((va - vb).as_slice().to_vec(), ja - jb)
            }
            F::VectorXRel | F::VectorYRel | F::VectorZRel => {
                let e = axis_of(self.symbol);
                let (va, ja) = self.vector(c, self.a(), &e);
                let rbt = c.world_cached(self.b()).rotation.inverse().to_rotation_matrix();
                let jb = cross_cols(&jac_w(c, self.b()), &va);
                (
                    (rbt * va).as_slice().to_vec(),
                    rot_times(rbt.matrix(), &(ja - jb)),
                )
            }
            F::ScalarProductXX
            | F::ScalarProductXY
            | F::ScalarProductXZ
            | F::ScalarProductYX
            | F::ScalarProductYY
            | F::ScalarProductYZ
            | F::ScalarProductZZ => {
                let (ea, eb) = match self.symbol {
                    F::ScalarProductXX => (Vector3::x(), Vector3::x()),
                    F::ScalarProductXY => (Vector3::x(), Vector3::y()),
                    F::ScalarProductXZ => (Vector3::x(), Vector3::z()),
                    F::ScalarProductYX => (Vector3::y(), Vector3::x()),
                    F::ScalarProductYY => (Vector3::y(), Vector3::y()),
                    F::ScalarProductYZ => (Vector3::y(), Vector3::z()),
                    _ => (Vector3::z(), Vector3::z()),
                };
                let (va, ja) = self.vector(c, self.a(), &ea);
                let (vb, jb) = self.vector(c, self.b(), &eb);
                let j = vb.transpose() * ja + va.transpose() * jb;
                (
                    vec![va.dot(&vb)],
                    DMatrix::from_row_slice(1, j.ncols(), j.as_slice()),
                )
            }
            F::GazeAt => {
                let (y, j) = self.position_rel(c);
                (y[..2].to_vec(), j.rows(0, 2).into_owned())
            }
            other => return Err(KinError::Unsupported(format!("{other:?} is not a pose feature"))),
        })
    }
}

impl Feature for PoseFeature {
    fn name(&self, c: &Config) -> String {
        format!("F_{:?}[{}]", self.symbol, names(c, &self.frames))
    }
    fn dim(&self, _c: &Config) -> usize {
        use FeatureSymbol as F;
        match self.symbol {
            F::Quaternion | F::QuaternionDiff | F::QuaternionRel => 4,
            F::Pose | F::PoseDiff | F::PoseRel => 7,
            F::GazeAt => 2,
            F::ScalarProductXX
            | F::ScalarProductXY
            | F::ScalarProductXZ
            | F::ScalarProductYX
            | F::ScalarProductYY
            | F::ScalarProductYZ
            | F::ScalarProductZZ => 1,
            _ => 3,
        }
    }
    fn eval(&self, c: &Config, y: &mut [f64], j: &mut DMatrix<f64>) -> Result<()> {
        if self.symbol == FeatureSymbol::Position {
            // The hot path (IK targets): no intermediate allocation beyond the Jacobian.
            let pa = c.world_cached(self.a()).translation.vector;
            y[..3].copy_from_slice(pa.as_slice());
            c.jacobian_into(self.a(), &pa, Some(j), None);
            return Ok(());
        }
        let (v, jv) = self.compute(c)?;
        put(y, j, 0, &v, &jv);
        Ok(())
    }
    fn quaternion_rows(&self) -> Option<std::ops::Range<usize>> {
        use FeatureSymbol as F;
        match self.symbol {
            F::Quaternion | F::QuaternionRel => Some(0..4),
            F::Pose | F::PoseRel => Some(3..7),
            _ => None,
        }
    }
    fn flips_to_target(&self) -> bool {
        matches!(
            self.symbol,
            FeatureSymbol::Quaternion | FeatureSymbol::QuaternionRel
        )
    }
    fn frames(&self) -> &[FrameId] {
        &self.frames
    }
}

/// `qItself` / `jointState`: the coordinates of all (or the listed) joints.
#[derive(Debug, Clone)]
pub struct JointStateFeature {
    frames: Vec<FrameId>,
}

impl JointStateFeature {
    /// (frame, first column or None for inactive joints, dim) of every selected joint.
    fn joints(&self, c: &Config) -> Vec<(usize, Option<usize>, usize)> {
        let list: Vec<usize> = if self.frames.is_empty() {
            c.layout().active_with_mimics.clone()
        } else {
            self.frames.iter().map(|f| f.0).collect()
        };
        list.into_iter()
            .filter_map(|i| {
                let d = c.frames().get(i)?.joint.as_ref()?.dim();
                Some((i, c.layout().q_index.get(i).copied().flatten(), d))
            })
            .collect()
    }
}

impl Feature for JointStateFeature {
    fn name(&self, c: &Config) -> String {
        format!("F_qItself[#{}]", self.dim(c))
    }
    fn dim(&self, c: &Config) -> usize {
        self.joints(c).iter().map(|(_, _, d)| d).sum()
    }
    fn eval(&self, c: &Config, y: &mut [f64], j: &mut DMatrix<f64>) -> Result<()> {
        let mut row = 0;
        for (i, col, d) in self.joints(c) {
            let q = c.frame_joint_state(FrameId(i));
            let scale =
                c.frames()[i]
                    .joint
                    .as_ref()
                    .map_or(1.0, |jt| if jt.mimic.is_some() { jt.scale } else { 1.0 });
            for k in 0..d {
                if let Some(v) = y.get_mut(row + k) {
                    *v = q.get(k).copied().unwrap_or(0.0) * scale;
                }
                if let Some(col) = col {
                    if row + k < j.nrows() && col + k < j.ncols() {
                        j[(row + k, col + k)] = scale;
                    }
                }
            }
            row += d;
        }
        Ok(())
    }
    fn frames(&self) -> &[FrameId] {
        &self.frames
    }
}

/// `jointLimits`: (lo − q, q − hi) per limited dof.
#[derive(Debug, Clone)]
pub struct JointLimitsFeature;

/// Per limited dof: (q column, limits, joint scale).
type LimitedDof = (usize, Option<(f64, f64)>, f64);

impl JointLimitsFeature {
    fn dofs(c: &Config) -> Vec<LimitedDof> {
        let mut out = Vec::new();
        for &i in &c.layout().active {
            let Some(jt) = &c.frames()[i].joint else { continue };
            if jt.limits.is_empty() {
                continue;
            }
            let col = c.layout().q_index[i].unwrap_or(0);
            let q = c.frame_joint_state(FrameId(i));
            for k in 0..jt.dim() {
                out.push((
                    col + k,
                    jt.limit(k).filter(|(l, h)| l <= h),
                    q.get(k).copied().unwrap_or(0.0),
                ));
            }
        }
        out
    }
}

impl Feature for JointLimitsFeature {
    fn name(&self, _c: &Config) -> String {
        "F_qLimits".into()
    }
    fn dim(&self, c: &Config) -> usize {
        2 * Self::dofs(c).len()
    }
    fn eval(&self, c: &Config, y: &mut [f64], j: &mut DMatrix<f64>) -> Result<()> {
        for (k, (col, lim, q)) in Self::dofs(c).into_iter().enumerate() {
            if let Some((lo, hi)) = lim {
                y[2 * k] = lo - q;
                y[2 * k + 1] = q - hi;
                if col < j.ncols() {
                    j[(2 * k, col)] = -1.0;
                    j[(2 * k + 1, col)] = 1.0;
                }
            }
        }
        Ok(())
    }
    fn frames(&self) -> &[FrameId] {
        &[]
    }
}

/// `qQuaternionNorms`: ‖q_rot‖² − 1 per active quaternion joint.
#[derive(Debug, Clone)]
pub struct QuaternionNormsFeature;

impl QuaternionNormsFeature {
    fn joints(c: &Config) -> Vec<(usize, usize)> {
        c.layout()
            .active
            .iter()
            .filter_map(|&i| {
                // RAI counts quatBall and free joints only (verified on 0.4.2).
                let kind = &c.frames()[i].joint.as_ref()?.kind;
                if !matches!(kind, crate::JointType::QuatBall | crate::JointType::Free) {
                    return None;
                }
                Some((i, kind.quaternion_offset()?))
            })
            .collect()
    }
}

impl Feature for QuaternionNormsFeature {
    fn name(&self, _c: &Config) -> String {
        "F_qQuaternionNorms".into()
    }
    fn dim(&self, c: &Config) -> usize {
        Self::joints(c).len()
    }
    fn eval(&self, c: &Config, y: &mut [f64], j: &mut DMatrix<f64>) -> Result<()> {
        for (r, (i, off)) in Self::joints(c).into_iter().enumerate() {
            let q = c.frame_joint_state(FrameId(i));
            let col = c.layout().q_index[i].unwrap_or(0) + off;
            let quat = q.get(off..off + 4).unwrap_or(&[1.0, 0.0, 0.0, 0.0]);
            y[r] = quat.iter().map(|v| v * v).sum::<f64>() - 1.0;
            for (k, v) in quat.iter().enumerate() {
                if col + k < j.ncols() {
                    j[(r, col + k)] = 2.0 * v;
                }
            }
        }
        Ok(())
    }
    fn frames(&self) -> &[FrameId] {
        &[]
    }
}

/// `insideBox` and `aboveBox`: the position of A relative to the ssBox B against its extents.
#[derive(Debug, Clone)]
pub struct BoxFeature {
    above: bool,
    frames: Vec<FrameId>,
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
            .filter(|s| s.kind == crate::ShapeType::SsBox && s.size.len() >= 4);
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

/// The pair-collision family on two frames: negDistance, vector, normal, witness points.
#[derive(Debug, Clone)]
pub struct PairFeature {
    symbol: FeatureSymbol,
    frames: Vec<FrameId>,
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
                c.jacobian_dot_into(a, &q.p1.coords, &n, -1.0, &mut row);
                c.jacobian_dot_into(b, &q.p2.coords, &n, 1.0, &mut row);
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
    frames: Vec<FrameId>,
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

/// `angularVel` (order 1) and `linangVel`: velocities across two configurations.
#[derive(Debug, Clone)]
pub struct VelocityFeature {
    linear_too: bool,
    frames: Vec<FrameId>,
}

impl Feature for VelocityFeature {
    fn name(&self, c: &Config) -> String {
        format!(
            "F_{}[{}]",
            if self.linear_too {
                "LinAngVel"
            } else {
                "AngularVel"
            },
            names(c, &self.frames)
        )
    }
    fn dim(&self, _c: &Config) -> usize {
        if self.linear_too {
            6
        } else {
            3
        }
    }
    fn eval(&self, _c: &Config, _y: &mut [f64], _j: &mut DMatrix<f64>) -> Result<()> {
        Err(KinError::Unsupported(format!(
            "{} is a velocity: it needs order 1 in KOMO (it has no value on one configuration)",
            if self.linear_too {
                "linangVel"
            } else {
                "angularVel"
            }
        )))
    }
    fn min_order(&self) -> usize {
        1
    }
    fn eval_tuple(
        &self,
        cs: &[&Config],
        tau: f64,
        y: &mut [f64],
        js: &mut [DMatrix<f64>],
    ) -> Option<Result<()>> {
        let (Some(prev), Some(cur)) = (cs.len().checked_sub(2).and_then(|i| cs.get(i)), cs.last()) else {
            return Some(Err(KinError::Unsupported(
                "a velocity needs two configurations".into(),
            )));
        };
        let a = self.frames[0];
        let q0 = quat_of(prev, a);
        let mut q1 = quat_of(cur, a);
        let mut flip = 1.0;
        if q0.coords.dot(&q1.coords) < 0.0 {
            q1 = -q1;
            flip = -1.0;
        }
        // w = 2·vec((q1 − q0) ⊗ conj(q0)) / τ
        let w = (q1 - q0) * q0.conjugate() * (2.0 / tau);
        let off = if self.linear_too { 3 } else { 0 };
        y[off] = w.i;
        y[off + 1] = w.j;
        y[off + 2] = w.k;
        let nb = js.len();
        // d/dq1: 2/τ·vec(dq1 ⊗ conj(q0)); d/dq0: 2/τ·vec(−dq0 ⊗ conj(q0) + (q1 − q0) ⊗ conj(dq0)).
        let jq1 = jac_quat(&jac_w(cur, a), &quat_of(cur, a)) * flip;
        let jq0 = jac_quat(&jac_w(prev, a), &q0);
        if let Some(j1) = js.get_mut(nb - 1) {
            for i in 0..jq1.ncols().min(j1.ncols()) {
                let d = Quaternion::new(jq1[(0, i)], jq1[(1, i)], jq1[(2, i)], jq1[(3, i)])
                    * q0.conjugate()
                    * (2.0 / tau);
                j1[(off, i)] += d.i;
                j1[(off + 1, i)] += d.j;
                j1[(off + 2, i)] += d.k;
            }
        }
        if nb >= 2 {
            if let Some(j0) = js.get_mut(nb - 2) {
                for i in 0..jq0.ncols().min(j0.ncols()) {
                    let dq0 = Quaternion::new(jq0[(0, i)], jq0[(1, i)], jq0[(2, i)], jq0[(3, i)]);
                    let d = (-dq0 * q0.conjugate() + (q1 - q0) * dq0.conjugate()) * (2.0 / tau);
                    j0[(off, i)] += d.i;
                    j0[(off + 1, i)] += d.j;
                    j0[(off + 2, i)] += d.k;
                }
            }
        }
        if self.linear_too {
            let p1 = cur.world_cached(a).translation.vector;
            let p0 = prev.world_cached(a).translation.vector;
            let v = (p1 - p0) / tau;
            y[..3].copy_from_slice(v.as_slice());
            if let Some(j1) = js.get_mut(nb - 1) {
                let jp = jac_p(cur, a, &p1) / tau;
                let cols = jp.ncols().min(j1.ncols());
                let mut blk = j1.view_mut((0, 0), (3, cols));
                blk += jp.view((0, 0), (3, cols));
            }
            if nb >= 2 {
                if let Some(j0) = js.get_mut(nb - 2) {
                    let jp = jac_p(prev, a, &p0) / tau;
                    let cols = jp.ncols().min(j0.ncols());
                    let mut blk = j0.view_mut((0, 0), (3, cols));
                    blk -= jp.view((0, 0), (3, cols));
                }
            }
        }
        Some(Ok(()))
    }
    fn frames(&self) -> &[FrameId] {
        &self.frames
    }
}

/// The catalog: a feature object for an `FS` value and a frame list.
///
/// # Errors
/// An unknown symbol, the wrong number of frames, or a feature RAI itself does not
/// provide (standingAbove, the obsolete and the force features).
pub fn make_feature(symbol: i32, frames: Vec<FrameId>) -> Result<Box<dyn Feature>> {
    use FeatureSymbol as F;
    let fs = FeatureSymbol::from_value(symbol)
        .ok_or_else(|| KinError::Unsupported(format!("unknown feature symbol {symbol}")))?;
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
            return Err(KinError::Unsupported(format!(
                "{fs:?} is not provided by robotic_rs (a rarely used velocity-alignment feature)"
            )))
        }
        other => {
            return Err(KinError::Unsupported(format!(
                "{other:?} needs RAI's force-exchange model, which robotic_rs does not provide"
            )))
        }
    })
}

/// A feature's value and Jacobian after `target` and `scale`, as `Config.eval` returns them.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The value y.
    pub y: Vec<f64>,
    /// ∂y/∂q, `y.len() × n`.
    pub j: DMatrix<f64>,
}

/// A scale as `Config.eval` and KOMO take it: none, one number, a vector, or a matrix.
#[derive(Debug, Clone, PartialEq)]
pub enum Scale {
    /// No scaling.
    None,
    /// Every entry times the number.
    Scalar(f64),
    /// Entry-wise.
    Vector(Vec<f64>),
    /// `y ← S y` with S `rows × d` (row-major data).
    Matrix {
        /// Rows of S (the output dimension).
        rows: usize,
        /// Row-major entries.
        data: Vec<f64>,
    },
}

/// Applies target (first) and scale (second) to a value and Jacobian.
///
/// # Errors
/// A target or scale whose length does not match the feature's dimension.
pub fn apply_target_scale(
    feature: &dyn Feature,
    mut y: Vec<f64>,
    mut j: DMatrix<f64>,
    target: &[f64],
    scale: &Scale,
) -> Result<Evaluation> {
    let d = y.len();
    if !target.is_empty() {
        if target.len() != 1 && target.len() != d {
            return Err(KinError::Shape {
                what: "target".into(),
                expected: format!("1 or {d} values"),
                given: target.len(),
            });
        }
        if feature.flips_to_target() && target.len() == d {
            let dot: f64 = y.iter().zip(target).map(|(a, b)| a * b).sum();
            if dot < 0.0 {
                y.iter_mut().for_each(|v| *v = -*v);
                j.neg_mut();
            }
        }
        for (k, v) in y.iter_mut().enumerate() {
            *v -= if target.len() == 1 { target[0] } else { target[k] };
        }
    }
    match scale {
        Scale::None => {}
        Scale::Scalar(s) => {
            y.iter_mut().for_each(|v| *v *= s);
            j *= *s;
        }
        Scale::Vector(s) => {
            if s.len() == 1 {
                y.iter_mut().for_each(|v| *v *= s[0]);
                j *= s[0];
            } else if s.len() == d {
                for (k, v) in y.iter_mut().enumerate() {
                    *v *= s[k];
                    let mut r = j.row_mut(k);
                    r *= s[k];
                }
            } else {
                return Err(KinError::Shape {
                    what: "scale".into(),
                    expected: format!("1 or {d} values (or an m × {d} matrix)"),
                    given: s.len(),
                });
            }
        }
        Scale::Matrix { rows, data } => {
            if *rows == 0 || data.len() != rows * d {
                return Err(KinError::Shape {
                    what: "scale matrix".into(),
                    expected: format!("m × {d}"),
                    given: data.len(),
                });
            }
            let s = DMatrix::from_row_slice(*rows, d, data);
            let yv = nalgebra::DVector::from_vec(y);
            y = (&s * yv).as_slice().to_vec();
            j = s * j;
        }
    }
    Ok(Evaluation { y, j })
}

/// Evaluates a feature on the configuration (order 0), refreshing kinematics and, for
/// collision features, the proxies.
///
/// # Errors
/// As [`make_feature`], [`apply_target_scale`], and order ≥ 1 on a single configuration.
pub fn eval(c: &mut Config, feature: &dyn Feature, target: &[f64], scale: &Scale) -> Result<Evaluation> {
    if feature.needs_collisions() {
        c.ensure_kinematics();
        c.ensure_proxies()?;
    } else {
        // Only the chains of the feature's frames (joint-space features read no poses).
        c.ensure_frames(feature.frames());
    }
    if feature.needs_geometry() {
        for &f in feature.frames() {
            c.collider(f)?;
        }
    }
    let d = feature.dim(c);
    let mut y = vec![0.0; d];
    let mut j = DMatrix::zeros(d, c.joint_dim());
    feature.eval(c, &mut y, &mut j)?;
    apply_target_scale(feature, y, j, target, scale)
}
