//! Exact solution of the linearized crane over one interval of constant jerk.
//!
//! With `a(τ) = a + j τ` the trolley obeys
//! `x(τ) = x + v τ + a τ²/2 + j τ³/6`, `v(τ) = v + a τ + j τ²/2`,
//! and the small-angle pendulum `θ'' + w² θ = -a(τ)/l`, `w² = g/l`, has the solution
//! `θ(τ) = -(a + j τ)/g + C cos wτ + D sin wτ` with `C = θ + a/g`, `D = (ω + j/g)/w`,
//! `ω(τ) = -j/g - C w sin wτ + D w cos wτ`.
//!
//! The acceleration-driven model is the case `j = 0` with `a` the held input. This module
//! shares no code with the matrix-exponential discretization, so that re-simulating a plan
//! with it is an independent check of the planner.

/// Full continuous state of the linearized crane at one instant (SI units, radians).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CraneState {
    /// Trolley position (m).
    pub x: f64,
    /// Trolley velocity (m/s).
    pub v: f64,
    /// Swing angle (rad).
    pub theta: f64,
    /// Swing rate (rad/s).
    pub omega: f64,
    /// Trolley acceleration (m/s²).
    pub a: f64,
}

/// Advances `state` by `tau` seconds with constant jerk `jerk` (m/s³), starting from
/// acceleration `state.a`, on a rope of length `rope_length` under gravity `gravity`.
pub fn advance(
    state: CraneState,
    jerk: f64,
    tau: f64,
    rope_length: f64,
    gravity: f64,
) -> CraneState {
    let w = (gravity / rope_length).sqrt();
    let (s, c) = (w * tau).sin_cos();
    let CraneState {
        x,
        v,
        theta,
        omega,
        a,
    } = state;
    let big_c = theta + a / gravity;
    let big_d = (omega + jerk / gravity) / w;
    CraneState {
        x: x + v * tau + a * tau * tau / 2.0 + jerk * tau * tau * tau / 6.0,
        v: v + a * tau + jerk * tau * tau / 2.0,
        theta: -(a + jerk * tau) / gravity + big_c * c + big_d * s,
        omega: -jerk / gravity - big_c * w * s + big_d * w * c,
        a: a + jerk * tau,
    }
}

/// Exact `max |θ(τ)|` over `0 ≤ τ ≤ duration` from `state` under constant `jerk`.
///
/// With `C`, `D` as in [`advance`], `θ'(τ) = −j/g + R w cos(wτ + φ)` where `R = √(C² + D²)`
/// and `φ = atan2(C, D)`. Interior extrema solve `cos(wτ + φ) = j/(g w R)`, i.e.
/// `wτ = ±acos(j/(g w R)) − φ + 2πm`; the maximum is at one of them or at an end.
pub fn max_abs_swing(
    state: CraneState,
    jerk: f64,
    duration: f64,
    rope_length: f64,
    gravity: f64,
) -> f64 {
    let w = (gravity / rope_length).sqrt();
    let big_c = state.theta + state.a / gravity;
    let big_d = (state.omega + jerk / gravity) / w;
    let r = big_c.hypot(big_d);
    let at = |tau: f64| advance(state, jerk, tau, rope_length, gravity).theta.abs();
    let mut best = at(0.0).max(at(duration));
    let c = jerk / (gravity * w * r);
    if r == 0.0 || c.abs() > 1.0 {
        return best;
    }
    let phi = big_c.atan2(big_d);
    let period = 2.0 * std::f64::consts::PI;
    for root in [c.acos(), -c.acos()] {
        // wτ = root − φ + 2πm for every m with 0 < τ < duration.
        let first = ((phi - root) / period).ceil();
        let mut m = first;
        loop {
            let tau = (root - phi + period * m) / w;
            if tau >= duration {
                break;
            }
            if tau > 0.0 {
                best = best.max(at(tau));
            }
            m += 1.0;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_swing_maximum_matches_a_dense_search() {
        let (l, g) = (1.2, 9.8);
        let cases = [
            (
                CraneState {
                    theta: 0.05,
                    omega: -0.2,
                    a: 0.8,
                    ..Default::default()
                },
                0.0,
                0.1,
            ),
            (
                CraneState {
                    theta: -0.02,
                    omega: 0.3,
                    a: -1.0,
                    ..Default::default()
                },
                2.0,
                0.5,
            ),
            (
                CraneState {
                    theta: 0.0,
                    omega: 0.0,
                    a: 1.0,
                    ..Default::default()
                },
                0.0,
                5.0,
            ),
            (
                CraneState {
                    theta: 0.01,
                    omega: 0.01,
                    a: 0.0,
                    ..Default::default()
                },
                -3.0,
                0.02,
            ),
        ];
        for (s, j, d) in cases {
            let exact = max_abs_swing(s, j, d, l, g);
            let steps = 200_000;
            let dense = (0..=steps)
                .map(|i| advance(s, j, d * i as f64 / steps as f64, l, g).theta.abs())
                .fold(0.0, f64::max);
            assert!(exact >= dense - 1e-15, "{exact} < {dense}");
            assert!(exact - dense < 1e-9, "{exact} vs {dense}");
        }
    }

    #[test]
    fn free_pendulum_rotates_in_phase_space() {
        // With no trolley motion, (θ, ω/w) rotates by wτ: a quarter period turns θ into -ω/w.
        let (l, g): (f64, f64) = (1.2, 9.8);
        let w = (g / l).sqrt();
        let quarter = std::f64::consts::FRAC_PI_2 / w;
        let s0 = CraneState {
            theta: 0.1,
            ..Default::default()
        };
        let s1 = advance(s0, 0.0, quarter, l, g);
        assert!(s1.theta.abs() < 1e-15);
        assert!((s1.omega + 0.1 * w).abs() < 1e-14);
    }

    #[test]
    fn constant_acceleration_shifts_the_equilibrium() {
        // Under constant a the pendulum oscillates about θ = -a/g; starting at rest at that
        // angle it stays there.
        let (l, g, acc) = (0.75, 9.81, 0.5);
        let s0 = CraneState {
            theta: -acc / g,
            a: acc,
            ..Default::default()
        };
        let s1 = advance(s0, 0.0, 0.37, l, g);
        assert!((s1.theta + acc / g).abs() < 1e-15);
        assert!(s1.omega.abs() < 1e-15);
        assert!((s1.x - acc * 0.37 * 0.37 / 2.0).abs() < 1e-15);
    }

    #[test]
    fn splitting_an_interval_gives_the_same_state() {
        let (l, g): (f64, f64) = (1.2, 9.8);
        let s0 = CraneState {
            x: 0.3,
            v: -0.2,
            theta: 0.05,
            omega: -0.1,
            a: 0.4,
        };
        let whole = advance(s0, 1.5, 0.3, l, g);
        let half = advance(advance(s0, 1.5, 0.1, l, g), 1.5, 0.2, l, g);
        for (p, q) in [
            (whole.x, half.x),
            (whole.v, half.v),
            (whole.theta, half.theta),
            (whole.omega, half.omega),
            (whole.a, half.a),
        ] {
            assert!((p - q).abs() < 1e-14, "{p} vs {q}");
        }
    }
}
