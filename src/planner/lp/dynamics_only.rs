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
//! certificate ([`super::certificate`]), rounding included. Computed, `r` carries rounding of
//! `‖b_eq‖` in `A_eq`'s range, which swamps the proof when the target is only just off the
//! reachable set; one more projection, `y = r − A_eq A_eq⁺ r`, removes it (`A_eqᵀ y` is then
//! rounding of `‖r‖`). This decides the horizon before a warm start or a solver is asked, so a
//! plan that stops within the arrival tolerance of a target it cannot reach is never taken
//! for one that arrives.
//!
//! With as many samples as states the system is square, and when it is regular the dynamics
//! fix the plan: one point `z*` meets the equalities, and the margin LP's optimum is
//! `t* = max_r (a_r z* − b_r) / w_r` over the inequality rows ([`fixed`]). That is the
//! fewest samples a move far smaller than its limits can take, where both interior-point
//! solvers meet a single feasible point with every limit millions of times loose and stall.
//! When `t* > 0`, with `r` the row that sets it, `y_le = e_r / w_r` and `y_eq` solving
//! `A_eqᵀ y_eq = −a_r / w_r` make a Farkas certificate: `Aᵀy = 0` and
//! `bᵀy = (b_r − a_r z*) / w_r = −t*`.

use super::{FarkasCertificate, FeasibilityLp, LpAnswer};
use nalgebra::{DMatrix, DVector, SVD};

/// The name its answers are recorded under, as a backend's are.
pub const NAME: &str = "dynamics-only";

/// Most equality rows decided this way (5 states × fewer than 5 samples, with room).
pub const MAX_ROWS: usize = 64;

/// Least-squares residuals below this, relative to `‖b_eq‖`, count as reachable: rounding of
/// the start itself (a replan's measured state is a simulation's), which no certificate could
/// prove off the set; above it the independent check decides whether the certificate proves.
pub const REACHABLE: f64 = 1e-12;

/// The certificate that `lp`'s equalities cannot hold, when they cannot and the system is
/// small enough; `None` when they can (the limits decide) or the system is large.
pub fn certificate(lp: &FeasibilityLp) -> Option<FarkasCertificate> {
    let (a, b) = equalities(lp)?;
    let svd = a.clone().svd(true, true);
    let rank_floor = 1e-12 * svd.singular_values.max();
    let z = svd.solve(&b, rank_floor).ok()?;
    let residual = &b - &a * z;
    let unreachable = residual.norm() > REACHABLE * b.norm();
    if !unreachable {
        return None;
    }
    // `r` was computed as a difference of terms of the size of `b`, so `A_eqᵀ r` is rounding
    // of `‖b‖`, not of `‖r‖`: far above `r`'s own size when the target is only just off the
    // reachable set. Projecting `r` once more on the left null space, `y = r − A_eq A_eq⁺ r`,
    // leaves `A_eqᵀ y` at rounding of `‖r‖`, and `b_eqᵀ y = ‖y‖²` still.
    let correction = svd.solve(&residual, rank_floor).ok()?;
    let null = &residual - &a * correction;
    Some(FarkasCertificate {
        y_eq: null.iter().map(|r| -r).collect(),
        y_le: vec![0.0; lp.inequalities.len()],
    })
}

/// `A_eq` and `b_eq` of `lp` as a dense system, when it has rows and is small enough.
fn equalities(lp: &FeasibilityLp) -> Option<(DMatrix<f64>, DVector<f64>)> {
    let eq = &lp.equalities;
    let (rows, cols) = (eq.len(), lp.num_vars);
    if rows == 0 || rows > MAX_ROWS || cols > MAX_ROWS {
        return None;
    }
    let mut a = DMatrix::zeros(rows, cols);
    for ((&r, &c), &v) in eq.row.iter().zip(&eq.col).zip(&eq.val) {
        a[(r, c)] += v;
    }
    Some((a, DVector::from_column_slice(&eq.rhs)))
}

/// The least singular value of a regular square system, relative to the largest.
pub const REGULAR: f64 = 1e-12;

/// The margin LP's answer when `lp`'s equalities are a regular square system (the dynamics
/// fix the plan, see the module docs); `None` otherwise, or when a row without weight
/// (`w_r = 0`, which no `t` relaxes) decides.
pub fn fixed(lp: &FeasibilityLp) -> Option<LpAnswer> {
    let (a, b) = equalities(lp)?;
    if a.nrows() != a.ncols() || lp.inequalities.is_empty() {
        return None;
    }
    let svd = a.svd(true, true);
    if svd.singular_values.min() <= REGULAR * svd.singular_values.max() {
        return None;
    }
    let z = svd.solve(&b, 0.0).ok()?;
    let le = &lp.inequalities;
    let mut value = le.rhs.iter().map(|b| -b).collect::<Vec<f64>>();
    for ((&r, &c), &v) in le.row.iter().zip(&le.col).zip(&le.val) {
        value[r] += v * z[c];
    }
    // (a_r z* − b_r) / w_r, the row that sets t*.
    let mut worst: Option<(usize, f64)> = None;
    for (r, (&excess, &w)) in value.iter().zip(&lp.relaxation_weights).enumerate() {
        if w <= 0.0 {
            if excess > 0.0 {
                return None;
            }
            continue;
        }
        let t = excess / w;
        if worst.is_none_or(|(_, best)| t > best) {
            worst = Some((r, t));
        }
    }
    let (r, margin) = worst?;
    let w = lp.relaxation_weights[r];
    let mut y_le = vec![0.0; le.len()];
    y_le[r] = 1.0 / w;
    // A_eqᵀ y_eq = −a_r / w_r.
    let mut a_r = DVector::zeros(lp.num_vars);
    for ((&row, &c), &v) in le.row.iter().zip(&le.col).zip(&le.val) {
        if row == r {
            a_r[c] -= v / w;
        }
    }
    // With A_eq = U Σ Vᵀ, A_eqᵀ = V Σ Uᵀ: the same decomposition, transposed.
    let transposed = SVD {
        u: svd.v_t.as_ref().map(|v_t| v_t.transpose()),
        v_t: svd.u.as_ref().map(|u| u.transpose()),
        singular_values: svd.singular_values.clone(),
    };
    let y_eq = transposed.solve(&a_r, 0.0).ok()?;
    Some(LpAnswer::Margin {
        margin,
        z: z.iter().copied().collect(),
        dual: FarkasCertificate {
            y_eq: y_eq.iter().copied().collect(),
            y_le,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::lp::{certificate, SparseRows};

    /// `z₀ + z₁ = 1`, `z₀ − z₁ = 0` (so `z* = (½, ½)`), `|z₀| ≤ 1`, and `z₁ ≤ bound`
    /// weighted by `bound`.
    fn square(bound: f64) -> FeasibilityLp {
        let mut equalities = SparseRows::default();
        for (sign, rhs) in [(1.0, 1.0), (-1.0, 0.0)] {
            let row = equalities.push_row(rhs);
            equalities.add(row, 0, 1.0);
            equalities.add(row, 1, sign);
        }
        let mut inequalities = SparseRows::default();
        for (col, sign, rhs) in [(0, 1.0, 1.0), (0, -1.0, 1.0), (1, 1.0, bound)] {
            let row = inequalities.push_row(rhs);
            inequalities.add(row, col, sign);
        }
        FeasibilityLp {
            num_vars: 2,
            equalities,
            inequalities,
            relaxation_weights: vec![1.0, 1.0, bound],
            stages: None,
        }
    }

    fn margin_and_point(answer: LpAnswer) -> (f64, Vec<f64>, FarkasCertificate) {
        match answer {
            LpAnswer::Margin { margin, z, dual } => (margin, z, dual),
            other => panic!("expected a margin, got {other:?}"),
        }
    }

    #[test]
    fn the_one_point_the_equalities_allow_gives_the_margin_of_its_tightest_row() {
        // Rows at z*: z₀ − 1 = −½, −z₀ − 1 = −3/2, z₁ − 1 = −½ over weight 1.
        let (margin, z, _) = margin_and_point(fixed(&square(1.0)).unwrap());
        assert!((margin + 0.5).abs() < 1e-15, "{margin}");
        assert!(
            (z[0] - 0.5).abs() < 1e-15 && (z[1] - 0.5).abs() < 1e-15,
            "{z:?}"
        );
    }

    #[test]
    fn a_broken_row_at_that_point_gives_a_certificate_the_independent_check_proves() {
        // z₁ ≤ ¼ with weight ¼: t* = (½ − ¼) / ¼ = 1.
        let lp = square(0.25);
        let (margin, _, dual) = margin_and_point(fixed(&lp).unwrap());
        assert!((margin - 1.0).abs() < 1e-14, "{margin}");
        let check = certificate::check(&lp, &[1.0, 1.0], &dual);
        assert!(check.proven, "{check:?}");
        assert!((check.farkas_value + margin).abs() < 1e-14, "{check:?}");
    }

    #[test]
    fn a_target_just_off_the_reachable_set_is_proven_unreachable() {
        // z₀ = 1, z₁ = 1, z₀ + z₁ = 2 + δ with |z| ≤ 1000: off by δ = 1e-7, a residual of
        // δ/√3 against rounding of the right-hand sides' size, 2e-16 · 1000 per column.
        let mut equalities = SparseRows::default();
        for (cols, rhs) in [(&[0][..], 1.0), (&[1][..], 1.0), (&[0, 1][..], 2.0 + 1e-7)] {
            let row = equalities.push_row(rhs);
            for &col in cols {
                equalities.add(row, col, 1.0);
            }
        }
        let lp = FeasibilityLp {
            num_vars: 2,
            equalities,
            inequalities: SparseRows::default(),
            relaxation_weights: Vec::new(),
            stages: None,
        };
        let cert = certificate(&lp).expect("unreachable");
        let check = certificate::check(&lp, &[1000.0, 1000.0], &cert);
        assert!(check.proven, "{check:?}");
        // bᵀy = −‖y‖², ‖y‖ = δ/√3.
        assert!(
            (check.farkas_value + 1e-14 / 3.0).abs() < 1e-20,
            "{check:?}"
        );
        // On the reachable set itself (δ = 0) there is nothing to prove.
        let mut reachable = lp.clone();
        reachable.equalities.rhs[2] = 2.0;
        assert!(certificate(&reachable).is_none());
    }

    #[test]
    fn a_system_that_is_not_square_and_regular_is_left_to_the_solvers() {
        let mut singular = square(1.0);
        singular.equalities.val[3] = 1.0; // z₀ + z₁ = 0 beside z₀ + z₁ = 1
        assert!(fixed(&singular).is_none());
        let mut tall = square(1.0);
        let row = tall.equalities.push_row(0.5);
        tall.equalities.add(row, 0, 1.0);
        assert!(fixed(&tall).is_none());
    }
}
