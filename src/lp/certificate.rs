//! Independent check of a claimed infeasibility (Farkas' lemma with bounded variables).
//!
//! For multipliers `y = (y_eq, y_le)` with `y_le ≥ 0`, every feasible `z` gives
//! `rᵀz = yᵀA z ≤ yᵀb` with `r = Aᵀy` (equality rows contribute `y_eqᵀ b_eq` exactly,
//! inequality rows at most `y_leᵀ b_le`). When every feasible `z` also obeys `|z_i| ≤ R_i`,
//! `rᵀz ≥ −Σ|r_i| R_i`, so `Σ|r_i| R_i < −yᵀb` leaves no feasible `z`. A solver's certificate
//! satisfies `r = 0` only approximately; this test makes it exact, up to floating-point
//! rounding in the sums, which it accounts for with a relative margin.

use super::{FarkasCertificate, FeasibilityLp};
use serde::Serialize;

/// Relative allowance for rounding in the sums: the gap must exceed the residual term by this
/// fraction of the largest summand.
pub const ROUNDING_MARGIN: f64 = 1e-12;

/// What the check found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct InfeasibilityCheck {
    /// `yᵀb` with `y_le` clipped at 0; negative for a useful certificate.
    pub farkas_value: f64,
    /// `Σ |(Aᵀy)_i| R_i`: how far the certificate is from an exact one.
    pub residual_term: f64,
    /// Whether `residual_term < −farkas_value` (with the rounding margin): infeasibility proven.
    pub proven: bool,
}

/// Checks `certificate` for `lp` whose feasible points obey `|z_i| ≤ bounds[i]`.
pub fn check(
    lp: &FeasibilityLp,
    bounds: &[f64],
    certificate: &FarkasCertificate,
) -> InfeasibilityCheck {
    let y_le: Vec<f64> = certificate.y_le.iter().map(|y| y.max(0.0)).collect();
    let y_eq = &certificate.y_eq;
    let mut r = vec![0.0; lp.num_vars];
    lp.equalities.add_transpose_times(y_eq, &mut r);
    lp.inequalities.add_transpose_times(&y_le, &mut r);
    let dot = |y: &[f64], b: &[f64]| y.iter().zip(b).map(|(a, b)| a * b).sum::<f64>();
    let farkas_value = dot(y_eq, &lp.equalities.rhs) + dot(&y_le, &lp.inequalities.rhs);
    let residual_term: f64 = r.iter().zip(bounds).map(|(ri, bi)| ri.abs() * bi).sum();
    let scale = y_eq
        .iter()
        .zip(&lp.equalities.rhs)
        .chain(y_le.iter().zip(&lp.inequalities.rhs))
        .map(|(y, b)| (y * b).abs())
        .fold(0.0, f64::max);
    let proven = farkas_value < 0.0
        && residual_term + ROUNDING_MARGIN * scale * (lp.num_vars as f64) < -farkas_value;
    InfeasibilityCheck {
        farkas_value,
        residual_term,
        proven,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lp::SparseRows;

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
