//! Evaluating φ and its sparse Jacobian over the slices.

use super::{ControlRow, Komo, Objective, ObjectiveKind, Result};
use crate::KomoError;
use nalgebra::DMatrix;
use ry_kin::features::{apply_target_scale, Feature, Scale};
use ry_kin::{Config, FrameId};
use ry_optim::SparseJacobian;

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
        dofs: &[ControlRow],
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
            for (
                r,
                &ControlRow {
                    column: col,
                    weight: h,
                    q0,
                },
            ) in dofs.iter().enumerate()
            {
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
            for (
                r,
                &ControlRow {
                    column: col,
                    weight: h,
                    ..
                },
            ) in dofs.iter().enumerate()
            {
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
}
