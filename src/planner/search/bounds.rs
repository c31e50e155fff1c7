//! A valid lower bound on the horizon: the rigid-body time-optimal move.
//!
//! Every plan moves the trolley from `(x0, v0)` to `(x_f, 0)` with `|a(t)| ≤ a_max` and
//! `|v(t)| ≤ v_max` for all `t`: the acceleration is held (acceleration model) or linear
//! (jerk model) between samples, and the velocity is linear between samples in the
//! acceleration model. In the jerk model the velocity is quadratic between samples and may
//! exceed the sampled bound by at most `j_max T²/8`, so the bound uses that larger velocity.
//! The swing is ignored, so the double integrator's minimum time `t_rb` bounds the arrival
//! time from below: `N* ≥ ⌈t_rb / T⌉`.
//!
//! `t_rb` is the bang-(cruise)-bang closed form: with `d = x_f − x0 ≥ 0` (mirror otherwise)
//! and stopping distance `s = v0|v0|/(2 a_max)`:
//! * if `v0 ≥ 0` and `s ≤ d`: peak `v_p = √((2 a_max d + v0²)/2)`; if `v_p ≤ v_max`,
//!   `t = (2 v_p − v0)/a_max`, else `t = (2 v_max − v0)/a_max + (d − (2 v_max² − v0²)/(2 a_max))/v_max`;
//! * otherwise stop first and move back: `t = |v0|/a_max + t_rr(|d − s|)`, with the
//!   rest-to-rest time `t_rr(D) = D/v_max + v_max/a_max` when `D ≥ v_max²/a_max`, else `2√(D/a_max)`.

use crate::crane::model::ModelKind;
use crate::problem::Problem;

/// Minimum time (s) for a double integrator from `(0, v0)` to `(d, 0)` with `|v| ≤ v_max`,
/// `|a| ≤ a_max`; requires `|v0| ≤ v_max`.
pub fn rigid_body_time(d: f64, v0: f64, v_max: f64, a_max: f64) -> f64 {
    let (d, v0) = if d < 0.0 { (-d, -v0) } else { (d, v0) };
    let stop = v0 * v0.abs() / (2.0 * a_max);
    if v0 >= 0.0 && stop <= d {
        let v_peak = ((2.0 * a_max * d + v0 * v0) / 2.0).sqrt();
        if v_peak <= v_max {
            (2.0 * v_peak - v0) / a_max
        } else {
            let cruise = d - (2.0 * v_max * v_max - v0 * v0) / (2.0 * a_max);
            (2.0 * v_max - v0) / a_max + cruise / v_max
        }
    } else {
        v0.abs() / a_max + rest_to_rest_time((d - stop).abs(), v_max, a_max)
    }
}

/// Minimum time (s) to move a distance `d ≥ 0` from rest to rest with `|v| ≤ v_max`, `|a| ≤ a_max`.
pub fn rest_to_rest_time(d: f64, v_max: f64, a_max: f64) -> f64 {
    if d >= v_max * v_max / a_max {
        d / v_max + v_max / a_max
    } else {
        2.0 * (d / a_max).sqrt()
    }
}

/// The least horizon (samples) not ruled out by [`rigid_body_time`]; at least 1.
pub fn lower_bound_samples(problem: &Problem) -> usize {
    let t = problem.planner.sample_period;
    let l = &problem.limits;
    let v_max = match problem.model_kind() {
        ModelKind::Acceleration => l.velocity,
        ModelKind::Jerk => l.velocity + l.jerk.unwrap_or(0.0) * t * t / 8.0,
    };
    let d = problem.target.position - problem.start.position;
    let t_rb = rigid_body_time(d, problem.start.velocity, v_max, l.acceleration);
    // Rounding must never raise the bound: shave a relative 1e-9 before the ceiling.
    let samples = (t_rb / t * (1.0 - 1e-9)).ceil();
    (samples as usize).max(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trapezoid_and_triangle() {
        // 10 m at 2 m/s and 1 m/s²: 2 s up, 3 s cruise, 2 s down.
        assert!((rigid_body_time(10.0, 0.0, 2.0, 1.0) - 7.0).abs() < 1e-12);
        // 1 m: triangle with peak 1 m/s, 2 s.
        assert!((rigid_body_time(1.0, 0.0, 2.0, 1.0) - 2.0).abs() < 1e-12);
        assert!((rigid_body_time(-1.0, 0.0, 2.0, 1.0) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn moving_start() {
        // Already at 1 m/s toward a target 10 m away: 1 s up to 2 m/s (1.5 m), 2 s down (2 m),
        // cruise 6.5 m in 3.25 s.
        assert!((rigid_body_time(10.0, 1.0, 2.0, 1.0) - 6.25).abs() < 1e-12);
        // Moving away at 1 m/s: stop in 1 s 0.5 m further, then 10.5 m rest to rest.
        assert!((rigid_body_time(10.0, -1.0, 2.0, 1.0) - (1.0 + 10.5 / 2.0 + 2.0)).abs() < 1e-12);
        // Too fast to stop before a target 0.1 m ahead: stop after 0.5 m, come back 0.4 m.
        let t = rigid_body_time(0.1, 1.0, 2.0, 1.0);
        assert!((t - (1.0 + 2.0 * 0.4f64.sqrt())).abs() < 1e-12);
    }

    #[test]
    fn continuous_at_the_case_boundary() {
        // Stopping exactly at the target: both branches agree.
        let d = 0.5; // v0 = 1, a = 1: stop distance 0.5
        let inside = rigid_body_time(d, 1.0, 2.0, 1.0);
        let outside = rigid_body_time(d - 1e-12, 1.0, 2.0, 1.0);
        assert!((inside - 1.0).abs() < 1e-9 && (outside - 1.0).abs() < 1e-5);
    }
}
