//! The feasibility linear program for a fixed horizon, and the solver interface.
//!
//! An LP here is "find `z` with `A_eq z = b_eq` and `A_le z ≤ b_le`" (paper eq. 33-39, with
//! no objective). [`formulation`] builds it for the crane; a [`LpBackend`] answers it;
//! [`certificate`] checks a claimed infeasibility independently; [`binding`] reads a
//! certificate's multipliers as the share of each limit in the reason.
//!
//! Backends answer it through the *margin* LP
//! `min t  s.t.  A_eq z = b_eq,  A_le z ≤ b_le + t w`, with `w ≥ 0` a weight per inequality
//! row (the size of the bound, so `t` is the relative relaxation of every limit at once).
//! It is feasible whenever the equalities are, and bounded (`t ≥ −1` follows from the input
//! bounds), so an interior-point method converges to an optimum `t*` instead of having to
//! detect infeasibility, which Clarabel failed to do near the boundary (iteration limit)
//! on pure feasibility LPs. The original LP is feasible iff `t* ≤ 0`; when `t* > 0` the dual
//! solution `y` (with `Aᵀy = 0` on the `z` columns and `bᵀy = −t*`) is a Farkas certificate.

pub mod binding;
pub mod certificate;
pub mod clarabel_backend;
mod costate;
pub(crate) mod dynamics_only;
pub mod formulation;
pub mod intersample;
pub(crate) mod landing;
pub mod structured;
pub mod warm_start;

use crate::crane::layout::Components;
use crate::planner::settings::Observer;
pub use clarabel_backend::ClarabelBackend;
pub use formulation::HorizonLp;
pub use structured::StructuredBackend;

/// Sparse rows `A z (=|≤) b` in triplet form.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SparseRows {
    /// Row index of each nonzero.
    pub row: Vec<usize>,
    /// Column (variable) index of each nonzero.
    pub col: Vec<usize>,
    /// Value of each nonzero.
    pub val: Vec<f64>,
    /// Right-hand side, one entry per row.
    pub rhs: Vec<f64>,
}

impl SparseRows {
    /// Empty, with room for `rows` rows and `entries` nonzeros.
    pub fn with_capacity(rows: usize, entries: usize) -> Self {
        SparseRows {
            row: Vec::with_capacity(entries),
            col: Vec::with_capacity(entries),
            val: Vec::with_capacity(entries),
            rhs: Vec::with_capacity(rows),
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.rhs.len()
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.rhs.is_empty()
    }

    /// Starts a new row with right-hand side `rhs`; returns its index.
    pub fn push_row(&mut self, rhs: f64) -> usize {
        self.rhs.push(rhs);
        self.rhs.len() - 1
    }

    /// Adds `val` at (`row`, `col`); zeros are skipped.
    pub fn add(&mut self, row: usize, col: usize, val: f64) {
        if val != 0.0 {
            self.row.push(row);
            self.col.push(col);
            self.val.push(val);
        }
    }

    /// `Aᵀ y` for a vector `y` over the rows, accumulated into `out` (length = variables).
    pub fn add_transpose_times(&self, y: &[f64], out: &mut [f64]) {
        for ((&r, &c), &v) in self.row.iter().zip(&self.col).zip(&self.val) {
            out[c] += v * y[r];
        }
    }

    /// Largest violation of `A z = b` (when `equality`) or `A z ≤ b` at `z`.
    pub fn max_violation(&self, z: &[f64], equality: bool) -> f64 {
        let mut az = vec![0.0; self.len()];
        for ((&r, &c), &v) in self.row.iter().zip(&self.col).zip(&self.val) {
            az[r] += v * z[c];
        }
        az.iter()
            .zip(&self.rhs)
            .map(|(lhs, rhs)| {
                if equality {
                    (lhs - rhs).abs()
                } else {
                    lhs - rhs
                }
            })
            .fold(0.0, f64::max)
    }
}

/// A feasibility LP: find `z` with `equalities` holding and `inequalities` (`≤`) holding.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FeasibilityLp {
    /// Number of variables.
    pub num_vars: usize,
    /// `A_eq z = b_eq`.
    pub equalities: SparseRows,
    /// `A_le z ≤ b_le`.
    pub inequalities: SparseRows,
    /// Weight `w_r ≥ 0` of each inequality row in the margin LP (see the module docs).
    pub relaxation_weights: Vec<f64>,
    /// The time structure of the variables and rows, when the LP has one (see
    /// [`StageLayout`]); structured backends need it, Clarabel ignores it.
    pub stages: Option<StageLayout>,
}

impl FeasibilityLp {
    /// Nonzeros of both constraint matrices: the size the backends' limits are stated in.
    pub fn nonzeros(&self) -> usize {
        self.equalities.val.len() + self.inequalities.val.len()
    }
}

/// The optimal-control structure of a horizon LP ([`formulation`]): variables interleaved in
/// time as `u_0, q_1, u_1, …, q_{N−1}, u_{N−1}` (`q_k ∈ ℝⁿ`), equality row `k n + i` the
/// dynamics `q_{k+1,i} − (G_k q_k + H_k u_k)_i = c_{k,i}` (with coefficient 1 on
/// `q_{k+1,i}`, absent for `k = N − 1` where `q_N` is the constant target), and every
/// inequality row within one stage `(q_k, u_k)`. The components `free_at_arrival` of `q_N`
/// are not held at the target: step `N − 1` has no rows for them (its rows are those of the
/// other components, in order), and rows on `q_N` are written on `(q_{N−1}, u_{N−1})`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StageLayout {
    /// Horizon `N` (samples).
    pub horizon: usize,
    /// State dimension `n`.
    pub state_dim: usize,
    /// The components of `q_N` that are free.
    pub free_at_arrival: Components,
}

impl StageLayout {
    /// Whether component `i` of `q_N` is free.
    pub fn free(&self, i: usize) -> bool {
        self.free_at_arrival.contains(i)
    }

    /// The number of dynamics rows: `N n` less the free components.
    pub fn dynamics_rows(&self) -> usize {
        self.horizon * self.state_dim - self.free_at_arrival.len()
    }

    /// Step `k` and component `i` of dynamics row `r`.
    pub fn dynamics_row(&self, r: usize) -> (usize, usize) {
        let n = self.state_dim;
        let last = (self.horizon - 1) * n;
        if r < last {
            return (r / n, r % n);
        }
        // In the last step the free components have no rows: row `last + j` is the `j`-th
        // held component.
        let held = (0..n).filter(|&i| !self.free(i)).nth(r - last);
        (self.horizon - 1, held.unwrap_or(n + r - last))
    }
}

/// Why an LP's rows do not have the structure its [`StageLayout`] claims.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum StageFormError {
    /// A kernel compiled for one state dimension was given another.
    #[error("a kernel of fixed dimension {kernel} cannot read state dimension {state_dim}")]
    KernelDimension {
        /// The kernel's dimension.
        kernel: usize,
        /// The layout's.
        state_dim: usize,
    },
    /// The variables are not `N` stages of `(ζ, u)` (`N (n + 1) − n` of them).
    #[error("{variables} variables do not form {horizon} stages of state dimension {state_dim}")]
    Variables {
        /// Variables in the LP.
        variables: usize,
        /// The layout's horizon.
        horizon: usize,
        /// The layout's state dimension.
        state_dim: usize,
    },
    /// There are not `N n` dynamics rows.
    #[error("{rows} dynamics rows for {horizon} steps of dimension {state_dim}")]
    DynamicsRows {
        /// Equality rows in the LP.
        rows: usize,
        /// The layout's horizon.
        horizon: usize,
        /// The layout's state dimension.
        state_dim: usize,
    },
    /// A dynamics row has an entry outside its own step `(ζ_k, u_k, ζ_{k+1})`.
    #[error("dynamics row {0} reaches outside its step")]
    DynamicsOutsideStep(usize),
    /// An inequality row has entries in two stages.
    #[error("inequality row {0} spans two stages")]
    RowSpansStages(usize),
}

/// A solver's answer to the margin LP of a feasibility LP.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum LpAnswer {
    /// The optimal margin `t*`, its point `z` (feasible for the original LP when `t* ≤ 0`)
    /// and the dual multipliers `y` (a Farkas certificate for the original LP when `t* > 0`).
    /// From [`LpBackend::solve_for_sign`], `margin` may be a bound on `t*` of the same sign
    /// instead: the margin `z` attains when `≤ 0`, the dual's lower bound when `> 0`.
    Margin {
        /// Optimal relative relaxation `t*` of every limit (or the bound, see above).
        margin: f64,
        /// The point at the optimum.
        z: Vec<f64>,
        /// The dual multipliers at the optimum.
        dual: FarkasCertificate,
    },
    /// The equalities cannot hold whatever the limits: a Farkas certificate.
    Infeasible(FarkasCertificate),
    /// The solver stopped without an answer.
    Failed(LpFailure),
}

/// Why a backend gave no answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LpFailure {
    /// A structured backend was given an LP without a [`StageLayout`].
    #[error("the LP has no stage layout")]
    NoStageLayout,
    /// The LP's rows do not have the stage structure its layout claims.
    #[error("the LP is not in stage form: {0}")]
    NotStageForm(#[from] StageFormError),
    /// The dynamics alone cannot hold (no starting point exists).
    #[error("the dynamics cannot reach the target in this horizon (no starting point)")]
    NoStart,
    /// The Newton step broke down before the iterate was accurate enough.
    #[error("{what} at error {}", crate::numbers::sci(*.error, 2))]
    Breakdown {
        /// What broke down.
        what: &'static str,
        /// The iterate's error then.
        error: f64,
    },
    /// The iteration limit was reached.
    #[error("no convergence in {0} interior-point iterations")]
    NoConvergence(usize),
    /// The iterates left every sensible range (a margin beyond [`MAX_MARGIN`]).
    #[error("the iterates diverge (margin {})", crate::numbers::sci(*.0, 4))]
    Diverged(f64),
    /// The deadline passed during the solve.
    #[error("the time limit passed during the solve")]
    Deadline,
    /// The backend's own time limit for one LP passed (seconds).
    #[error("no answer within its limit of {0} s per LP")]
    OwnTimeLimit(f64),
    /// The LP is larger than the backend is asked about ([`LpBackend::max_size`]).
    #[error("not asked: the LP has {size} nonzeros, more than its limit of {limit}")]
    TooLarge {
        /// The LP's nonzeros.
        size: usize,
        /// The backend's limit.
        limit: usize,
    },
    /// The plan's fallback budget is spent
    /// ([`crate::planner::settings::PlanSettings::max_fallback_size`]).
    #[error(
        "not asked: the LP's {size} nonzeros would pass the plan's fallback budget of {limit}"
    )]
    BudgetSpent {
        /// The LP's nonzeros.
        size: usize,
        /// The budget.
        limit: usize,
    },
    /// Clarabel could not be set up.
    #[error("clarabel setup: {0}")]
    ClarabelSetup(String),
    /// Clarabel stopped with a status other than solved or infeasible.
    #[error("clarabel stopped with status {status} after {iterations} iterations")]
    Clarabel {
        /// Its status, as Clarabel names it.
        status: String,
        /// Its iterations.
        iterations: u32,
    },
}

/// Margins beyond this mean the iterates diverge: every limit would have to be a million
/// times looser, which no horizon the search asks about needs.
pub const MAX_MARGIN: f64 = 1e6;

/// What a backend may use beside the LP: where to report its iterations, and when to stop.
#[derive(Clone, Copy, Default)]
pub struct SolveContext<'a> {
    /// Receives one [`crate::planner::settings::Event::Iteration`] per interior-point iteration, when set.
    pub observer: Option<&'a dyn Observer>,
    /// The solve gives up ([`LpFailure::Deadline`]) once this instant has passed.
    pub deadline: Option<std::time::Instant>,
}

impl SolveContext<'_> {
    /// Whether the deadline has passed.
    pub fn expired(&self) -> bool {
        self.deadline
            .is_some_and(|d| std::time::Instant::now() >= d)
    }
}

/// Multipliers `y = (y_eq, y_le)`, `y_le ≥ 0`, with `A_eqᵀ y_eq + A_leᵀ y_le = 0` and
/// `b_eqᵀ y_eq + b_leᵀ y_le < 0`: no `z` can satisfy the LP (Farkas' lemma).
#[derive(Debug, Clone, PartialEq)]
pub struct FarkasCertificate {
    /// Multipliers of the equality rows (free sign).
    pub y_eq: Vec<f64>,
    /// Multipliers of the inequality rows (nonnegative).
    pub y_le: Vec<f64>,
}

/// A linear-programming backend. Implementations must be deterministic for a given LP, and
/// shareable between threads (the search may solve two LPs at once).
pub trait LpBackend: Sync {
    /// A short name for reports, e.g. `"clarabel"`.
    fn name(&self) -> &'static str;
    /// The largest LP (nonzeros of its equality and inequality rows together) the backend is
    /// asked about; `None` (the default): any. A larger one passes to the next backend
    /// without a solve.
    fn max_size(&self) -> Option<usize> {
        None
    }
    /// Solves the margin LP of `lp`.
    fn solve(&self, lp: &FeasibilityLp, context: &SolveContext) -> LpAnswer;
    /// Like [`LpBackend::solve`], but may stop once the sign of `t*` is decided: the margin
    /// is then the one `z` attains when `≤ 0` (an upper bound on `t*`), or the bound the dual
    /// multipliers give when `> 0` (a lower bound). The default solves to optimality.
    fn solve_for_sign(&self, lp: &FeasibilityLp, context: &SolveContext) -> LpAnswer {
        self.solve(lp, context)
    }
    /// Like [`LpBackend::solve`], but `t*` is needed only to about a percent of itself (a
    /// search step interpolating margins): the margin is then the one `z` attains when
    /// `≤ 0`, or the bound the dual multipliers give when `> 0` (a lower bound within that
    /// accuracy). The default solves to optimality.
    fn solve_roughly(&self, lp: &FeasibilityLp, context: &SolveContext) -> LpAnswer {
        self.solve(lp, context)
    }
}
