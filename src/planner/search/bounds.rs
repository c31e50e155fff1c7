//! A valid lower bound on the horizon: the rigid-body time-optimal move.
//!
//! Every plan moves the trolley from `(x0, v0)` to `(x_f, 0)` with `|a(t)| ≤ a_max` and
//! `|v(t)| ≤ v_max` for all `t`: the acceleration is held (acceleration model) or linear
//! (jerk model) between samples, and the velocity is linear between samples in the
//! acceleration model. In the jerk model the velocity is quadratic between samples and may
//! exceed the sampled bound by at most `j_max T²/8`, so the bound uses that larger velocity.
//! The swing is ignored, so the double integrator's minimum time `t_rb` bounds the arrival
//! time from below: `N* ≥ ⌈t_rb / T⌉`. In the jerk model `|j| ≤ j_max` too: from rest the
//! bound is the S-curve's time ([`jerk_limited_time`]); from a moving start it is at least
//! `|a0| / j_max`, the time the acceleration needs to come back to 0. A velocity target
//! (`v_f` instead of `x_f`) needs at least the time of the velocity change alone
//! ([`velocity_change_time`]).
//!
//! With hoisting the move may not arrive before the last hoist move has ended
//! ([`hoist_samples`]): a bound by the problem's rule, not by physics.
//!
//! A second bound comes from the payload: the swing limit bounds the payload's own
//! acceleration ([`payload_time`]). On the paper's cases the rigid-body bound is the larger;
//! on a long move with a tight swing limit the payload's can exceed the cap by itself, which
//! proves "no plan" without an LP.
//!
//! `t_rb` is the bang-(cruise)-bang closed form: with `d = x_f − x0 ≥ 0` (mirror otherwise)
//! and stopping distance `s = v0|v0|/(2 a_max)`:
//! * if `v0 ≥ 0` and `s ≤ d`: peak `v_p = √((2 a_max d + v0²)/2)`; if `v_p ≤ v_max`,
//!   `t = (2 v_p − v0)/a_max`, else `t = (2 v_max − v0)/a_max + (d − (2 v_max² − v0²)/(2 a_max))/v_max`;
//! * otherwise stop first and move back: `t = |v0|/a_max + t_rr(|d − s|)`, with the
//!   rest-to-rest time `t_rr(D) = D/v_max + v_max/a_max` when `D ≥ v_max²/a_max`, else `2√(D/a_max)`.

use crate::crane::double_pendulum::DoublePendulum;
use crate::crane::model::ModelKind;
use crate::problem::Problem;
use serde::Serialize;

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

/// Minimum time (s) to move a distance `d ≥ 0` from rest to rest with `|v| ≤ v_max`,
/// `|a| ≤ a_max` and `|j| ≤ j_max`: the symmetric S-curve. Speeding up from rest to `v_p`
/// takes `τ(v_p) = v_p/a_max + a_max/j_max` when `v_p ≥ a_max²/j_max` (the acceleration limit
/// is reached), else `2 √(v_p/j_max)`, and covers `v_p τ/2` (the profile is antisymmetric
/// about its middle); slowing down is the mirror image. So if `d ≥ v_max τ(v_max)` the move
/// cruises, `t = 2 τ(v_max) + (d − v_max τ(v_max))/v_max`; else `t = 2 τ(v_p)` with
/// `v_p τ(v_p) = d`: `v_p = (a/2)(√((a/j)² + 4d/a) − a/j)` when that is at least `a²/j`, else
/// `v_p = (d √j / 2)^(2/3)`.
pub fn jerk_limited_time(d: f64, v_max: f64, a_max: f64, j_max: f64) -> f64 {
    let ramp = |v: f64| {
        if v >= a_max * a_max / j_max {
            v / a_max + a_max / j_max
        } else {
            2.0 * (v / j_max).sqrt()
        }
    };
    let cruise = ramp(v_max);
    if d >= v_max * cruise {
        return 2.0 * cruise + (d - v_max * cruise) / v_max;
    }
    let (a, j) = (a_max, j_max);
    let with_a = 0.5 * a * (((a / j) * (a / j) + 4.0 * d / a).sqrt() - a / j);
    let peak = if with_a >= a * a / j {
        with_a
    } else {
        (d * j.sqrt() / 2.0).powf(2.0 / 3.0)
    };
    2.0 * ramp(peak)
}

/// Minimum time (s) to change the velocity by `dv` with `|a| ≤ a_max` and, when given,
/// `|j| ≤ j_max`, starting at acceleration `a0` and ending at 0 (a velocity target):
/// `|dv| / a_max` without a jerk limit. With one, from `a0 = 0` the ramp `|dv|/a_max +
/// a_max/j_max` when `|dv| ≥ a_max²/j_max` (the acceleration limit is reached), else
/// `2 √(|dv|/j_max)`; from `a0 ≠ 0` at least `max(|dv|/a_max, |a0|/j_max)`.
pub fn velocity_change_time(dv: f64, a_max: f64, j_max: Option<f64>, a0: f64) -> f64 {
    let dv = dv.abs();
    match j_max {
        None => dv / a_max,
        Some(j) if a0 == 0.0 && dv >= a_max * a_max / j => dv / a_max + a_max / j,
        Some(j) if a0 == 0.0 => 2.0 * (dv / j).sqrt(),
        Some(j) => (dv / a_max).max(a0.abs() / j),
    }
}

/// Which argument gives a [`LowerBound`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum BoundKind {
    /// The trolley alone, without the swing: [`rigid_body_time`].
    RigidBody,
    /// The payload alone, whose acceleration the swing limit bounds: [`payload_time`].
    Payload,
    /// The last hoist move, which the move may not end before: [`hoist_samples`].
    Hoist,
}

/// A horizon below which no plan exists, and why.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct LowerBound {
    /// No plan has fewer samples (at least 1).
    pub samples: usize,
    /// The argument (JSON `bound`: `rigid_body` or `payload`).
    #[serde(rename = "bound")]
    pub kind: BoundKind,
}

/// The largest `|θ(t)|` any plan can reach between samples when `|θ_k| ≤ θ_max` at the samples
/// and `|a| ≤ a_max` (rad): with `F = κ Θ + β` bounding `|θ''|`, a peak `Θ` lies within
/// `T/2` of a sample, so `Θ ≤ θ_max + F T²/8`, i.e.
/// `Θ = (θ_max + β T²/8) / (1 − κ T²/8)`. On the single pendulum `κ = w²`, `β = a_max/l`
/// (`wT ≤ π/2` keeps the denominator above 0.69). On the double pendulum `Θ` bounds both
/// angles and `θ'' = −K θ − (a/l1) e1`, so `κ` is the largest row sum of `|K|` and
/// `β = a_max/l1`; where `κ T²/8 ≥ 1` the argument gives no bound (infinite).
pub fn swing_between_samples(problem: &Problem) -> f64 {
    let t = problem.planner.sample_period;
    let lim = &problem.limits;
    let (curvature, drive) = match DoublePendulum::of(&problem.crane) {
        Some(double) => {
            let p = double.pendulum();
            let row_sum = |row: usize| p.a[(row, 0)].abs() + p.a[(row, 2)].abs();
            (row_sum(1).max(row_sum(3)), p.b[1].abs() * lim.acceleration)
        }
        None => {
            let (l, w) = (problem.crane.rope_length, problem.swing_frequency());
            (w * w, lim.acceleration / l)
        }
    };
    let theta = if problem.planner.between_samples {
        lim.swing_angle
    } else if curvature * t * t / 8.0 < 1.0 {
        (lim.swing_angle + drive * t * t / 8.0) / (1.0 - curvature * t * t / 8.0)
    } else {
        f64::INFINITY
    };
    let s = &problem.start;
    theta.max(s.swing_angle.abs()).max(s.swing_angle2.abs())
}

/// Minimum time (s) for the payload: on the linear model the payload's position
/// `p = x + l θ` obeys `p'' = x'' + l θ'' = −g θ`, so `|p''| ≤ g Θ` with Θ from
/// [`swing_between_samples`] (on the double pendulum `p = x + l1 θ1 + l2 θ2` and
/// `p'' = −g θ2`, the second equation). It starts at `p0 = x0 + l θ0` with
/// `p0' = v0 + l ω0` (on the double pendulum `x0 + l1 θ1 + l2 θ2` and `v0 + l1 ω1 + l2 ω2`)
/// and ends at rest at `x_f`, so the double integrator's time with that acceleration limit
/// alone bounds the arrival time from below. For a velocity target it ends moving at `v_f`,
/// which takes at least `|v_f − p0'| / (g Θ)`.
pub fn payload_time(problem: &Problem) -> f64 {
    let (l, g) = (problem.crane.rope_length, problem.crane.gravity);
    let s = &problem.start;
    let l2 = problem.crane.rigging_length.unwrap_or(0.0);
    let p0 = s.position + l * s.swing_angle + l2 * s.swing_angle2;
    let v0 = s.velocity + l * s.swing_rate + l2 * s.swing_rate2;
    let a_max = g * swing_between_samples(problem);
    match problem.target.position {
        Some(x_f) => rigid_body_time(x_f - p0, v0, f64::INFINITY, a_max),
        None => velocity_change_time(problem.target.end_velocity() - v0, a_max, None, 0.0),
    }
}

/// The least horizon (samples) not ruled out by [`rigid_body_time`] or [`payload_time`],
/// whichever rules out more; at least 1.
pub fn lower_bound(problem: &Problem) -> LowerBound {
    let t = problem.planner.sample_period;
    let l = &problem.limits;
    let v_max = match problem.model_kind() {
        ModelKind::Acceleration => l.velocity,
        ModelKind::Jerk => l.velocity + l.jerk.unwrap_or(0.0) * t * t / 8.0,
    };
    let samples = |seconds: f64| {
        // Rounding must never raise the bound: shave a relative 1e-9 before the ceiling.
        let n = (seconds / t * (1.0 - 1e-9)).ceil();
        if n.is_finite() && n >= 1.0 {
            n.min(usize::MAX as f64) as usize
        } else {
            1
        }
    };
    let s = &problem.start;
    let seconds = match (problem.target.position, l.jerk) {
        // A velocity target: the velocity change alone.
        (None, _) => {
            let dv = problem.target.end_velocity() - s.velocity;
            velocity_change_time(dv, l.acceleration, l.jerk, s.acceleration)
        }
        // From rest the jerk limit binds too: the S-curve.
        (Some(x_f), Some(j_max)) if s.velocity == 0.0 && s.acceleration == 0.0 => {
            jerk_limited_time((x_f - s.position).abs(), v_max, l.acceleration, j_max)
        }
        // Otherwise the acceleration must at least come back to 0 at |j| ≤ j_max.
        (Some(x_f), Some(j_max)) => {
            rigid_body_time(x_f - s.position, s.velocity, v_max, l.acceleration)
                .max(s.acceleration.abs() / j_max)
        }
        (Some(x_f), None) => rigid_body_time(x_f - s.position, s.velocity, v_max, l.acceleration),
    };
    let rigid = LowerBound {
        samples: samples(seconds),
        kind: BoundKind::RigidBody,
    };
    // The payload's bound assumes a rope of fixed length (its acceleration is −g θ only
    // then); with hoisting the last hoist move bounds the arrival instead.
    let other = match problem.hoists() {
        false => LowerBound {
            samples: samples(payload_time(problem)),
            kind: BoundKind::Payload,
        },
        true => LowerBound {
            samples: hoist_samples(problem),
            kind: BoundKind::Hoist,
        },
    };
    if other.samples > rigid.samples {
        other
    } else {
        rigid
    }
}

/// The first sample at or after the end of the last hoist move, `⌈t_end / T⌉` (0 without
/// hoisting): a move arrives no earlier, by the problem's own rule, so the horizons below it
/// need no LP.
pub fn hoist_samples(problem: &Problem) -> usize {
    let end = problem.rope_profile().end_time();
    let n = (end / problem.planner.sample_period * (1.0 - 1e-12)).ceil();
    n.min(usize::MAX as f64) as usize
}

/// [`lower_bound`]'s samples.
pub fn lower_bound_samples(problem: &Problem) -> usize {
    lower_bound(problem).samples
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
    fn the_payload_bound_is_the_double_integrator_at_g_theta() {
        // 1 km with a 1e-5 rad swing limit: the payload accelerates at most g Θ, with Θ a
        // little above 1e-5 rad between samples, so it needs about 2 sqrt(1000 / 1.07e-4)
        // ≈ 6100 s, ten times the 600 s cap.
        let mut p = crate::problem::paper_simulation();
        p.target.position = Some(1000.0);
        p.limits.swing_angle = 1e-5;
        p.planner.sample_period = 0.003;
        let t = payload_time(&p);
        assert!((t - 2.0 * (1000.0 / (9.8 * swing_between_samples(&p))).sqrt()).abs() < 1e-9);
        assert!((6000.0..6389.0).contains(&t), "{t}");
        assert_eq!(lower_bound(&p).kind, BoundKind::Payload);
        // On the paper's case the rigid body binds: 7 s against 2 sqrt(10 / 0.98) = 6.4 s.
        let p = crate::problem::paper_simulation();
        assert_eq!(lower_bound(&p).kind, BoundKind::RigidBody);
        assert_eq!(lower_bound(&p).samples, 350);
    }

    #[test]
    fn the_s_curve_in_its_cases_and_at_its_limits() {
        // The paper's jerk case cruises with the acceleration limit reached: each ramp takes
        // τ = v/a + a/j = 2.5 s and covers 2.5 m, the cruise (10 − 5)/2 = 2.5 s: 7.5 s.
        let t = jerk_limited_time(10.0, 2.0, 1.0, 2.0);
        assert!((t - 7.5).abs() < 1e-12 && t < 8.2, "{t}");
        // Jerk only (no cruise, no acceleration limit): t = 4 (d / (2 j))^(1/3).
        let t = jerk_limited_time(0.006, 1.0, 5.0, 0.53);
        assert!(
            (t - 4.0 * (0.006f64 / (2.0 * 0.53)).cbrt()).abs() < 1e-12,
            "{t}"
        );
        // A huge jerk limit is the double integrator's time, a tiny one the jerk's alone.
        let huge = jerk_limited_time(10.0, 2.0, 1.0, 1e12);
        assert!(
            (huge - rest_to_rest_time(10.0, 2.0, 1.0)).abs() < 1e-5,
            "{huge}"
        );
        for (d, v, a, j) in [
            (10.0, 2.0, 1.0, 0.1),
            (0.5, 2.0, 1.0, 2.0),
            (1e-7, 2.0, 1.0, 2.0),
        ] {
            assert!(jerk_limited_time(d, v, a, j) >= rest_to_rest_time(d, v, a));
        }
        // Continuous where the acceleration limit starts to be reached.
        let (a, j) = (1.0, 2.0);
        let d = 2.0 * (a * a / j) * (a / j); // v_p = a²/j exactly: d = v_p · 2 a / j
        let below = jerk_limited_time(d * (1.0 - 1e-9), 10.0, a, j);
        let above = jerk_limited_time(d * (1.0 + 1e-9), 10.0, a, j);
        assert!((below - above).abs() < 1e-6, "{below} vs {above}");
    }

    #[test]
    fn the_double_pendulums_bound_covers_the_payloads_curvature() {
        // A light hook under a heavy payload on short rigging: the payload's row of K,
        // 2 (m1+m2) g / (m1 l2), is far above the fast mode's w², which the single pendulum's
        // formula would have used.
        let mut p = crate::problem::paper_simulation();
        p.crane = crate::problem::Crane::double(5.0, 0.5, 0.5, 10.0, 9.81);
        let k22 = (0.5 + 10.0) * 9.81 / (0.5 * 0.5);
        let w = p.swing_frequency();
        assert!(2.0 * k22 > 1.5 * w * w, "{} vs {}", 2.0 * k22, w * w);
        p.planner.sample_period = 0.02;
        let t = p.planner.sample_period;
        let theta = swing_between_samples(&p);
        let expected =
            (0.1 + p.limits.acceleration / 5.0 * t * t / 8.0) / (1.0 - 2.0 * k22 * t * t / 8.0);
        assert!((theta - expected).abs() < 1e-12, "{theta} vs {expected}");
        // Too coarse for the argument (beyond what validation allows this crane): no bound.
        p.planner.sample_period = (8.0 / (2.0 * k22)).sqrt() * 1.01;
        assert_eq!(swing_between_samples(&p), f64::INFINITY);
    }

    #[test]
    fn the_swing_between_samples_bounds_a_free_oscillation() {
        // A plan may hold θ_max at two samples with a peak between: the bound covers the
        // largest such peak of a free swing with a = a_max.
        let p = crate::problem::paper_simulation();
        let bound = swing_between_samples(&p);
        assert!(bound > p.limits.swing_angle && bound < 1.01 * p.limits.swing_angle);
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
