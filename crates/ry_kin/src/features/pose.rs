//! The pose family ([`PoseFeature`]): positions, quaternions, axis vectors, scalar
//! products and gaze, absolute, as differences and relative to a second frame.

use super::common::{cross_cols, jac_p, jac_pw, jac_quat, jac_w, names, put, q4, quat_of, rot_times};
use super::{Feature, FeatureSymbol};
use crate::config::{Config, FrameId};
use crate::{KinError, Result};
use nalgebra::{DMatrix, Quaternion, Vector3};

/// Pose-type features: position, quaternion, vectors, scalar products, gaze.
#[derive(Debug, Clone)]
pub struct PoseFeature {
    pub(super) symbol: FeatureSymbol,
    pub(super) frames: Vec<FrameId>,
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

    pub(super) fn position_rel(&self, c: &Config) -> (Vec<f64>, DMatrix<f64>) {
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
