//! The trusted backend: Clarabel's interior-point method on the sparse LP.
//!
//! Clarabel solves `min ½xᵀPx + cᵀx  s.t.  A x + s = b, s ∈ K` with dual `max −bᵀy` s.t.
//! `Aᵀy + c = 0`, `y ∈ K*`. The margin LP of a feasibility LP maps to `x = (z, t)`, `P = 0`,
//! `c = e_t`, `A = [[A_eq, 0]; [A_le, −w]]`, `K = {0}^{m_eq} × ℝ₊^{m_le}`. At the optimum
//! `Aᵀy = 0` on the `z` columns and `bᵀy = −t*`; when even the equalities are infeasible
//! Clarabel returns the Farkas multipliers in its dual vector instead.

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
        let (m_eq, n) = (eq.len(), lp.num_vars);
        let eq_entries = eq.row.iter().zip(&eq.col).zip(&eq.val);
        let le_entries = le.row.iter().zip(&le.col).zip(&le.val);
        let t_column = lp.relaxation_weights.iter().enumerate();
        let entries = eq_entries
            .map(|((&r, &c), &v)| (r, c, v))
            .chain(le_entries.map(|((&r, &c), &v)| (r + m_eq, c, v)))
            .chain(t_column.map(|(r, &w)| (r + m_eq, n, -w)))
            .filter(|e| e.2 != 0.0);
        let (mut rows, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
        for (r, c, v) in entries {
            rows.push(r);
            cols.push(c);
            vals.push(v);
        }
        let a = CscMatrix::new_from_triplets(m_eq + le.len(), n + 1, rows, cols, vals);
        let b: Vec<f64> = eq.rhs.iter().chain(&le.rhs).copied().collect();
        let p = CscMatrix::zeros((n + 1, n + 1));
        let mut c = vec![0.0; n + 1];
        c[n] = 1.0;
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
        let multipliers = || FarkasCertificate {
            y_eq: sol.z[..m_eq].to_vec(),
            y_le: sol.z[m_eq..].to_vec(),
        };
        match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => LpAnswer::Margin {
                margin: sol.x[n],
                z: sol.x[..n].to_vec(),
                dual: multipliers(),
            },
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                LpAnswer::Infeasible(multipliers())
            }
            other => LpAnswer::Failed(format!(
                "clarabel stopped with status {other:?} after {} iterations",
                sol.iterations
            )),
        }
    }
}
