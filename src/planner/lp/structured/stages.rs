//! The horizon LP read as a discrete-time optimal-control problem.
//!
//! With the [`StageLayout`] of the LP, variable `g` belongs to stage
//! `k = ⌊(g + n)/(n + 1)⌋` at local coordinate `j = (g + n) mod (n + 1)`: `j < n` is the state
//! component `ζ_{k,j}`, `j = n` the input `μ_k` (stage 0 has only `μ_0`; `ζ_0` is the fixed
//! start, zero in these coordinates because the LP's right-hand side already holds it). The
//! dynamics rows become `ζ_{k+1} = A_k ζ_k + B_k μ_k + c_k` with `ζ_N = 0`, and each inequality
//! row `a_rᵀ (ζ_k, μ_k) ≤ b_r + w_r t` sits in one stage.

use crate::planner::lp::{FeasibilityLp, StageLayout};
use nalgebra::{SMatrix, SVector};

/// A state-sized vector.
pub(super) type Vector<const N: usize> = SVector<f64, N>;
/// A state-by-state matrix.
pub(super) type Matrix<const N: usize> = SMatrix<f64, N, N>;

/// The values of one stage: state `ζ_k` and input `μ_k`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Stage<const N: usize> {
    /// `ζ_k` (zero and fixed at `k = 0`).
    pub x: Vector<N>,
    /// `μ_k`.
    pub u: f64,
}

impl<const N: usize> Stage<N> {
    /// Zero state and input.
    pub fn zero() -> Self {
        Stage {
            x: Vector::zeros(),
            u: 0.0,
        }
    }
}

/// The LP in stage form. Inequality rows are stored ordered by stage; `order` maps them
/// back to the LP's numbering.
#[derive(Debug, Clone)]
pub(super) struct StageLp<const N: usize> {
    /// Horizon `N`.
    pub horizon: usize,
    /// `A_k`, `k < N`.
    pub a: Vec<Matrix<N>>,
    /// `B_k`.
    pub b: Vec<Vector<N>>,
    /// `c_k`.
    pub c: Vec<Vector<N>>,
    /// `a_r` of each row, over its stage's coordinates.
    pub coef: Vec<Stage<N>>,
    /// The local coordinate of a row with a single entry (a bound on one variable).
    pub single: Vec<Option<usize>>,
    /// `b_r`.
    pub rhs: Vec<f64>,
    /// `w_r`.
    pub weight: Vec<f64>,
    /// Stage `k` owns rows `stage_start[k] .. stage_start[k + 1]`.
    pub stage_start: Vec<usize>,
    /// The LP's index of each row.
    pub order: Vec<usize>,
}

/// `(stage, local coordinate)` of variable `g`.
fn locate(g: usize, n: usize) -> (usize, usize) {
    ((g + n) / (n + 1), (g + n) % (n + 1))
}

/// Variable index of local coordinate `j` of stage `k`; `None` for the fixed `ζ_0`.
pub(super) fn variable(k: usize, j: usize, n: usize) -> Option<usize> {
    (k > 0 || j == n).then(|| k * (n + 1) + j - n)
}

impl<const N: usize> StageLp<N> {
    /// Reads `lp` in stage form; `Err` says which part of it does not have the structure.
    pub fn read(lp: &FeasibilityLp, layout: StageLayout) -> Result<Self, String> {
        let horizon = layout.horizon;
        if layout.state_dim != N || horizon == 0 || lp.num_vars != horizon * (N + 1) - N {
            return Err(format!(
                "{} variables do not form {horizon} stages of state dimension {N}",
                lp.num_vars
            ));
        }
        let eq = &lp.equalities;
        if eq.len() != horizon * N {
            return Err(format!(
                "{} dynamics rows for {horizon} steps of dimension {N}",
                eq.len()
            ));
        }
        let mut a = vec![Matrix::<N>::zeros(); horizon];
        let mut b = vec![Vector::<N>::zeros(); horizon];
        let c = (0..horizon)
            .map(|k| Vector::<N>::from_fn(|i, _| eq.rhs[k * N + i]))
            .collect();
        for ((&r, &g), &v) in eq.row.iter().zip(&eq.col).zip(&eq.val) {
            let (k, i) = (r / N, r % N);
            match locate(g, N) {
                (s, j) if s == k + 1 && j == i && v == 1.0 => {}
                (s, j) if s == k && j < N => a[k][(i, j)] = -v,
                (s, _) if s == k => b[k][i] = -v,
                _ => return Err(format!("dynamics row {r} reaches outside its step")),
            }
        }
        let le = &lp.inequalities;
        let rows = le.len();
        let mut row_stage: Vec<Option<usize>> = vec![None; rows];
        let mut coef = vec![Stage::<N>::zero(); rows];
        let mut entries = vec![0usize; rows];
        let mut last_local = vec![0usize; rows];
        for ((&r, &g), &v) in le.row.iter().zip(&le.col).zip(&le.val) {
            let (k, j) = locate(g, N);
            if row_stage[r].is_some_and(|s| s != k) {
                return Err(format!("inequality row {r} spans two stages"));
            }
            row_stage[r] = Some(k);
            if j < N {
                coef[r].x[j] += v;
            } else {
                coef[r].u += v;
            }
            entries[r] += 1;
            last_local[r] = j;
        }
        // A row without entries constrains only the margin; it goes to stage 0.
        let stage_of = |r: usize| row_stage[r].unwrap_or(0);
        let mut order: Vec<usize> = (0..rows).collect();
        order.sort_by_key(|&r| stage_of(r));
        let mut stage_start = vec![0usize; horizon + 1];
        for r in 0..rows {
            stage_start[stage_of(r) + 1] += 1;
        }
        for k in 0..horizon {
            stage_start[k + 1] += stage_start[k];
        }
        Ok(StageLp {
            horizon,
            a,
            b,
            c,
            coef: order.iter().map(|&r| coef[r]).collect(),
            single: order
                .iter()
                .map(|&r| (entries[r] == 1).then_some(last_local[r]))
                .collect(),
            rhs: order.iter().map(|&r| le.rhs[r]).collect(),
            weight: order.iter().map(|&r| lp.relaxation_weights[r]).collect(),
            stage_start,
            order,
        })
    }

    /// Number of inequality rows.
    pub fn rows(&self) -> usize {
        self.rhs.len()
    }

    /// The rows of stage `k`.
    pub fn rows_of(&self, k: usize) -> std::ops::Range<usize> {
        self.stage_start[k]..self.stage_start[k + 1]
    }

    /// `a_rᵀ y` for the values `y` of row `r`'s stage.
    #[inline]
    pub fn row_times(&self, r: usize, y: &Stage<N>) -> f64 {
        let a = &self.coef[r];
        match self.single[r] {
            Some(j) if j < N => a.x[j] * y.x[j],
            Some(_) => a.u * y.u,
            None => a.x.dot(&y.x) + a.u * y.u,
        }
    }

    /// Adds `α a_r` to the stage vector `out`.
    #[inline]
    pub fn add_row(&self, r: usize, alpha: f64, out: &mut Stage<N>) {
        let a = &self.coef[r];
        match self.single[r] {
            Some(j) if j < N => out.x[j] += a.x[j] * alpha,
            Some(_) => out.u += a.u * alpha,
            None => {
                out.x += a.x * alpha;
                out.u += a.u * alpha;
            }
        }
    }

    /// Values over the LP's rows from values over the stored rows.
    pub fn unorder(&self, stored: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; stored.len()];
        for (&r, &v) in self.order.iter().zip(stored) {
            out[r] = v;
        }
        out
    }

    /// The flat LP variables of the stage values `y`.
    pub fn flatten(&self, y: &[Stage<N>]) -> Vec<f64> {
        let mut z = vec![0.0; self.horizon * (N + 1) - N];
        for (k, stage) in y.iter().enumerate() {
            for j in 0..=N {
                if let Some(g) = variable(k, j, N) {
                    z[g] = if j < N { stage.x[j] } else { stage.u };
                }
            }
        }
        z
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locate_inverts_variable() {
        for n in [4, 5] {
            for g in 0..40 {
                let (k, j) = locate(g, n);
                assert_eq!(variable(k, j, n), Some(g), "n = {n}, g = {g}");
            }
            assert_eq!(variable(0, 0, n), None);
        }
    }
}
