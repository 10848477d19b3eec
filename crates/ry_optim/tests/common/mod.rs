//! Test problems with known solutions, shared by the integration tests.

#![allow(dead_code, reason = "each test crate uses a different subset")]
#![allow(clippy::needless_range_loop, reason = "index loops mirror the formulas")]

use ry_optim::{Nlp, ObjectiveType, OptimError, SparseJacobian, SparseMatrix};

use ObjectiveType::{Eq, Ineq, Sos, F};

/// `x -> (phi, dense row-major J)`.
pub(crate) trait Eval: FnMut(&[f64]) -> (Vec<f64>, Vec<f64>) + Send {}
impl<T: FnMut(&[f64]) -> (Vec<f64>, Vec<f64>) + Send> Eval for T {}

/// A problem given by a closure.
pub(crate) struct Closure<E: Eval> {
    pub(crate) n: usize,
    pub(crate) lo: Vec<f64>,
    pub(crate) hi: Vec<f64>,
    pub(crate) types: Vec<ObjectiveType>,
    pub(crate) x0: Vec<f64>,
    pub(crate) eval: E,
    pub(crate) hess: Option<HessFn>,
}

/// Dense row-major f-Hessian.
pub(crate) type HessFn = fn(&[f64]) -> Vec<f64>;

impl<E: Eval> Nlp for Closure<E> {
    fn dimension(&self) -> usize {
        self.n
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (self.lo.clone(), self.hi.clone())
    }
    fn feature_types(&self) -> Vec<ObjectiveType> {
        self.types.clone()
    }
    fn evaluate(
        &mut self,
        x: &[f64],
        phi: &mut Vec<f64>,
        jac: &mut SparseJacobian,
    ) -> Result<(), OptimError> {
        let (p, j) = (self.eval)(x);
        phi.extend_from_slice(&p);
        jac.push_dense_block(0, 0, self.n, &j);
        Ok(())
    }
    fn initialization(&mut self) -> Vec<f64> {
        self.x0.clone()
    }
    fn f_hessian(&mut self, x: &[f64]) -> Option<SparseMatrix> {
        let h = self.hess?;
        SparseMatrix::from_dense(self.n, self.n, &h(x)).ok()
    }
}

pub(crate) type Boxed = Box<dyn Nlp>;

/// behaviour.md §O4: min (x−1)²+(y−1)² s.t. x+y−1 <= 0, x−y−0.2 = 0, bounds [−2,2]², start (0,0).
/// Optimum (0.6, 0.4), multipliers ineq 1.0, eq −0.2.
pub(crate) fn textbook() -> Boxed {
    Box::new(Closure {
        n: 2,
        lo: vec![-2.0; 2],
        hi: vec![2.0; 2],
        types: vec![Sos, Sos, Ineq, Eq],
        x0: vec![0.0, 0.0],
        eval: |x: &[f64]| {
            (
                vec![x[0] - 1.0, x[1] - 1.0, x[0] + x[1] - 1.0, x[0] - x[1] - 0.2],
                vec![1.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, -1.0],
            )
        },
        hess: None,
    })
}

/// min (x−3)² + (y+1)², 0 <= x, y <= 1 → (1, 0), both at bounds.
pub(crate) fn bound_active() -> Boxed {
    Box::new(Closure {
        n: 2,
        lo: vec![0.0; 2],
        hi: vec![1.0; 2],
        types: vec![Sos, Sos],
        x0: vec![0.5, 0.5],
        eval: |x: &[f64]| (vec![x[0] - 3.0, x[1] + 1.0], vec![1.0, 0.0, 0.0, 1.0]),
        hess: None,
    })
}

/// min x² + y² s.t. x + 2y = 1 → (0.2, 0.4), unbounded ([0, −1] bounds).
pub(crate) fn equality_only() -> Boxed {
    Box::new(Closure {
        n: 2,
        lo: vec![0.0; 2],
        hi: vec![-1.0; 2],
        types: vec![Sos, Sos, Eq],
        x0: vec![3.0, -2.0],
        eval: |x: &[f64]| {
            (
                vec![x[0], x[1], x[0] + 2.0 * x[1] - 1.0],
                vec![1.0, 0.0, 0.0, 1.0, 1.0, 2.0],
            )
        },
        hess: None,
    })
}

/// HS071: min x1 x4 (x1+x2+x3) + x3 s.t. x1x2x3x4 >= 25, Σx² = 40, 1 <= x <= 5,
/// start (1, 5, 5, 1). Optimum (1, 4.74299963, 3.82114998, 1.37940829), f* = 17.0140173.
pub(crate) fn hs071() -> Boxed {
    fn hess(x: &[f64]) -> Vec<f64> {
        let (x1, x2, x3, x4) = (x[0], x[1], x[2], x[3]);
        vec![
            2.0 * x4,
            x4,
            x4,
            2.0 * x1 + x2 + x3,
            x4,
            0.0,
            0.0,
            x1,
            x4,
            0.0,
            0.0,
            x1,
            2.0 * x1 + x2 + x3,
            x1,
            x1,
            0.0,
        ]
    }
    Box::new(Closure {
        n: 4,
        lo: vec![1.0; 4],
        hi: vec![5.0; 4],
        types: vec![F, Ineq, Eq],
        x0: vec![1.0, 5.0, 5.0, 1.0],
        eval: |x: &[f64]| {
            let (x1, x2, x3, x4) = (x[0], x[1], x[2], x[3]);
            let f = x1 * x4 * (x1 + x2 + x3) + x3;
            let g = 25.0 - x1 * x2 * x3 * x4;
            let h = x1 * x1 + x2 * x2 + x3 * x3 + x4 * x4 - 40.0;
            let jf = [
                x4 * (2.0 * x1 + x2 + x3),
                x1 * x4,
                x1 * x4 + 1.0,
                x1 * (x1 + x2 + x3),
            ];
            let jg = [-x2 * x3 * x4, -x1 * x3 * x4, -x1 * x2 * x4, -x1 * x2 * x3];
            let jh = [2.0 * x1, 2.0 * x2, 2.0 * x3, 2.0 * x4];
            (vec![f, g, h], [jf, jg, jh].concat())
        },
        hess: Some(hess),
    })
}

/// Rosenbrock as sos: (10 (y − x²))² + (1 − x)², start (−1.2, 1) → (1, 1).
pub(crate) fn rosenbrock() -> Boxed {
    Box::new(Closure {
        n: 2,
        lo: vec![],
        hi: vec![],
        types: vec![Sos, Sos],
        x0: vec![-1.2, 1.0],
        eval: |x: &[f64]| {
            (
                vec![10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0]],
                vec![-20.0 * x[0], 10.0, -1.0, 0.0],
            )
        },
        hess: None,
    })
}

/// x >= 1 and x <= 0 with cost x²: infeasible.
pub(crate) fn infeasible() -> Boxed {
    Box::new(Closure {
        n: 1,
        lo: vec![-5.0],
        hi: vec![5.0],
        types: vec![Sos, Ineq, Ineq],
        x0: vec![0.3],
        eval: |x: &[f64]| (vec![x[0], 1.0 - x[0], x[0]], vec![1.0, -1.0, 1.0]),
        hess: None,
    })
}

/// Like `accumulatedCollisions`: min (x−2)² + (y−2)² s.t. the penetration
/// `max(0, 1.5 − |p − c|)` of p = (x, y) into the disc around c = (1, 1) is 0 (eq).
/// (2, 2) lies inside the disc, so the optimum is the boundary point c + 1.5 (1, 1)/√2.
pub(crate) fn nonsmooth_collision() -> Boxed {
    Box::new(Closure {
        n: 2,
        lo: vec![-5.0; 2],
        hi: vec![5.0; 2],
        types: vec![Sos, Sos, Eq],
        x0: vec![3.5, 3.0],
        eval: |x: &[f64]| {
            let (dx, dy) = (x[0] - 1.0, x[1] - 1.0);
            let r = (dx * dx + dy * dy).sqrt().max(1e-12);
            let pen = (1.5 - r).max(0.0);
            let j = if pen > 0.0 { [-dx / r, -dy / r] } else { [0.0, 0.0] };
            (
                vec![x[0] - 2.0, x[1] - 2.0, pen],
                vec![1.0, 0.0, 0.0, 1.0, j[0], j[1]],
            )
        },
        hess: None,
    })
}

/// KOMO-like 1-d IK: sos (x − 2) and x → x = 1.
pub(crate) fn one_d() -> Boxed {
    Box::new(Closure {
        n: 1,
        lo: vec![-10.0],
        hi: vec![10.0],
        types: vec![Sos, Sos],
        x0: vec![0.5],
        eval: |x: &[f64]| (vec![x[0] - 2.0, x[0]], vec![1.0, 1.0]),
        hess: None,
    })
}

/// A 7-joint spatial chain (axes z, y, z, y, z, y, z; links of length 0.3 along z).
pub(crate) struct Arm;

impl Arm {
    pub(crate) const N: usize = 7;
    const AXES: [usize; 7] = [2, 1, 2, 1, 2, 1, 2];
    const LINK: f64 = 0.3;

    /// End-effector position and the 3x7 position Jacobian (row-major).
    pub(crate) fn fk(q: &[f64]) -> ([f64; 3], [f64; 21]) {
        let mut rot = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let mut pos = [0.0, 0.0, 0.2];
        let mut origins = [[0.0; 3]; 7];
        let mut axes = [[0.0; 3]; 7];
        for i in 0..Self::N {
            origins[i] = pos;
            let a = Self::AXES[i];
            axes[i] = [rot[0][a], rot[1][a], rot[2][a]];
            let (s, c) = q[i].sin_cos();
            let local = match a {
                2 => [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
                _ => [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]],
            };
            let mut r2 = [[0.0; 3]; 3];
            for r in 0..3 {
                for k in 0..3 {
                    r2[r][k] = (0..3).map(|j| rot[r][j] * local[j][k]).sum();
                }
            }
            rot = r2;
            for r in 0..3 {
                pos[r] += rot[r][2] * Self::LINK;
            }
        }
        let mut jac = [0.0; 21];
        for i in 0..Self::N {
            let (a, o) = (axes[i], origins[i]);
            let d = [pos[0] - o[0], pos[1] - o[1], pos[2] - o[2]];
            let c = [
                a[1] * d[2] - a[2] * d[1],
                a[2] * d[0] - a[0] * d[2],
                a[0] * d[1] - a[1] * d[0],
            ];
            for r in 0..3 {
                jac[r * 7 + i] = c[r];
            }
        }
        (pos, jac)
    }

    pub(crate) fn home() -> Vec<f64> {
        vec![0.0, -0.5, 0.0, -2.0, 0.0, 1.5, 0.0]
    }

    /// A reachable target: the end-effector position at `home + offset`.
    pub(crate) fn target(offset: &[f64; 7]) -> [f64; 3] {
        let q: Vec<f64> = Self::home().iter().zip(offset).map(|(a, b)| a + b).collect();
        Self::fk(&q).0
    }
}

/// Seed-tutorial-like IK on [`Arm`]: sos 0.1·(q − q0), sos 0.1·(q − q_home),
/// eq 10·(p(q) − target), eq `max(0, 0.15 − |p − obstacle|)` (a collision-like term),
/// joint limits ±2.9 (joint 4: [−3, −0.1]).
pub(crate) struct ArmIk {
    pub(crate) target: [f64; 3],
    pub(crate) obstacle: [f64; 3],
    pub(crate) q0: Vec<f64>,
    /// If set, an extra inequality `q[1] - max <= 0`.
    pub(crate) q1_max: Option<f64>,
}

impl ArmIk {
    pub(crate) fn new(target: [f64; 3]) -> Self {
        Self {
            target,
            obstacle: [2.0; 3],
            q0: Arm::home(),
            q1_max: None,
        }
    }
}

impl Nlp for ArmIk {
    fn dimension(&self) -> usize {
        Arm::N
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let mut lo = vec![-2.9; 7];
        let mut hi = vec![2.9; 7];
        lo[3] = -3.0;
        hi[3] = -0.1;
        (lo, hi)
    }
    fn feature_types(&self) -> Vec<ObjectiveType> {
        let mut t = vec![Sos; 14];
        t.extend([Eq; 4]);
        if self.q1_max.is_some() {
            t.push(Ineq);
        }
        t
    }
    fn evaluate(
        &mut self,
        q: &[f64],
        phi: &mut Vec<f64>,
        jac: &mut SparseJacobian,
    ) -> Result<(), OptimError> {
        let home = Arm::home();
        for i in 0..7 {
            phi.push(0.1 * (q[i] - self.q0[i]));
            jac.push(i, i, 0.1);
        }
        for i in 0..7 {
            phi.push(0.1 * (q[i] - home[i]));
            jac.push(7 + i, i, 0.1);
        }
        let (p, j) = Arm::fk(q);
        for r in 0..3 {
            phi.push(10.0 * (p[r] - self.target[r]));
            for c in 0..7 {
                jac.push(14 + r, c, 10.0 * j[r * 7 + c]);
            }
        }
        let d = [
            p[0] - self.obstacle[0],
            p[1] - self.obstacle[1],
            p[2] - self.obstacle[2],
        ];
        let dist = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt().max(1e-12);
        let pen = (0.15 - dist).max(0.0);
        phi.push(pen);
        if pen > 0.0 {
            for c in 0..7 {
                let g: f64 = (0..3).map(|r| -d[r] / dist * j[r * 7 + c]).sum();
                jac.push(17, c, g);
            }
        }
        if let Some(m) = self.q1_max {
            phi.push(q[1] - m);
            jac.push(18, 1, 1.0);
        }
        Ok(())
    }
    fn initialization(&mut self) -> Vec<f64> {
        self.q0.clone()
    }
}

/// KOMO-like path on [`Arm`]: T slices × 7 dofs, prefix = 2 copies of `q_start`;
/// sos control costs order 0 (scale 0.1, to home) and order 2 (scale 1, τ = 0.1·... as
/// KOMO: Δ²q/τ²·√τ), eq waypoints 10·(p(q_t) − w_k) at slices `T/4·k − 1`, eq final
/// velocity (q_T−1 − q_T−2)/τ = 0.
pub(crate) struct ArmPath {
    pub(crate) t: usize,
    pub(crate) q_start: Vec<f64>,
    pub(crate) waypoints: Vec<[f64; 3]>,
    pub(crate) tau: f64,
}

impl ArmPath {
    pub(crate) fn new(t: usize) -> Self {
        Self {
            t,
            q_start: Arm::home(),
            waypoints: vec![
                Arm::target(&[0.3, 0.2, 0.0, 0.3, 0.0, -0.2, 0.0]),
                Arm::target(&[0.5, 0.3, 0.2, 0.5, -0.2, -0.3, 0.0]),
                Arm::target(&[0.2, 0.1, 0.3, 0.2, -0.3, 0.0, 0.0]),
                Arm::target(&[-0.2, -0.1, 0.1, -0.1, 0.0, 0.2, 0.0]),
            ],
            tau: 0.1,
        }
    }
    fn waypoint_slices(&self) -> Vec<usize> {
        let k = self.waypoints.len();
        (1..=k).map(|i| (self.t * i) / k - 1).collect()
    }
}

impl Nlp for ArmPath {
    fn dimension(&self) -> usize {
        self.t * 7
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![-2.9; self.t * 7], vec![2.9; self.t * 7])
    }
    fn feature_types(&self) -> Vec<ObjectiveType> {
        let mut ty = vec![Sos; self.t * 7 * 2];
        ty.extend(vec![Eq; self.waypoints.len() * 3 + 7]);
        ty
    }
    fn evaluate(
        &mut self,
        x: &[f64],
        phi: &mut Vec<f64>,
        jac: &mut SparseJacobian,
    ) -> Result<(), OptimError> {
        let (t, n) = (self.t, 7);
        let home = Arm::home();
        let q = |s: isize| -> &[f64] {
            if s < 0 {
                &self.q_start
            } else {
                let s = s as usize;
                &x[s * n..(s + 1) * n]
            }
        };
        let mut row = 0;
        for s in 0..t {
            for i in 0..n {
                phi.push(0.1 * (q(s as isize)[i] - home[i]));
                jac.push(row, s * n + i, 0.1);
                row += 1;
            }
        }
        let c = self.tau.sqrt() / (self.tau * self.tau);
        for s in 0..t as isize {
            for i in 0..n {
                let v = q(s)[i] - 2.0 * q(s - 1)[i] + q(s - 2)[i];
                phi.push(c * v);
                for (k, w) in [(0, 1.0), (1, -2.0), (2, 1.0)] {
                    let ss = s - k;
                    if ss >= 0 {
                        jac.push(row, ss as usize * n + i, c * w);
                    }
                }
                row += 1;
            }
        }
        for (w, &s) in self.waypoints.iter().zip(&self.waypoint_slices()) {
            let (p, j) = Arm::fk(q(s as isize));
            for r in 0..3 {
                phi.push(10.0 * (p[r] - w[r]));
                for cc in 0..n {
                    jac.push(row, s * n + cc, 10.0 * j[r * 7 + cc]);
                }
                row += 1;
            }
        }
        let s = t as isize - 1;
        for i in 0..n {
            phi.push((q(s)[i] - q(s - 1)[i]) / self.tau);
            jac.push(row, s as usize * n + i, 1.0 / self.tau);
            if s >= 1 {
                jac.push(row, (s as usize - 1) * n + i, -1.0 / self.tau);
            }
            row += 1;
        }
        Ok(())
    }
    fn initialization(&mut self) -> Vec<f64> {
        let mut x = Vec::new();
        for _ in 0..self.t {
            x.extend_from_slice(&self.q_start);
        }
        x
    }
}
