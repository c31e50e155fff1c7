//! The trusted backend: Clarabel's interior-point method on the sparse LP.
//!
//! Clarabel solves `min ½xᵀPx + cᵀx  s.t.  A x + s = b, s ∈ K` with dual `max −bᵀy` s.t.
//! `Aᵀy + c = 0`, `y ∈ K*`. The margin LP of a feasibility LP maps to `x = (z, σ)` with
//! `σ = 1 + t` (the fraction of every limit the plan uses), `P = 0`, `c = e_σ`,
//! `A = [[A_eq, 0]; [A_le, −w]]`, `b = (b_eq, b_le − w)`, `K = {0}^{m_eq} × ℝ₊^{m_le}`. At
//! the optimum `Aᵀy = 0` on the `z` columns, `wᵀy = 1` and `(b_le − w)ᵀy = −σ*`, so
//! `bᵀy = −t*` as for the margin itself; when even the equalities are infeasible Clarabel
//! returns the Farkas multipliers in its dual vector instead.

use super::{FarkasCertificate, FeasibilityLp, LpAnswer, LpBackend, LpFailure, SolveContext};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// Clarabel, quiet, with its default tolerances (1e-8) or tighter ones.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClarabelBackend {
    /// Feasibility and gap tolerance (Clarabel's `tol_feas`, `tol_gap_abs`, `tol_gap_rel`).
    pub tolerance: f64,
    /// The largest LP it is asked about (nonzeros); `None`: any. As a fallback it is
    /// limited: it needs about 4.5 µs and 0.4 KiB per nonzero here (3.5 s and 280 MiB for a
    /// 26 000-sample horizon of the acceleration model, 780 000 nonzeros), more beyond.
    pub max_size: Option<usize>,
    /// The longest one solve may take (s); `None`: no limit of its own (the plan's time
    /// limit still holds). Its time per nonzero varies tenfold with the LP's conditioning
    /// (40 s for an 800 000-nonzero LP with limits of 1e6 m/s), so a fallback has one.
    pub max_seconds: Option<f64>,
}

/// Clarabel's own default tolerance.
pub const DEFAULT_TOLERANCE: f64 = 1e-8;
/// The tolerance of [`ClarabelBackend::tight`]: an answer that failed its check at the default
/// is solved again at this one.
pub const TIGHT_TOLERANCE: f64 = 1e-10;

impl Default for ClarabelBackend {
    fn default() -> Self {
        ClarabelBackend {
            tolerance: DEFAULT_TOLERANCE,
            max_size: None,
            max_seconds: None,
        }
    }
}

impl ClarabelBackend {
    /// Clarabel at [`TIGHT_TOLERANCE`].
    pub fn tight() -> Self {
        ClarabelBackend {
            tolerance: TIGHT_TOLERANCE,
            max_size: None,
            max_seconds: None,
        }
    }

    /// The same, asked about LPs of at most `size` nonzeros.
    pub fn up_to(self, size: usize) -> Self {
        ClarabelBackend {
            max_size: Some(size),
            ..self
        }
    }

    /// The same, giving up on an LP after `seconds`.
    pub fn within(self, seconds: f64) -> Self {
        ClarabelBackend {
            max_seconds: Some(seconds),
            ..self
        }
    }
}

impl LpBackend for ClarabelBackend {
    fn name(&self) -> &'static str {
        if self.tolerance < DEFAULT_TOLERANCE {
            "clarabel-tight"
        } else {
            "clarabel"
        }
    }

    fn max_size(&self) -> Option<usize> {
        self.max_size
    }

    fn solve(&self, lp: &FeasibilityLp, context: &SolveContext) -> LpAnswer {
        self.solve_with_norms(lp, &[], context).0
    }
}

/// `‖(f_0(z), …, f_{m−1}(z))‖ ≤ bound` for affine forms `f_j(z) = Σ_i c_ji z_i + d_j`: a
/// second-order cone of dimension `m + 1`, relaxed in the margin program as a limit row is,
/// to `≤ bound (1 + t)`.
#[derive(Debug, Clone, PartialEq)]
pub struct NormBound {
    /// Each form's terms `(i, c_ji)`.
    pub terms: Vec<Vec<(usize, f64)>>,
    /// Each form's constant `d_j`, one per form.
    pub constants: Vec<f64>,
    /// The bound.
    pub bound: f64,
}

impl NormBound {
    /// The cone's dimension, `1 + m`.
    pub fn dim(&self) -> usize {
        1 + self.terms.len()
    }
}

impl ClarabelBackend {
    /// The margin program of `lp` with the norm bounds `norms` as well, each a second-order
    /// cone `(bound σ, f_0(z), …, f_{m−1}(z)) ∈ K_SOC` after the inequality rows; the answer
    /// and each norm bound's dual `(y_0, y_1, …, y_m) ∈ K_SOC`. Every feasible `z` then obeys
    /// `−Σ_j y_{j+1} f_j(z) ≤ ‖(y_1, …, y_m)‖ bound` (Cauchy–Schwarz): a linear row with
    /// which the duals make a Farkas certificate of an LP.
    pub fn solve_with_norms(
        &self,
        lp: &FeasibilityLp,
        norms: &[NormBound],
        context: &SolveContext,
    ) -> (LpAnswer, Vec<Vec<f64>>) {
        let (eq, le) = (&lp.equalities, &lp.inequalities);
        let (m_eq, n) = (eq.len(), lp.num_vars);
        let m_le = le.len();
        let eq_entries = eq.row.iter().zip(&eq.col).zip(&eq.val);
        let le_entries = le.row.iter().zip(&le.col).zip(&le.val);
        let t_column = lp.relaxation_weights.iter().enumerate();
        // Each cone's first row.
        let firsts: Vec<usize> = norms
            .iter()
            .scan(m_eq + m_le, |row, norm| {
                let first = *row;
                *row += norm.dim();
                Some(first)
            })
            .collect();
        let norm_entries = norms.iter().zip(&firsts).flat_map(|(norm, &row)| {
            let forms =
                norm.terms.iter().enumerate().flat_map(move |(j, terms)| {
                    terms.iter().map(move |&(i, c)| (row + 1 + j, i, -c))
                });
            std::iter::once((row, n, -norm.bound)).chain(forms)
        });
        let entries = eq_entries
            .map(|((&r, &c), &v)| (r, c, v))
            .chain(le_entries.map(|((&r, &c), &v)| (r + m_eq, c, v)))
            .chain(t_column.map(|(r, &w)| (r + m_eq, n, -w)))
            .chain(norm_entries)
            .filter(|e| e.2 != 0.0);
        let (mut rows, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
        for (r, c, v) in entries {
            rows.push(r);
            cols.push(c);
            vals.push(v);
        }
        let m = m_eq + m_le + norms.iter().map(NormBound::dim).sum::<usize>();
        let a = CscMatrix::new_from_triplets(m, n + 1, rows, cols, vals);
        // Solved for `s = 1 + t`: `A_le z − w s ≤ b_le − w`, which is `a z ≤ w s` for every
        // limit row (`b = w`). With limits far above the move's own size `t*` is close to
        // −1, and `b + w t` would cancel most of its digits; `s*` has them all.
        let le_rhs = le
            .rhs
            .iter()
            .zip(&lp.relaxation_weights)
            .map(|(b, w)| b - w);
        let b: Vec<f64> = eq
            .rhs
            .iter()
            .copied()
            .chain(le_rhs)
            .chain(
                norms
                    .iter()
                    .flat_map(|norm| std::iter::once(0.0).chain(norm.constants.iter().copied())),
            )
            .collect();
        let p = CscMatrix::zeros((n + 1, n + 1));
        let mut c = vec![0.0; n + 1];
        c[n] = 1.0;
        let mut cones = vec![
            SupportedConeT::ZeroConeT(m_eq),
            SupportedConeT::NonnegativeConeT(m_le),
        ];
        cones.extend(
            norms
                .iter()
                .map(|norm| SupportedConeT::SecondOrderConeT(norm.dim())),
        );
        let time_limit = match context.deadline {
            Some(d) => match d.checked_duration_since(std::time::Instant::now()) {
                Some(left) => left.as_secs_f64(),
                None => return (LpAnswer::Failed(LpFailure::Deadline), Vec::new()),
            },
            None => f64::INFINITY,
        };
        let time_limit = time_limit.min(self.max_seconds.unwrap_or(f64::INFINITY));
        let settings = DefaultSettings {
            verbose: false,
            time_limit,
            tol_feas: self.tolerance,
            tol_gap_abs: self.tolerance,
            tol_gap_rel: self.tolerance,
            tol_infeas_abs: self.tolerance,
            tol_infeas_rel: self.tolerance,
            ..DefaultSettings::default()
        };
        let mut solver = match DefaultSolver::new(&p, &c, &a, &b, &cones, settings) {
            Ok(s) => s,
            Err(e) => {
                let failed = LpAnswer::Failed(LpFailure::ClarabelSetup(e.to_string()));
                return (failed, Vec::new());
            }
        };
        solver.solve();
        let sol = &solver.solution;
        let multipliers = || FarkasCertificate {
            y_eq: sol.z[..m_eq].to_vec(),
            y_le: sol.z[m_eq..m_eq + m_le].to_vec(),
        };
        let norm_duals = norms
            .iter()
            .zip(&firsts)
            .map(|(norm, &first)| sol.z[first..first + norm.dim()].to_vec())
            .collect();
        let answer = match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => LpAnswer::Margin {
                margin: sol.x[n] - 1.0,
                z: sol.x[..n].to_vec(),
                dual: multipliers(),
            },
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                LpAnswer::Infeasible(multipliers())
            }
            SolverStatus::MaxTime => match self.max_seconds {
                Some(seconds) if !context.expired() => {
                    LpAnswer::Failed(LpFailure::OwnTimeLimit(seconds))
                }
                _ => LpAnswer::Failed(LpFailure::Deadline),
            },
            other => LpAnswer::Failed(LpFailure::Clarabel {
                status: format!("{other:?}"),
                iterations: sol.iterations,
            }),
        };
        (answer, norm_duals)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::crane::discretize::zero_order_hold;
    use crate::crane::model::ContinuousModel;
    use crate::planner::lp::HorizonLp;
    use crate::problem::paper_simulation;

    /// The paper's LP at T = 0.0025 s and its N* = 3072: Clarabel takes tens of iterations
    /// of milliseconds each on it.
    fn paper_lp() -> HorizonLp {
        let mut p = paper_simulation();
        p.planner.sample_period = 0.0025;
        let c = ContinuousModel::crane(p.model_kind(), p.crane.rope_length, p.crane.gravity);
        HorizonLp::build(&p, &zero_order_hold(&c, p.planner.sample_period), 3072)
    }

    #[test]
    fn a_solve_past_its_own_time_limit_fails_saying_so() {
        let lp = paper_lp();
        let answer = ClarabelBackend::default()
            .within(1e-3)
            .solve(&lp.lp, &SolveContext::default());
        assert!(
            matches!(answer, LpAnswer::Failed(LpFailure::OwnTimeLimit(s)) if s == 1e-3),
            "{answer:?}"
        );
    }
}
