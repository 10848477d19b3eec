//! The structured secant estimate of the curvature Gauss-Newton misses.

use super::state::BLOCK_MAX;
use crate::linalg::{dot, Csr};

/// One dense block of the secant estimate, over the variables `vars` (sorted).
pub(super) struct Block {
    pub(super) vars: Vec<usize>,
    pub(super) s: Vec<f64>,
}

/// Structured secant estimate `S ≈ ∇²L − B_GN` of the curvature Gauss-Newton misses
/// (NL2SOL-style: PSB updates with Dennis-Welsch sizing). `S` is block diagonal over the
/// connected groups of variables that constraint features couple (a KOMO waypoint
/// constraint couples the dofs of one slice), since multipliers times constraint
/// curvature live there; blocks larger than [`BLOCK_MAX`] variables get none.
#[derive(Default)]
pub(super) struct BlockSecant {
    pub(super) blocks: Vec<Block>,
    pub(super) pending: Option<(Vec<f64>, Vec<f64>)>,
}

impl BlockSecant {
    /// Recomputes the blocks from the constraint rows' sparsity; blocks whose variable
    /// set is unchanged keep their estimate.
    pub(super) fn sync_blocks(&mut self, jac: &Csr, rows: &[usize], n: usize) {
        let mut parent: Vec<usize> = (0..n).collect();
        fn root(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        let mut used = vec![false; n];
        for &r in rows {
            let (idx, _) = jac.row(r);
            if let Some(&first) = idx.first() {
                used[first] = true;
                for &c in &idx[1..] {
                    used[c] = true;
                    let (a, b) = (root(&mut parent, first), root(&mut parent, c));
                    if a != b {
                        parent[a.max(b)] = a.min(b);
                    }
                }
            }
        }
        let mut groups: Vec<Vec<usize>> = vec![Vec::new(); n];
        for (i, &u) in used.iter().enumerate() {
            if u {
                let r = root(&mut parent, i);
                groups[r].push(i);
            }
        }
        let mut old = std::mem::take(&mut self.blocks);
        for vars in groups
            .into_iter()
            .filter(|g| !g.is_empty() && g.len() <= BLOCK_MAX)
        {
            let b = vars.len();
            let s = match old.iter().position(|o| o.vars == vars) {
                Some(k) => old.swap_remove(k).s,
                None => vec![0.0; b * b],
            };
            self.blocks.push(Block { vars, s });
        }
    }

    pub(super) fn is_zero(&self) -> bool {
        self.blocks.iter().all(|b| b.s.iter().all(|&v| v == 0.0))
    }

    pub(super) fn reset(&mut self) {
        for b in &mut self.blocks {
            b.s.iter_mut().for_each(|v| *v = 0.0);
        }
    }

    /// The upper triangle of `S + H_f` as one CSR row per column (the layout
    /// [`SymUpper::assign_gauss_newton`](crate::linalg::SymUpper::assign_gauss_newton) takes), or `None` if both are zero.
    pub(super) fn with_f_hessian(&self, n: usize, f_hess: Option<&Csr>) -> Option<Csr> {
        let mut trip = Vec::new();
        if let Some(h) = f_hess {
            for j in 0..h.rows {
                let (idx, val) = h.row(j);
                trip.extend(idx.iter().zip(val).map(|(&i, &v)| (j, i, v)));
            }
        }
        for blk in &self.blocks {
            let b = blk.vars.len();
            for (q, &j) in blk.vars.iter().enumerate() {
                for (p, &i) in blk.vars.iter().enumerate().take(q + 1) {
                    let v = blk.s[p * b + q];
                    if v != 0.0 {
                        trip.push((j, i, v));
                    }
                }
            }
        }
        if trip.is_empty() {
            return None;
        }
        let mut csr = Csr::default();
        csr.assign_triplets("secant", n, n, &trip).ok()?;
        Some(csr)
    }

    pub(super) fn update(&mut self, s: &[f64], y: &[f64]) {
        for blk in &mut self.blocks {
            let sb: Vec<f64> = blk.vars.iter().map(|&i| s[i]).collect();
            let yb: Vec<f64> = blk.vars.iter().map(|&i| y[i]).collect();
            psb_update(&mut blk.s, &sb, &yb);
        }
    }
}

/// PSB update of the dense symmetric `m` (`n x n`) towards `m s = y`, after shrinking
/// `m` when the observed curvature along `s` is smaller than it predicts.
pub(super) fn psb_update(m: &mut [f64], s: &[f64], y: &[f64]) {
    let n = s.len();
    let ss = dot(s, s);
    if ss <= 1e-24 || !y.iter().all(|v| v.is_finite()) {
        return;
    }
    let mut ms = vec![0.0; n];
    for (i, v) in ms.iter_mut().enumerate() {
        *v = dot(&m[i * n..(i + 1) * n], s);
    }
    let sms = dot(s, &ms);
    if sms != 0.0 {
        let tau = (dot(s, y).abs() / sms.abs()).min(1.0);
        m.iter_mut().for_each(|v| *v *= tau);
        ms.iter_mut().for_each(|v| *v *= tau);
    }
    let r: Vec<f64> = y.iter().zip(&ms).map(|(a, b)| a - b).collect();
    let rs = dot(&r, s);
    for i in 0..n {
        for j in 0..n {
            m[i * n + j] += (r[i] * s[j] + s[i] * r[j]) / ss - rs * s[i] * s[j] / (ss * ss);
        }
    }
}
