//! Independent check of a claimed infeasibility (Farkas' lemma with bounded variables).
//!
//! For multipliers `y = (y_eq, y_le)` with `y_le ≥ 0`, every feasible `z` gives
//! `rᵀz = yᵀA z ≤ yᵀb` with `r = Aᵀy` (equality rows contribute `y_eqᵀ b_eq` exactly,
//! inequality rows at most `y_leᵀ b_le`). When every feasible `z` also obeys `|z_i| ≤ R_i`,
//! `rᵀz ≥ −Σ|r_i| R_i`, so `Σ|r_i| R_i < −yᵀb` leaves no feasible `z`. A solver's certificate
//! satisfies `r = 0` only approximately; this test makes it exact.
//!
//! Floating-point rounding is bounded, not guessed: a computed sum of `k` products differs from
//! the exact one by at most `γ_k Σ|products|`, `γ_k = k u / (1 − k u)`, `u = 2⁻⁵³` (Higham,
//! *Accuracy and Stability of Numerical Algorithms*, eq. 3.5). The test adds these bounds to
//! the residual term and subtracts them from the gap. What is proven is the infeasibility of
//! the LP exactly as built, in floating point.

use super::{FarkasCertificate, FeasibilityLp};
use serde::Serialize;

/// What the check found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct InfeasibilityCheck {
    /// `yᵀb` with `y_le` clipped at 0; negative for a useful certificate.
    pub farkas_value: f64,
    /// Upper bound on `Σ |(Aᵀy)_i| R_i`, rounding included: how far from exact the
    /// certificate is.
    pub residual_term: f64,
    /// Whether `residual_term < −farkas_value` after rounding bounds: infeasibility proven.
    pub proven: bool,
}

/// `γ_k`: bound on the relative rounding error of a sum of `k` floating-point products.
fn gamma(k: usize) -> f64 {
    let ku = k as f64 * (f64::EPSILON / 2.0);
    ku / (1.0 - ku)
}

/// Checks `certificate` for `lp` whose feasible points obey `|z_i| ≤ bounds[i]`.
pub fn check(
    lp: &FeasibilityLp,
    bounds: &[f64],
    certificate: &FarkasCertificate,
) -> InfeasibilityCheck {
    let y_le: Vec<f64> = certificate.y_le.iter().map(|y| y.max(0.0)).collect();
    let y_eq = &certificate.y_eq;
    // r = Aᵀy and Σ|A_ji y_j| per column, for its rounding bound.
    let mut r = vec![0.0; lp.num_vars];
    let mut r_abs = vec![0.0; lp.num_vars];
    let mut terms = vec![0usize; lp.num_vars];
    for (rows, y) in [(&lp.equalities, y_eq.as_slice()), (&lp.inequalities, &y_le)] {
        for ((&row, &col), &val) in rows.row.iter().zip(&rows.col).zip(&rows.val) {
            r[col] += val * y[row];
            r_abs[col] += (val * y[row]).abs();
            terms[col] += 1;
        }
    }
    let products = y_eq
        .iter()
        .zip(&lp.equalities.rhs)
        .chain(y_le.iter().zip(&lp.inequalities.rhs))
        .map(|(y, b)| y * b);
    let (farkas_value, farkas_abs) = products.fold((0.0, 0.0), |(s, a), p| (s + p, a + p.abs()));
    let rows = lp.equalities.len() + lp.inequalities.len();
    let farkas_error = gamma(rows) * farkas_abs;
    let residual: f64 = (0..lp.num_vars)
        .map(|i| (r[i].abs() + gamma(terms[i]) * r_abs[i]) * bounds[i])
        .sum();
    let residual_term = residual * (1.0 + gamma(lp.num_vars + 1));
    InfeasibilityCheck {
        farkas_value,
        residual_term,
        proven: residual_term < -farkas_value - farkas_error,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::lp::SparseRows;

    fn two_rows() -> FeasibilityLp {
        // z ≤ 1 and −z ≤ −2 (z ≥ 2): infeasible; y = (1, 1) sums to 0·z ≤ −1.
        let mut le = SparseRows::default();
        let r0 = le.push_row(1.0);
        le.add(r0, 0, 1.0);
        let r1 = le.push_row(-2.0);
        le.add(r1, 0, -1.0);
        FeasibilityLp {
            num_vars: 1,
            equalities: SparseRows::default(),
            inequalities: le,
            relaxation_weights: vec![1.0, 2.0],
            stages: None,
        }
    }

    #[test]
    fn an_exact_certificate_is_proven() {
        let cert = FarkasCertificate {
            y_eq: vec![],
            y_le: vec![1.0, 1.0],
        };
        let c = check(&two_rows(), &[10.0], &cert);
        assert!(c.proven);
        assert_eq!(c.farkas_value, -1.0);
    }

    #[test]
    fn an_inexact_certificate_is_proven_only_within_bounds() {
        // y = (1, 1.05): residual 0.05 per unit of |z|. With |z| ≤ 10, 0.5 < 1.1: proven.
        // With |z| ≤ 100, 5 > 1.1: not proven.
        let cert = FarkasCertificate {
            y_eq: vec![],
            y_le: vec![1.0, 1.05],
        };
        assert!(check(&two_rows(), &[10.0], &cert).proven);
        assert!(!check(&two_rows(), &[100.0], &cert).proven);
    }

    #[test]
    fn a_certificate_of_a_feasible_lp_fails() {
        let mut lp = two_rows();
        lp.inequalities.rhs[1] = -0.5; // z ≥ 0.5 and z ≤ 1: feasible
        let cert = FarkasCertificate {
            y_eq: vec![],
            y_le: vec![1.0, 1.0],
        };
        assert!(!check(&lp, &[10.0], &cert).proven);
    }
}
