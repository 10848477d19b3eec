//! Sparse and small dense linear algebra used by the solvers:
//! [`Csr`] (Jacobians in compressed rows), [`SymUpper`] (upper triangle of
//! `Σ w_r J_rᵀ J_r + H + diag` in compressed columns, the layout Clarabel takes for `P`)
//! and [`Skyline`] (envelope Cholesky, dense when the envelope is full; banded KOMO
//! Hessians factor in `O(n b²)`).

use crate::OptimError;

/// Compressed sparse rows; column indices sorted and unique within each row.
#[derive(Clone, Debug, Default)]
pub(crate) struct Csr {
    pub(crate) rows: usize,
    pub(crate) cols: usize,
    pub(crate) ptr: Vec<usize>,
    pub(crate) idx: Vec<usize>,
    pub(crate) val: Vec<f64>,
    scratch: Vec<(usize, f64)>,
}

impl Csr {
    /// Rebuilds `self` from triplets (duplicates summed), reusing the buffers.
    pub(crate) fn assign_triplets(
        &mut self,
        what: &'static str,
        rows: usize,
        cols: usize,
        triplets: &[(usize, usize, f64)],
    ) -> Result<(), OptimError> {
        self.rows = rows;
        self.cols = cols;
        self.ptr.clear();
        self.ptr.resize(rows + 1, 0);
        for &(r, c, _) in triplets {
            if r >= rows || c >= cols {
                return Err(OptimError::SparseIndex {
                    what,
                    row: r,
                    col: c,
                    rows,
                    cols,
                });
            }
            self.ptr[r + 1] += 1;
        }
        for r in 0..rows {
            self.ptr[r + 1] += self.ptr[r];
        }
        self.scratch.clear();
        self.scratch.resize(triplets.len(), (0, 0.0));
        // `fill` walks each row's write position; afterwards fill[r] == ptr[r + 1].
        let mut fill: Vec<usize> = self.ptr[..rows].to_vec();
        for &(r, c, v) in triplets {
            let pos = fill[r];
            self.scratch[pos] = (c, v);
            fill[r] += 1;
        }
        self.idx.clear();
        self.val.clear();
        let mut out_ptr = 0;
        for r in 0..rows {
            let (a, b) = (self.ptr[r], self.ptr[r + 1]);
            let row = &mut self.scratch[a..b];
            if row.len() > 1 {
                row.sort_unstable_by_key(|e| e.0);
            }
            self.ptr[r] = out_ptr;
            let mut last: Option<usize> = None;
            for &(c, v) in row.iter() {
                if last == Some(c) {
                    if let Some(x) = self.val.last_mut() {
                        *x += v;
                    }
                } else {
                    self.idx.push(c);
                    self.val.push(v);
                    last = Some(c);
                }
            }
            out_ptr = self.idx.len();
        }
        self.ptr[rows] = out_ptr;
        Ok(())
    }

    /// Empties the matrix, keeping its buffers; rows are then appended with
    /// [`push_entry`](Self::push_entry) and [`end_row`](Self::end_row).
    pub(crate) fn clear_rows(&mut self, cols: usize) {
        self.rows = 0;
        self.cols = cols;
        self.ptr.clear();
        self.ptr.push(0);
        self.idx.clear();
        self.val.clear();
    }

    /// Appends an entry to the row being built (columns must increase).
    pub(crate) fn push_entry(&mut self, col: usize, v: f64) {
        self.idx.push(col);
        self.val.push(v);
    }

    /// Closes the row being built.
    pub(crate) fn end_row(&mut self) {
        self.ptr.push(self.idx.len());
        self.rows += 1;
    }

    /// Column indices and values of row `r`.
    pub(crate) fn row(&self, r: usize) -> (&[usize], &[f64]) {
        let (a, b) = (self.ptr[r], self.ptr[r + 1]);
        (&self.idx[a..b], &self.val[a..b])
    }

    /// `J_r · v`.
    pub(crate) fn row_dot(&self, r: usize, v: &[f64]) -> f64 {
        let (idx, val) = self.row(r);
        idx.iter().zip(val).map(|(&c, &a)| a * v[c]).sum()
    }

    /// `out += Σ_r coeff_r J_r` (that is `Jᵀ coeff`).
    pub(crate) fn add_transpose_times(&self, coeff: &[f64], out: &mut [f64]) {
        for (r, &w) in coeff.iter().enumerate().take(self.rows) {
            if w != 0.0 {
                let (idx, val) = self.row(r);
                for (&c, &a) in idx.iter().zip(val) {
                    out[c] += w * a;
                }
            }
        }
    }

    /// True if any stored value is not finite.
    pub(crate) fn first_non_finite(&self) -> Option<usize> {
        self.val.iter().position(|v| !v.is_finite())
    }

    /// The transpose as CSR (that is, `self` in compressed columns).
    pub(crate) fn transpose_into(&self, out: &mut Csr) {
        out.rows = self.cols;
        out.cols = self.rows;
        out.ptr.clear();
        out.ptr.resize(self.cols + 1, 0);
        for &c in &self.idx {
            out.ptr[c + 1] += 1;
        }
        for c in 0..self.cols {
            out.ptr[c + 1] += out.ptr[c];
        }
        out.idx.clear();
        out.idx.resize(self.idx.len(), 0);
        out.val.clear();
        out.val.resize(self.idx.len(), 0.0);
        let mut fill: Vec<usize> = out.ptr[..self.cols].to_vec();
        for r in 0..self.rows {
            let (idx, val) = self.row(r);
            for (&c, &v) in idx.iter().zip(val) {
                let pos = fill[c];
                out.idx[pos] = r;
                out.val[pos] = v;
                fill[c] += 1;
            }
        }
    }
}

/// Upper triangle of a symmetric `n x n` matrix in compressed columns (row indices
/// sorted, diagonal always stored).
#[derive(Clone, Debug, Default)]
pub(crate) struct SymUpper {
    pub(crate) n: usize,
    pub(crate) colptr: Vec<usize>,
    pub(crate) rowidx: Vec<usize>,
    pub(crate) val: Vec<f64>,
    acc: Vec<f64>,
    mark: Vec<usize>,
    pattern: Vec<usize>,
}

impl SymUpper {
    /// Two matrices on one pattern: `self = Σ_r a_r J_rᵀ J_r + H` and the returned values
    /// of `Σ_r b_r J_rᵀ J_r + diag(diag_b)` (in the order of `self.val`).
    pub(crate) fn assign_split(
        &mut self,
        jac: &Csr,
        jt: &Csr,
        a: &[f64],
        b: &[f64],
        h_by_col: Option<&Csr>,
        diag_b: &[f64],
    ) -> Vec<f64> {
        let n = jac.cols;
        self.n = n;
        self.colptr.clear();
        self.colptr.push(0);
        self.rowidx.clear();
        self.val.clear();
        let mut val_b = Vec::new();
        self.acc.clear();
        self.acc.resize(n, 0.0);
        let mut acc_b = vec![0.0; n];
        self.mark.clear();
        self.mark.resize(n, usize::MAX);
        for j in 0..n {
            self.pattern.clear();
            let (rows_j, vals_j) = jt.row(j);
            for (&r, &a_rj) in rows_j.iter().zip(vals_j) {
                let wa = a.get(r).copied().unwrap_or(0.0);
                let wb = b.get(r).copied().unwrap_or(0.0);
                if wa == 0.0 && wb == 0.0 {
                    continue;
                }
                let (cols_r, vals_r) = jac.row(r);
                for (&k, &a_rk) in cols_r.iter().zip(vals_r) {
                    if k > j {
                        break;
                    }
                    if self.mark[k] != j {
                        self.mark[k] = j;
                        self.acc[k] = 0.0;
                        acc_b[k] = 0.0;
                        self.pattern.push(k);
                    }
                    self.acc[k] += wa * a_rj * a_rk;
                    acc_b[k] += wb * a_rj * a_rk;
                }
            }
            if let Some(h) = h_by_col {
                if j < h.rows {
                    let (ks, vs) = h.row(j);
                    for (&k, &v) in ks.iter().zip(vs) {
                        if k > j {
                            continue;
                        }
                        if self.mark[k] != j {
                            self.mark[k] = j;
                            self.acc[k] = 0.0;
                            acc_b[k] = 0.0;
                            self.pattern.push(k);
                        }
                        self.acc[k] += v;
                    }
                }
            }
            if self.mark[j] != j {
                self.mark[j] = j;
                self.acc[j] = 0.0;
                acc_b[j] = 0.0;
                self.pattern.push(j);
            }
            acc_b[j] += diag_b.get(j).copied().unwrap_or(0.0);
            self.pattern.sort_unstable();
            for &k in &self.pattern {
                self.rowidx.push(k);
                self.val.push(self.acc[k]);
                val_b.push(acc_b[k]);
            }
            self.colptr.push(self.rowidx.len());
        }
        val_b
    }

    /// Sets `self = Σ_r weight_r J_rᵀ J_r + H + diag(diag)`, where `jt` is `J` transposed
    /// (as produced by [`Csr::transpose_into`]), rows with weight 0 are skipped, and
    /// `h_by_col` (optional) holds the upper triangle of `H` with one CSR row per column.
    pub(crate) fn assign_gauss_newton(
        &mut self,
        jac: &Csr,
        jt: &Csr,
        weight: &[f64],
        h_by_col: Option<&Csr>,
        diag: &[f64],
    ) {
        let n = jac.cols;
        self.n = n;
        self.colptr.clear();
        self.colptr.push(0);
        self.rowidx.clear();
        self.val.clear();
        self.acc.clear();
        self.acc.resize(n, 0.0);
        self.mark.clear();
        self.mark.resize(n, usize::MAX);
        for j in 0..n {
            self.pattern.clear();
            let (rows_j, vals_j) = jt.row(j);
            for (&r, &a_rj) in rows_j.iter().zip(vals_j) {
                let w = weight.get(r).copied().unwrap_or(0.0);
                if w == 0.0 {
                    continue;
                }
                let (cols_r, vals_r) = jac.row(r);
                let wa = w * a_rj;
                for (&k, &a_rk) in cols_r.iter().zip(vals_r) {
                    if k > j {
                        break;
                    }
                    if self.mark[k] != j {
                        self.mark[k] = j;
                        self.acc[k] = 0.0;
                        self.pattern.push(k);
                    }
                    self.acc[k] += wa * a_rk;
                }
            }
            if let Some(h) = h_by_col {
                if j < h.rows {
                    let (ks, vs) = h.row(j);
                    for (&k, &v) in ks.iter().zip(vs) {
                        if k > j {
                            continue;
                        }
                        if self.mark[k] != j {
                            self.mark[k] = j;
                            self.acc[k] = 0.0;
                            self.pattern.push(k);
                        }
                        self.acc[k] += v;
                    }
                }
            }
            if self.mark[j] != j {
                self.mark[j] = j;
                self.acc[j] = 0.0;
                self.pattern.push(j);
            }
            self.acc[j] += diag.get(j).copied().unwrap_or(0.0);
            self.pattern.sort_unstable();
            for &k in &self.pattern {
                self.rowidx.push(k);
                self.val.push(self.acc[k]);
            }
            self.colptr.push(self.rowidx.len());
        }
    }

    /// Position of the diagonal entry of column `j` in `val` (always stored, always last).
    pub(crate) fn diag_pos(&self, j: usize) -> usize {
        self.colptr[j + 1] - 1
    }

    /// Appends `extra` columns whose only (structural) entry is a zero diagonal.
    pub(crate) fn extend_zero_diag(&mut self, extra: usize) {
        for _ in 0..extra {
            self.rowidx.push(self.n);
            self.val.push(0.0);
            self.colptr.push(self.rowidx.len());
            self.n += 1;
        }
    }

    /// Largest diagonal entry (0 for `n = 0`).
    pub(crate) fn max_diag(&self) -> f64 {
        (0..self.n)
            .map(|j| self.val[self.diag_pos(j)])
            .fold(0.0, f64::max)
    }

    /// `out = self · v` (the full symmetric product).
    pub(crate) fn mul(&self, v: &[f64], out: &mut [f64]) {
        out.iter_mut().for_each(|o| *o = 0.0);
        for j in 0..self.n {
            for p in self.colptr[j]..self.colptr[j + 1] {
                let i = self.rowidx[p];
                let a = self.val[p];
                out[i] += a * v[j];
                if i != j {
                    out[j] += a * v[i];
                }
            }
        }
    }

    /// `vᵀ · self · v`.
    pub(crate) fn quad(&self, v: &[f64]) -> f64 {
        let mut s = 0.0;
        for j in 0..self.n {
            for p in self.colptr[j]..self.colptr[j + 1] {
                let i = self.rowidx[p];
                let a = self.val[p] * v[i] * v[j];
                s += if i == j { a } else { 2.0 * a };
            }
        }
        s
    }
}

/// Envelope ("skyline") storage of a symmetric matrix's lower triangle, with an
/// in-place Cholesky factorization. Row `i` stores columns `first[i] ..= i`.
#[derive(Clone, Debug, Default)]
pub(crate) struct Skyline {
    pub(crate) n: usize,
    first: Vec<usize>,
    start: Vec<usize>,
    data: Vec<f64>,
}

impl Skyline {
    /// A zero `n x n` matrix with a full (dense) lower triangle.
    pub(crate) fn dense(&mut self, n: usize) {
        self.n = n;
        self.first.clear();
        self.first.resize(n, 0);
        self.start.clear();
        let mut s = 0;
        for i in 0..n {
            self.start.push(s);
            s += i + 1;
        }
        self.data.clear();
        self.data.resize(s, 0.0);
    }

    /// The envelope of `a` filled with its values.
    pub(crate) fn assign_sym_upper(&mut self, a: &SymUpper) {
        let n = a.n;
        self.n = n;
        self.first.clear();
        self.start.clear();
        let mut s = 0;
        for j in 0..n {
            let f = a.rowidx.get(a.colptr[j]).copied().unwrap_or(j).min(j);
            self.first.push(f);
            self.start.push(s);
            s += j - f + 1;
        }
        self.data.clear();
        self.data.resize(s, 0.0);
        for j in 0..n {
            for p in a.colptr[j]..a.colptr[j + 1] {
                let i = a.rowidx[p];
                let pos = self.start[j] + (i - self.first[j]);
                self.data[pos] += a.val[p];
            }
        }
    }

    /// Entry `(i, j)` with `j <= i` inside the envelope.
    #[inline]
    pub(crate) fn at(&mut self, i: usize, j: usize) -> &mut f64 {
        let pos = self.start[i] + (j - self.first[i]);
        &mut self.data[pos]
    }

    /// Adds `v` to every diagonal entry.
    pub(crate) fn add_diag(&mut self, v: f64) {
        for i in 0..self.n {
            *self.at(i, i) += v;
        }
    }

    /// Largest diagonal entry.
    pub(crate) fn max_diag(&self) -> f64 {
        (0..self.n)
            .map(|i| self.data[self.start[i] + i - self.first[i]])
            .fold(0.0, f64::max)
    }

    /// In-place Cholesky `A = L Lᵀ`; false (and a partly overwritten matrix) if a pivot
    /// is not positive and finite.
    pub(crate) fn factor(&mut self) -> bool {
        for i in 0..self.n {
            let fi = self.first[i];
            let si = self.start[i];
            // Rows before i are final; row i is computed in place.
            let (done, rest) = self.data.split_at_mut(si);
            let row_i = &mut rest[..=i - fi];
            for j in fi..i {
                let fj = self.first[j];
                let sj = self.start[j];
                let k0 = fi.max(fj);
                let row_j = &done[sj..=sj + j - fj];
                let s: f64 = row_i[k0 - fi..j - fi]
                    .iter()
                    .zip(&row_j[k0 - fj..j - fj])
                    .map(|(a, b)| a * b)
                    .sum();
                row_i[j - fi] = (row_i[j - fi] - s) / row_j[j - fj];
            }
            let (lower, diag) = row_i.split_at_mut(i - fi);
            let d = diag[0] - lower.iter().map(|l| l * l).sum::<f64>();
            if !(d > 0.0 && d.is_finite()) {
                return false;
            }
            diag[0] = d.sqrt();
        }
        true
    }

    /// A zero matrix whose row `i` stores columns `first[i] ..= i`.
    pub(crate) fn envelope(&mut self, first: &[usize]) {
        let n = first.len();
        self.n = n;
        self.first.clear();
        self.start.clear();
        let mut s = 0;
        for (i, &f) in first.iter().enumerate() {
            let f = f.min(i);
            self.first.push(f);
            self.start.push(s);
            s += i - f + 1;
        }
        self.data.clear();
        self.data.resize(s, 0.0);
    }

    /// In-place `A = L D Lᵀ` with unit lower `L` (stored below the diagonal) and `D` on
    /// the diagonal, without pivoting: meant for quasi-definite matrices, where it exists
    /// in any order. False if a pivot is zero or not finite.
    pub(crate) fn factor_ldl(&mut self) -> bool {
        for i in 0..self.n {
            let fi = self.first[i];
            let si = self.start[i];
            let (done, rest) = self.data.split_at_mut(si);
            let row_i = &mut rest[..=i - fi];
            // First u_ij = l_ij d_j for all j, then l_ij = u_ij / d_j.
            for j in fi..i {
                let fj = self.first[j];
                let sj = self.start[j];
                let k0 = fi.max(fj);
                let row_j = &done[sj..=sj + j - fj];
                let s: f64 = row_i[k0 - fi..j - fi]
                    .iter()
                    .zip(&row_j[k0 - fj..j - fj])
                    .map(|(a, b)| a * b)
                    .sum();
                row_i[j - fi] -= s;
            }
            let mut d = row_i[i - fi];
            for j in fi..i {
                let dj = done[self.start[j] + j - self.first[j]];
                let u = row_i[j - fi];
                let l = u / dj;
                row_i[j - fi] = l;
                d -= u * l;
            }
            if d == 0.0 || !d.is_finite() {
                return false;
            }
            row_i[i - fi] = d;
        }
        true
    }

    /// Pivot `D_ii` after [`factor_ldl`](Self::factor_ldl).
    pub(crate) fn diag(&self, i: usize) -> f64 {
        self.data[self.start[i] + i - self.first[i]]
    }

    /// Solves `L D Lᵀ x = b` in place after a successful [`factor_ldl`](Self::factor_ldl).
    pub(crate) fn solve_ldl(&self, b: &mut [f64]) {
        for i in 0..self.n {
            let fi = self.first[i];
            let si = self.start[i];
            let row = &self.data[si..si + i - fi];
            let s: f64 = row.iter().zip(&b[fi..i]).map(|(l, x)| l * x).sum();
            b[i] -= s;
        }
        for (i, bi) in b.iter_mut().enumerate().take(self.n) {
            *bi /= self.data[self.start[i] + i - self.first[i]];
        }
        for i in (0..self.n).rev() {
            let fi = self.first[i];
            let si = self.start[i];
            let xi = b[i];
            for (bk, l) in b[fi..i].iter_mut().zip(&self.data[si..si + i - fi]) {
                *bk -= l * xi;
            }
        }
    }

    /// Solves `L Lᵀ x = b` in place after a successful [`factor`](Self::factor).
    pub(crate) fn solve(&self, b: &mut [f64]) {
        for i in 0..self.n {
            let fi = self.first[i];
            let si = self.start[i];
            let row = &self.data[si..si + i - fi];
            let s: f64 = row.iter().zip(&b[fi..i]).map(|(l, x)| l * x).sum();
            b[i] = (b[i] - s) / self.data[si + i - fi];
        }
        for i in (0..self.n).rev() {
            let fi = self.first[i];
            let si = self.start[i];
            let xi = b[i] / self.data[si + i - fi];
            b[i] = xi;
            for (bk, l) in b[fi..i].iter_mut().zip(&self.data[si..si + i - fi]) {
                *bk -= l * xi;
            }
        }
    }
}

/// `max_i |v_i|` (0 for an empty slice).
pub(crate) fn abs_max(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, &x| m.max(x.abs()))
}

/// `Σ a_i b_i`.
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csr_sums_duplicates_and_sorts() {
        let mut j = Csr::default();
        j.assign_triplets("J", 2, 3, &[(1, 2, 1.0), (0, 1, 2.0), (1, 0, 3.0), (1, 2, 4.0)])
            .unwrap();
        assert_eq!(j.row(0), (&[1][..], &[2.0][..]));
        assert_eq!(j.row(1), (&[0, 2][..], &[3.0, 5.0][..]));
        assert!(j.assign_triplets("J", 2, 3, &[(2, 0, 1.0)]).is_err());
    }

    #[test]
    fn gauss_newton_and_cholesky_match_dense() {
        // J = [[1, 2, 0], [0, 1, 3], [4, 0, 1]], weights 2, 1, 0.5, diag 0.1
        let trip = [
            (0, 0, 1.0),
            (0, 1, 2.0),
            (1, 1, 1.0),
            (1, 2, 3.0),
            (2, 0, 4.0),
            (2, 2, 1.0),
        ];
        let mut j = Csr::default();
        j.assign_triplets("J", 3, 3, &trip).unwrap();
        let mut jt = Csr::default();
        j.transpose_into(&mut jt);
        let w = [2.0, 1.0, 0.5];
        let mut h = SymUpper::default();
        h.assign_gauss_newton(&j, &jt, &w, None, &[0.1; 3]);
        let dense = |r: usize, c: usize| -> f64 {
            let jd = [[1.0, 2.0, 0.0], [0.0, 1.0, 3.0], [4.0, 0.0, 1.0]];
            (0..3).map(|k| w[k] * jd[k][r] * jd[k][c]).sum::<f64>() + if r == c { 0.1 } else { 0.0 }
        };
        for c in 0..3 {
            for p in h.colptr[c]..h.colptr[c + 1] {
                let r = h.rowidx[p];
                assert!((h.val[p] - dense(r, c)).abs() < 1e-12);
            }
        }
        let mut s = Skyline::default();
        s.assign_sym_upper(&h);
        assert!(s.factor());
        let x_true = [1.0, -2.0, 0.5];
        let mut b: Vec<f64> = (0..3)
            .map(|r| (0..3).map(|c| dense(r, c) * x_true[c]).sum())
            .collect();
        s.solve(&mut b);
        for k in 0..3 {
            assert!((b[k] - x_true[k]).abs() < 1e-10);
        }
    }

    #[test]
    fn ldl_solves_an_interleaved_kkt_system() {
        // K = [[4, 1, 1], [1, 3, 0], [1, 0, 0]] in the order x0, x1, λ... permuted to
        // x0, λ, x1 (the multiplier right after the variable its row touches):
        // rows: x0 = [4], λ = [1, 0], x1 = [1, 0, 3]; K x = b with x = (1, -1, 2).
        let mut s = Skyline::default();
        s.envelope(&[0, 0, 0]);
        *s.at(0, 0) = 4.0;
        *s.at(1, 0) = 1.0;
        *s.at(1, 1) = 0.0;
        *s.at(2, 0) = 1.0;
        *s.at(2, 1) = 0.0;
        *s.at(2, 2) = 3.0;
        let dense = [[4.0, 1.0, 1.0], [1.0, 0.0, 0.0], [1.0, 0.0, 3.0]];
        let x_true = [1.0, -1.0, 2.0];
        let mut b: Vec<f64> = (0..3)
            .map(|r| (0..3).map(|c| dense[r][c] * x_true[c]).sum())
            .collect();
        assert!(s.factor_ldl());
        // Inertia of a KKT matrix with one constraint: two positive pivots, one negative.
        assert!(s.diag(0) > 0.0 && s.diag(1) < 0.0 && s.diag(2) > 0.0);
        s.solve_ldl(&mut b);
        for k in 0..3 {
            assert!((b[k] - x_true[k]).abs() < 1e-12, "{b:?}");
        }
    }
}
