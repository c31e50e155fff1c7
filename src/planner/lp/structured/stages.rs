//! The horizon LP read as a discrete-time optimal-control problem.
//!
//! With the [`StageLayout`] of the LP, variable `g` belongs to stage
//! `k = ⌊(g + n)/(n + 1)⌋` at local coordinate `j = (g + n) mod (n + 1)`: `j < n` is the state
//! component `ζ_{k,j}`, `j = n` the input `μ_k` (stage 0 has only `μ_0`; `ζ_0` is the fixed
//! start, zero in these coordinates because the LP's right-hand side already holds it). The
//! dynamics rows become `ζ_{k+1} = A_k ζ_k + B_k μ_k + c_k` with `ζ_N = 0`, and each inequality
//! row `a_rᵀ (ζ_k, μ_k) ≤ b_r + w_r t` sits in one stage.

//!
//! The state dimension is a type `D`: `Const<n>` for the sizes the planner's models have
//! today, whose matrices live on the stack and whose loops the compiler unrolls, and `Dyn`
//! for every other size (one heap allocation per temporary, little against the `O(n³)`
//! work of a stage at the sizes that need it).

use crate::crane::layout::Components;
use crate::planner::lp::{FeasibilityLp, StageFormError, StageLayout};
use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OMatrix, OVector, U1};

/// A state-sized vector.
pub(super) type Vector<D> = OVector<f64, D>;
/// A state-by-state matrix.
pub(super) type Matrix<D> = OMatrix<f64, D, D>;

/// The storage a state dimension `D` needs: state vectors, state matrices and their
/// transposes. `DefaultAllocator` provides it for every `D`.
pub(super) trait Space<D: Dim>: Allocator<D, D> + Allocator<D> + Allocator<U1, D> {}

impl<D: Dim, A: Allocator<D, D> + Allocator<D> + Allocator<U1, D>> Space<D> for A {}

/// A zero vector of dimension `d`.
pub(super) fn zeros<D: Dim>(d: D) -> Vector<D>
where
    DefaultAllocator: Space<D>,
{
    Vector::zeros_generic(d, U1)
}

/// A zero matrix of dimension `d`.
pub(super) fn zeros_matrix<D: Dim>(d: D) -> Matrix<D>
where
    DefaultAllocator: Space<D>,
{
    Matrix::zeros_generic(d, d)
}

/// The values of one stage: state `ζ_k` and input `μ_k`.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Stage<D: Dim>
where
    DefaultAllocator: Space<D>,
{
    /// `ζ_k` (zero and fixed at `k = 0`).
    pub x: Vector<D>,
    /// `μ_k`.
    pub u: f64,
}

impl<D: Dim> Stage<D>
where
    DefaultAllocator: Space<D>,
{
    /// Zero state and input, of dimension `d`.
    pub fn zero(d: D) -> Self {
        Stage {
            x: zeros(d),
            u: 0.0,
        }
    }
}

/// The LP in stage form. Inequality rows are stored ordered by stage; `order` maps them
/// back to the LP's numbering.
#[derive(Debug, Clone)]
pub(super) struct StageLp<D: Dim>
where
    DefaultAllocator: Space<D>,
{
    /// The state dimension `n`.
    pub dim: D,
    /// Horizon `N`.
    pub horizon: usize,
    /// `A_k`, `k < N`.
    pub a: Vec<Matrix<D>>,
    /// `B_k`.
    pub b: Vec<Vector<D>>,
    /// `c_k`.
    pub c: Vec<Vector<D>>,
    /// `a_r` of each row, over its stage's coordinates.
    pub coef: Vec<Stage<D>>,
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
    /// The components of `ζ_N` not held at 0 ([`StageLayout`]): `A_{N−1}`, `B_{N−1}` and
    /// `c_{N−1}` are 0 in their rows, and their terminal multipliers are 0.
    pub free_at_arrival: Components,
    /// The entries `(i, j)` where any `A_k` is nonzero, when they are few enough for the
    /// Riccati step to use them ([`sparse_pattern`]); `None`: the products are dense.
    pub a_pattern: Option<Vec<(usize, usize)>>,
}

/// The state dimension from which the Riccati step multiplies by `A_k` through its nonzeros:
/// below it the fixed-size dense products are faster.
pub(super) const SPARSE_FROM: usize = 8;

/// The union of the nonzeros of `a`, when the dimension is at least [`SPARSE_FROM`] and they
/// fill at most a third of the matrix (a robust LP's blocks: about three per column).
pub(super) fn sparse_pattern<D: Dim>(a: &[Matrix<D>], n: usize) -> Option<Vec<(usize, usize)>>
where
    DefaultAllocator: Space<D>,
{
    if n < SPARSE_FROM {
        return None;
    }
    let pattern: Vec<(usize, usize)> = (0..n)
        .flat_map(|j| (0..n).map(move |i| (i, j)))
        .filter(|&(i, j)| a.iter().any(|m| m[(i, j)] != 0.0))
        .collect();
    (3 * pattern.len() <= n * n).then_some(pattern)
}

/// `(stage, local coordinate)` of variable `g`.
fn locate(g: usize, n: usize) -> (usize, usize) {
    ((g + n) / (n + 1), (g + n) % (n + 1))
}

/// Variable index of local coordinate `j` of stage `k`; `None` for the fixed `ζ_0`.
pub(super) fn variable(k: usize, j: usize, n: usize) -> Option<usize> {
    (k > 0 || j == n).then(|| k * (n + 1) + j - n)
}

impl<D: Dim> StageLp<D>
where
    DefaultAllocator: Space<D>,
{
    /// Reads `lp` in stage form; `Err` says which part of it does not have the structure.
    /// `D` must be `Dyn` or `Const` of the layout's state dimension.
    pub fn read(lp: &FeasibilityLp, layout: StageLayout) -> Result<Self, StageFormError> {
        let (horizon, n) = (layout.horizon, layout.state_dim);
        if let Some(kernel) = D::try_to_usize().filter(|&fixed| fixed != n) {
            return Err(StageFormError::KernelDimension {
                kernel,
                state_dim: n,
            });
        }
        let dim = D::from_usize(n);
        if horizon == 0 || lp.num_vars != horizon * (n + 1) - n {
            return Err(StageFormError::Variables {
                variables: lp.num_vars,
                horizon,
                state_dim: n,
            });
        }
        let eq = &lp.equalities;
        if eq.len() != layout.dynamics_rows() {
            return Err(StageFormError::DynamicsRows {
                rows: eq.len(),
                horizon,
                state_dim: n,
            });
        }
        let mut a = vec![zeros_matrix(dim); horizon];
        let mut b = vec![zeros(dim); horizon];
        let mut c = vec![zeros(dim); horizon];
        for (r, &rhs) in eq.rhs.iter().enumerate() {
            let (k, i) = layout.dynamics_row(r);
            c[k][i] = rhs;
        }
        for ((&r, &g), &v) in eq.row.iter().zip(&eq.col).zip(&eq.val) {
            let (k, i) = layout.dynamics_row(r);
            match locate(g, n) {
                (s, j) if s == k + 1 && j == i && v == 1.0 => {}
                (s, j) if s == k && j < n => a[k][(i, j)] = -v,
                (s, _) if s == k => b[k][i] = -v,
                _ => return Err(StageFormError::DynamicsOutsideStep(r)),
            }
        }
        let le = &lp.inequalities;
        let rows = le.len();
        let mut row_stage: Vec<Option<usize>> = vec![None; rows];
        let mut coef = vec![Stage::zero(dim); rows];
        let mut entries = vec![0usize; rows];
        let mut last_local = vec![0usize; rows];
        for ((&r, &g), &v) in le.row.iter().zip(&le.col).zip(&le.val) {
            let (k, j) = locate(g, n);
            if row_stage[r].is_some_and(|s| s != k) {
                return Err(StageFormError::RowSpansStages(r));
            }
            row_stage[r] = Some(k);
            if j < n {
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
            dim,
            horizon,
            b,
            c,
            coef: order.iter().map(|&r| coef[r].clone()).collect(),
            single: order
                .iter()
                .map(|&r| (entries[r] == 1).then_some(last_local[r]))
                .collect(),
            rhs: order.iter().map(|&r| le.rhs[r]).collect(),
            weight: order.iter().map(|&r| lp.relaxation_weights[r]).collect(),
            stage_start,
            order,
            free_at_arrival: layout.free_at_arrival,
            a_pattern: sparse_pattern(&a, n),
            a,
        })
    }

    /// The state dimension `n`.
    #[inline]
    pub fn n(&self) -> usize {
        self.dim.value()
    }

    /// A zero state vector.
    pub fn zero_vector(&self) -> Vector<D> {
        zeros(self.dim)
    }

    /// A zero state matrix.
    pub fn zero_matrix(&self) -> Matrix<D> {
        zeros_matrix(self.dim)
    }

    /// A zero stage.
    pub fn zero_stage(&self) -> Stage<D> {
        Stage::zero(self.dim)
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
    pub fn row_times(&self, r: usize, y: &Stage<D>) -> f64 {
        let a = &self.coef[r];
        match self.single[r] {
            Some(j) if j < self.n() => a.x[j] * y.x[j],
            Some(_) => a.u * y.u,
            None => a.x.dot(&y.x) + a.u * y.u,
        }
    }

    /// Adds `α a_r` to the stage vector `out`.
    #[inline]
    pub fn add_row(&self, r: usize, alpha: f64, out: &mut Stage<D>) {
        let a = &self.coef[r];
        match self.single[r] {
            Some(j) if j < self.n() => out.x[j] += a.x[j] * alpha,
            Some(_) => out.u += a.u * alpha,
            None => {
                out.x.axpy(alpha, &a.x, 1.0);
                out.u += a.u * alpha;
            }
        }
    }

    /// The multipliers of the LP's dynamics rows from the stage multipliers `ν_k` (the free
    /// components of the last step have no rows).
    pub fn dynamics_multipliers(&self, nu: &[Vector<D>]) -> Vec<f64> {
        let free = self.free_at_arrival;
        let last = self.horizon - 1;
        nu.iter()
            .enumerate()
            .flat_map(|(k, v)| {
                v.iter()
                    .enumerate()
                    .filter(move |(i, _)| k < last || !free.contains(*i))
                    .map(|(_, x)| *x)
            })
            .collect()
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
    pub fn flatten(&self, y: &[Stage<D>]) -> Vec<f64> {
        let n = self.n();
        let mut z = vec![0.0; self.horizon * (n + 1) - n];
        for (k, stage) in y.iter().enumerate() {
            for j in 0..=n {
                if let Some(g) = variable(k, j, n) {
                    z[g] = if j < n { stage.x[j] } else { stage.u };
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
