//! Rebuilding a solver's Farkas certificate so that it is exact by construction.
//!
//! An interior-point method returns multipliers `y = (λ, μ)` that satisfy `Aᵀy = 0` only to
//! its tolerance, and near the feasibility boundary `‖y‖` is large, so the residual can hide
//! the proof. The horizon LP's structure lets us rebuild `y` from the solver's inequality
//! multipliers `μ ≥ 0` on the states and its last costate `λ_{N−1}` alone:
//!
//! * a state column `ζ_{k,i}` (`1 ≤ k ≤ N−1`) appears with coefficient 1 in dynamics row
//!   `(k−1, i)`, in the rows of step `k` (as `−G̃`) and in its bound rows, so its column of
//!   `Aᵀy = 0` fixes `λ_{k−1,i} = −(Σ_{r∈step k} A_{r,c} λ_r + Σ_bounds ± μ)`: the costate
//!   recursion `λ_{k−1} = G̃ᵀλ_k − ν_k`, run backward from `k = N−1`;
//! * an input column `ζ_{u,k}` appears in the rows of step `k` (as `−h̃`), in rows that bound
//!   the state between samples (kept as the solver gave them) and in its two bound rows, so
//!   `μ⁺_k − μ⁻_k = −d` with `d` the rest of its column, met with `μ⁺_k = max(−d, 0)`,
//!   `μ⁻_k = max(d, 0)`.
//!
//! Every column of `Aᵀy` is then zero up to rounding, and whether `bᵀy < 0` decides the proof.
//! The check itself stays in [`super::certificate`], which sees only the LP and `y`.

use super::{FarkasCertificate, HorizonLp, SparseRows};

impl HorizonLp {
    /// The solver's certificate with the costates and input multipliers recomputed exactly.
    pub fn rebuild_certificate(&self, cert: &FarkasCertificate) -> FarkasCertificate {
        let (n, horizon) = (self.state_dim, self.horizon);
        let eq = &self.lp.equalities;
        let le = &self.lp.inequalities;
        let eq_by_col = Columns::of(eq, self.lp.num_vars);
        let le_by_col = Columns::of(le, self.lp.num_vars);
        let mut mu: Vec<f64> = cert.y_le.iter().map(|m| m.max(0.0)).collect();
        let mut lambda = cert.y_eq.clone();
        for k in (1..horizon).rev() {
            for i in 0..n {
                let col = self.state_index(k, i).expect("k in 1..N");
                let pivot = (k - 1) * n + i;
                let coupled: f64 = eq_by_col
                    .get(col)
                    .iter()
                    .filter(|(r, _)| *r != pivot)
                    .map(|(r, v)| v * lambda[*r])
                    .sum();
                let bounds: f64 = le_by_col.get(col).iter().map(|(r, v)| v * mu[*r]).sum();
                lambda[pivot] = -(coupled + bounds);
            }
        }
        let mut row_len = vec![0usize; le.len()];
        for &r in &le.row {
            row_len[r] += 1;
        }
        for k in 0..horizon {
            let col = self.input_index(k);
            let entries = le_by_col.get(col);
            let is_box = |r: usize| row_len[r] == 1;
            let d: f64 = eq_by_col
                .get(col)
                .iter()
                .map(|(r, v)| v * lambda[*r])
                .sum::<f64>()
                + entries
                    .iter()
                    .filter(|(r, _)| !is_box(*r))
                    .map(|(r, v)| v * mu[*r])
                    .sum::<f64>();
            for &(r, sign) in entries.iter().filter(|(r, _)| is_box(*r)) {
                // The bound row with coefficient `sign` takes the part of −d of its sign.
                mu[r] = (-d * sign).max(0.0);
            }
        }
        FarkasCertificate {
            y_eq: lambda,
            y_le: mu,
        }
    }
}

/// The entries `(row, value)` of sparse rows grouped by column (compressed columns).
struct Columns {
    start: Vec<usize>,
    entries: Vec<(usize, f64)>,
}

impl Columns {
    fn of(rows: &SparseRows, columns: usize) -> Self {
        let mut start = vec![0usize; columns + 1];
        for &c in &rows.col {
            start[c + 1] += 1;
        }
        for c in 0..columns {
            start[c + 1] += start[c];
        }
        let mut next = start.clone();
        let mut entries = vec![(0, 0.0); rows.col.len()];
        for ((&r, &c), &v) in rows.row.iter().zip(&rows.col).zip(&rows.val) {
            entries[next[c]] = (r, v);
            next[c] += 1;
        }
        Columns { start, entries }
    }

    fn get(&self, column: usize) -> &[(usize, f64)] {
        &self.entries[self.start[column]..self.start[column + 1]]
    }
}
