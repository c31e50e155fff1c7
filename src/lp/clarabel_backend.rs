//! The trusted backend: Clarabel's interior-point method on the sparse LP.
//!
//! Clarabel solves `min ½zᵀPz + cᵀz  s.t.  A z + s = b, s ∈ K`. A feasibility LP maps to
//! `P = 0`, `c = 0`, `A = [A_eq; A_le]`, `K = {0}^{m_eq} × ℝ₊^{m_le}`. On infeasibility Clarabel
//! returns the Farkas multipliers in its dual vector `z`.

use super::{FarkasCertificate, FeasibilityLp, LpAnswer, LpBackend};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// Clarabel with its default tolerances (1e-8), quiet.
#[derive(Debug, Clone, Default)]
pub struct ClarabelBackend;

impl LpBackend for ClarabelBackend {
    fn name(&self) -> &'static str {
        "clarabel"
    }

    fn solve(&self, lp: &FeasibilityLp) -> LpAnswer {
        let (eq, le) = (&lp.equalities, &lp.inequalities);
        let m_eq = eq.len();
        let rows = eq
            .row
            .iter()
            .copied()
            .chain(le.row.iter().map(|r| r + m_eq));
        let cols = eq.col.iter().chain(&le.col).copied();
        let vals = eq.val.iter().chain(&le.val).copied();
        let a = CscMatrix::new_from_triplets(
            m_eq + le.len(),
            lp.num_vars,
            rows.collect(),
            cols.collect(),
            vals.collect(),
        );
        let b: Vec<f64> = eq.rhs.iter().chain(&le.rhs).copied().collect();
        let p = CscMatrix::zeros((lp.num_vars, lp.num_vars));
        let c = vec![0.0; lp.num_vars];
        let cones = [
            SupportedConeT::ZeroConeT(m_eq),
            SupportedConeT::NonnegativeConeT(le.len()),
        ];
        let settings = DefaultSettings {
            verbose: std::env::var("CRANEPLAN_VERBOSE").is_ok(),
            ..DefaultSettings::default()
        };
        let mut solver = match DefaultSolver::new(&p, &c, &a, &b, &cones, settings) {
            Ok(s) => s,
            Err(e) => return LpAnswer::Failed(format!("clarabel setup: {e}")),
        };
        solver.solve();
        let sol = &solver.solution;
        match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => LpAnswer::Feasible(sol.x.clone()),
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                LpAnswer::Infeasible(FarkasCertificate {
                    y_eq: sol.z[..m_eq].to_vec(),
                    y_le: sol.z[m_eq..].to_vec(),
                })
            }
            other => LpAnswer::Failed(format!(
                "clarabel stopped with status {other:?} after {} iterations",
                sol.iterations
            )),
        }
    }
}
