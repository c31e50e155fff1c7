//! The transition matrix of a linear time-varying system `Y' = M(t) Y`, `Y(t₀) = I`, by
//! three-stage Gauss–Legendre collocation (order 6) with step doubling.
//!
//! One step of length `h` from `τ` solves the stage equations
//!
//! ```text
//! K_i = M(τ + c_i h) (Y + h Σ_j a_ij K_j),   i = 1, 2, 3,
//! Y(τ + h) ≈ Y + h Σ_i b_i K_i,
//! ```
//!
//! with the tableau `c = (1/2 − √15/10, 1/2, 1/2 + √15/10)`, `b = (5/18, 4/9, 5/18)` and
//!
//! ```text
//! a = [ 5/36           2/9 − √15/15   5/36 − √15/30 ]
//!     [ 5/36 + √15/24  2/9            5/36 − √15/24 ]
//!     [ 5/36 + √15/30  2/9 + √15/15   5/36          ]
//! ```
//!
//! On a linear system the stage equations are one linear solve of size `3p` (`p` the order
//! of `M`). The local error is `O(h⁷)` where `M` is smooth over the step, so the caller splits
//! the interval where `M` is not (for a hoist profile, at the instants `l''` jumps).
//!
//! [`transition`] integrates with `m = 1, 2, 4, …` equal steps until two successive results
//! agree to [`AGREEMENT`] relative to the larger entry; the error of the finer one is then
//! about `1/(2⁶ − 1)` of that difference, far below the 1e-10 the planner needs.

use nalgebra::DMatrix;

/// How closely two successive step doublings must agree (relative to `max(1, max |Y|)`).
pub const AGREEMENT: f64 = 1e-13;
/// Most steps [`transition`] takes on one interval before it stops doubling.
pub const MAX_STEPS: usize = 1 << 12;

/// The Gauss–Legendre nodes `c_i`, weights `b_i` and matrix `a_ij` (module docs).
fn tableau() -> ([f64; 3], [f64; 3], [[f64; 3]; 3]) {
    let r = 15f64.sqrt();
    let c = [0.5 - r / 10.0, 0.5, 0.5 + r / 10.0];
    let b = [5.0 / 18.0, 4.0 / 9.0, 5.0 / 18.0];
    let a = [
        [5.0 / 36.0, 2.0 / 9.0 - r / 15.0, 5.0 / 36.0 - r / 30.0],
        [5.0 / 36.0 + r / 24.0, 2.0 / 9.0, 5.0 / 36.0 - r / 24.0],
        [5.0 / 36.0 + r / 30.0, 2.0 / 9.0 + r / 15.0, 5.0 / 36.0],
    ];
    (c, b, a)
}

/// `Y(from + h)` from `y = Y(from)` by one collocation step; `None` when the stage equations
/// are singular (an `h` too long for `M`: [`transition`] then halves it).
fn step(
    m: &impl Fn(f64) -> DMatrix<f64>,
    from: f64,
    h: f64,
    y: &DMatrix<f64>,
) -> Option<DMatrix<f64>> {
    let (c, b, a) = tableau();
    let p = y.nrows();
    let stages: Vec<DMatrix<f64>> = c.iter().map(|ci| m(from + ci * h)).collect();
    // [I − h a_ij M_i] K = [M_i Y], blockwise.
    let mut system = DMatrix::identity(3 * p, 3 * p);
    let mut rhs = DMatrix::zeros(3 * p, y.ncols());
    for (i, (stage, row)) in stages.iter().zip(&a).enumerate() {
        for (j, aij) in row.iter().enumerate() {
            let mut block = system.view_mut((i * p, j * p), (p, p));
            block -= stage * (h * aij);
        }
        rhs.view_mut((i * p, 0), (p, y.ncols()))
            .copy_from(&(stage * y));
    }
    let k = system.lu().solve(&rhs)?;
    let mut next = y.clone();
    for (i, bi) in b.iter().enumerate() {
        next += k.view((i * p, 0), (p, y.ncols())) * (h * bi);
    }
    next.iter().all(|v| v.is_finite()).then_some(next)
}

/// `Y(to)` for `Y' = M(t) Y`, `Y(from) = I`, with `M` smooth on `[from, to]`, to the
/// agreement of the module docs (the result of [`MAX_STEPS`] steps if that does not reach it,
/// which on a smooth `M` only rounding could prevent; NaN if even those steps are singular,
/// which the plan's verification then refuses).
pub fn transition(m: impl Fn(f64) -> DMatrix<f64>, from: f64, to: f64) -> DMatrix<f64> {
    let p = m(from).nrows();
    let run = |steps: usize| {
        let h = (to - from) / steps as f64;
        (0..steps).try_fold(DMatrix::identity(p, p), |y, i| {
            step(&m, from + i as f64 * h, h, &y)
        })
    };
    let mut steps = 1;
    let mut coarse = run(steps);
    while steps < MAX_STEPS {
        steps *= 2;
        let fine = run(steps);
        if let (Some(fine), Some(coarse)) = (&fine, &coarse) {
            let size = fine.amax().max(1.0);
            if (fine - coarse).amax() <= AGREEMENT * size {
                return fine.clone();
            }
        }
        coarse = fine;
    }
    // At MAX_STEPS steps of a smooth M the stage equations are far from singular.
    coarse.unwrap_or_else(|| DMatrix::from_element(p, p, f64::NAN))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tableau_is_consistent() {
        let (c, b, a) = tableau();
        assert!((b.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        for i in 0..3 {
            assert!((a[i].iter().sum::<f64>() - c[i]).abs() < 1e-15);
        }
        // Order conditions Σ b_i c_i^(k−1) = 1/k up to k = 6.
        for k in 1..=6 {
            let sum: f64 = (0..3).map(|i| b[i] * c[i].powi(k - 1)).sum();
            assert!((sum - 1.0 / k as f64).abs() < 1e-15, "k = {k}");
        }
    }

    #[test]
    fn a_constant_system_gives_its_matrix_exponential() {
        let m = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -8.0, -0.3]);
        let got = transition(|_| m.clone(), 0.2, 0.45);
        let want = (&m * 0.25).exp();
        assert!((got - want).amax() < 1e-14);
    }

    #[test]
    fn a_time_varying_scalar_gives_its_closed_form() {
        // y' = t y: y(t) = exp((t² − t₀²)/2).
        let got = transition(|t| DMatrix::from_element(1, 1, t), 0.5, 2.0);
        let want = ((4.0f64 - 0.25) / 2.0).exp();
        assert!((got[(0, 0)] / want - 1.0).abs() < 1e-13, "{}", got[(0, 0)]);
    }
}
