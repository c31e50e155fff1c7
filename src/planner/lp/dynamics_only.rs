//! Horizons too short for the dynamics alone, decided exactly instead of by an LP solver.
//!
//! With fewer samples than states, `N` inputs span at most an `N`-dimensional set of end
//! states, and a target off it cannot be reached whatever the limits. An interior-point
//! solver has to detect that infeasibility numerically, and on moves far smaller than the
//! limits (micrometres with limits of metres per second) it stalls or claims a plan. The
//! equality rows of such a horizon are a small dense system `A_eq z = b_eq`; its
//! least-squares residual `r = b_eq − A_eq z*` satisfies `A_eqᵀ r = 0` (the normal
//! equations), and when `r ≠ 0`, `y_eq = −r` is a Farkas certificate: `A_eqᵀ y_eq = 0` and
//! `b_eqᵀ y_eq = −‖r‖² < 0`. It is checked by the same independent test as every solver's
//! certificate ([`super::certificate`]), rounding included.

use super::{FarkasCertificate, FeasibilityLp};
use nalgebra::{DMatrix, DVector};

/// Most equality rows decided this way (5 states × fewer than 5 samples, with room).
pub const MAX_ROWS: usize = 64;

/// Least-squares residuals below this, relative to `‖b_eq‖`, count as reachable.
pub const REACHABLE: f64 = 1e-9;

/// The certificate that `lp`'s equalities cannot hold, when they cannot and the system is
/// small enough; `None` when they can (the limits decide) or the system is large.
pub fn certificate(lp: &FeasibilityLp) -> Option<FarkasCertificate> {
    let eq = &lp.equalities;
    let (rows, cols) = (eq.len(), lp.num_vars);
    if rows == 0 || rows > MAX_ROWS || cols > MAX_ROWS {
        return None;
    }
    let mut a = DMatrix::zeros(rows, cols);
    for ((&r, &c), &v) in eq.row.iter().zip(&eq.col).zip(&eq.val) {
        a[(r, c)] += v;
    }
    let b = DVector::from_column_slice(&eq.rhs);
    let svd = a.clone().svd(true, true);
    let rank_floor = 1e-12 * svd.singular_values.max();
    let z = svd.solve(&b, rank_floor).ok()?;
    let residual = &b - &a * z;
    let unreachable = residual.norm() > REACHABLE * b.norm();
    if !unreachable {
        return None;
    }
    Some(FarkasCertificate {
        y_eq: residual.iter().map(|r| -r).collect(),
        y_le: vec![0.0; lp.inequalities.len()],
    })
}
