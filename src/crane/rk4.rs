//! The classical fourth-order Runge-Kutta step, for any fixed-size state.
//!
//! For `y' = f(τ, y)` and a step `h` from `τ`:
//!
//! ```text
//! k1 = f(τ, y)
//! k2 = f(τ + h/2, y + h/2 k1)
//! k3 = f(τ + h/2, y + h/2 k2)
//! k4 = f(τ + h, y + h k3)
//! y(τ + h) ≈ y + h/6 (k1 + 2 k2 + 2 k3 + k4)
//! ```
//!
//! The local error is `O(h⁵)` and the global error `O(h⁴)` when `f` is smooth over the step.
//! The callers make sure it is: the nonlinear planner ([`crate::crane::nonlinear`]) integrates within
//! one sample interval of held input, and the simulator ([`crate::analysis::simulate`]) aligns its steps
//! to the sample instants, where the planned acceleration may jump, and to the instants a
//! disturbance switches, evaluating the input of each step on the closed interval `[τ, τ + h]`
//! of its own piece (so `k4` reads the left limit at the step's end, never the next piece).

/// One RK4 step of `y' = f(τ, y)` from `(tau, y)` over `h`.
pub fn step<const N: usize>(
    f: impl Fn(f64, &[f64; N]) -> [f64; N],
    tau: f64,
    y: &[f64; N],
    h: f64,
) -> [f64; N] {
    let shifted = |k: &[f64; N], by: f64| -> [f64; N] { std::array::from_fn(|i| y[i] + by * k[i]) };
    let k1 = f(tau, y);
    let k2 = f(tau + 0.5 * h, &shifted(&k1, 0.5 * h));
    let k3 = f(tau + 0.5 * h, &shifted(&k2, 0.5 * h));
    let k4 = f(tau + h, &shifted(&k3, h));
    std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cubic_in_time_is_integrated_exactly() {
        // y' = 4τ³ − 3τ² + 2τ: RK4 is Simpson's rule here, exact for cubics.
        let f = |t: f64, _: &[f64; 1]| [4.0 * t.powi(3) - 3.0 * t * t + 2.0 * t];
        let y = step(f, 0.5, &[1.0], 0.25);
        let exact = |t: f64| t.powi(4) - t.powi(3) + t * t;
        assert!((y[0] - (1.0 + exact(0.75) - exact(0.5))).abs() < 1e-15);
    }

    #[test]
    fn the_global_error_is_fourth_order() {
        // y' = y on [0, 1]: halving h divides the error by about 16.
        let run = |n: usize| {
            let h = 1.0 / n as f64;
            let mut y = [1.0];
            for i in 0..n {
                y = step(|_, y: &[f64; 1]| [y[0]], i as f64 * h, &y, h);
            }
            (y[0] - std::f64::consts::E).abs()
        };
        let ratio = run(20) / run(40);
        assert!((ratio - 16.0).abs() < 0.5, "{ratio}");
    }
}
