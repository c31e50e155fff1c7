//! The rigid-body time-optimal rest-to-rest move, ignoring the swing.
//!
//! * Acceleration limit only (with `|v| ≤ v_max`): the trapezoidal velocity profile,
//!   `a = ±a_max` for `v_p/a_max` each and a cruise at `v_p = min(v_max, √(a_max d))`.
//! * With a jerk limit: the S-curve. Reaching a peak velocity `v_p` takes
//!   `t_acc = v_p/a_p + a_p/j_max` with `a_p = min(a_max, √(v_p j_max))` (jerk phases of
//!   `a_p/j_max` around a constant-acceleration phase), covering `v_p t_acc / 2`; the move
//!   cruises at `v_p = v_max` if `v_max t_acc(v_max) ≤ d`, otherwise `v_p` solves
//!   `v_p t_acc(v_p) = d` (increasing in `v_p`, found by bisection).
//! * A velocity target `v_f` (from a start with no swing and no acceleration): the ramp of
//!   the velocity change `Δv = v_f − v_0` alone, `a = ±a_max` for `|Δv|/a_max`; with a jerk
//!   limit its S-curve half, `t_acc(|Δv|)` as above.

use super::Unavailable;
use crate::analysis::motion::{Motion, Segment};
use crate::crane::closed_form::CraneState;
use crate::problem::{Problem, Start};

/// The rigid-body profile for `problem`, from its start at rest (for a velocity target,
/// from a start with no swing and no acceleration).
pub fn rigid_body_motion(problem: &Problem) -> Result<Motion, Unavailable> {
    let s = &problem.start;
    let l = &problem.limits;
    let (sign, segments) = match problem.target.position {
        Some(x_f) => {
            if !s.is_at_rest() {
                return Err(Unavailable::NeedsStartAtRest);
            }
            let d = x_f - s.position;
            let segments = match l.jerk {
                None => trapezoid(d.abs(), l.velocity, l.acceleration),
                Some(j) => s_curve(d.abs(), l.velocity, l.acceleration, j),
            };
            (d.signum(), segments)
        }
        None => {
            let still = Start {
                position: s.position,
                velocity: 0.0,
                ..*s
            };
            if !still.is_at_rest() {
                return Err(Unavailable::NeedsSteadyStart);
            }
            let dv = problem.target.end_velocity() - s.velocity;
            (dv.signum(), ramp(dv.abs(), l.acceleration, l.jerk))
        }
    };
    let segments = segments
        .into_iter()
        .filter(|seg| seg.duration > 0.0)
        .map(|seg| Segment {
            duration: seg.duration,
            acceleration: sign * seg.acceleration,
            jerk: sign * seg.jerk,
        })
        .collect();
    let start = CraneState {
        x: s.position,
        v: s.velocity,
        ..CraneState::default()
    };
    Ok(Motion {
        start,
        payload: (0.0, 0.0),
        segments,
    })
}

fn segment(duration: f64, acceleration: f64, jerk: f64) -> Segment {
    Segment {
        duration,
        acceleration,
        jerk,
    }
}

/// The velocity change `dv ≥ 0` at `a_max` (and `j_max`): the first half of a trapezoid or an
/// S-curve.
fn ramp(dv: f64, a_max: f64, j_max: Option<f64>) -> Vec<Segment> {
    match j_max {
        None => vec![segment(dv / a_max, a_max, 0.0)],
        Some(j) => {
            let a_p = a_max.min((dv * j).sqrt());
            let (t_jerk, t_const) = (a_p / j, dv / a_p - a_p / j);
            vec![
                segment(t_jerk, 0.0, j),
                segment(t_const.max(0.0), a_p, 0.0),
                segment(t_jerk, a_p, -j),
            ]
        }
    }
}

/// Bang-cruise-bang over distance `d ≥ 0`.
fn trapezoid(d: f64, v_max: f64, a_max: f64) -> Vec<Segment> {
    let v_peak = v_max.min((a_max * d).sqrt());
    let ramp = v_peak / a_max;
    let cruise = (d - v_peak * ramp) / v_peak;
    vec![
        segment(ramp, a_max, 0.0),
        segment(cruise.max(0.0), 0.0, 0.0),
        segment(ramp, -a_max, 0.0),
    ]
}

/// Jerk-limited S-curve over distance `d ≥ 0`.
fn s_curve(d: f64, v_max: f64, a_max: f64, j_max: f64) -> Vec<Segment> {
    let peak_acc = |v: f64| a_max.min((v * j_max).sqrt());
    let t_acc = |v: f64| v / peak_acc(v) + peak_acc(v) / j_max;
    let v_peak = if v_max * t_acc(v_max) <= d {
        v_max
    } else {
        let (mut lo, mut hi) = (0.0, v_max);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if mid * t_acc(mid) <= d {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    };
    let a_p = peak_acc(v_peak);
    let (t_jerk, t_const) = (a_p / j_max, v_peak / a_p - a_p / j_max);
    let cruise = (d - v_peak * t_acc(v_peak)) / v_peak;
    vec![
        segment(t_jerk, 0.0, j_max),
        segment(t_const.max(0.0), a_p, 0.0),
        segment(t_jerk, a_p, -j_max),
        segment(cruise.max(0.0), 0.0, 0.0),
        segment(t_jerk, 0.0, -j_max),
        segment(t_const.max(0.0), -a_p, 0.0),
        segment(t_jerk, -a_p, j_max),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::metrics::measure;
    use crate::planner::search::bounds::rest_to_rest_time;
    use crate::problem::Crane;

    fn crane() -> Crane {
        Crane::new(1.2, 9.8)
    }

    fn end(segments: &[Segment]) -> CraneState {
        let motion = Motion {
            start: CraneState::default(),
            payload: (0.0, 0.0),
            segments: segments
                .iter()
                .copied()
                .filter(|s| s.duration > 0.0)
                .collect(),
        };
        motion.state_at(motion.duration(), &crane())
    }

    #[test]
    fn trapezoids_take_the_rigid_body_time_and_arrive_at_rest() {
        for d in [0.3, 1.0, 4.0, 10.0] {
            let segs = trapezoid(d, 2.0, 1.0);
            let t: f64 = segs.iter().map(|s| s.duration).sum();
            assert!((t - rest_to_rest_time(d, 2.0, 1.0)).abs() < 1e-12);
            let e = end(&segs);
            assert!((e.x - d).abs() < 1e-12 && e.v.abs() < 1e-12, "{d}: {e:?}");
        }
    }

    #[test]
    fn s_curves_arrive_at_rest_within_every_limit() {
        // Long (reaches v_max and a_max), medium (v_max not reached), short (a_max not reached).
        for d in [10.0, 2.0, 0.05] {
            let segs = s_curve(d, 2.0, 1.0, 2.0);
            let e = end(&segs);
            assert!(
                (e.x - d).abs() < 1e-9 && e.v.abs() < 1e-12 && e.a.abs() < 1e-12,
                "{d}: {e:?}"
            );
            let motion = Motion {
                start: CraneState::default(),
                payload: (0.0, 0.0),
                segments: segs.into_iter().filter(|s| s.duration > 0.0).collect(),
            };
            let m = measure(&motion, &crane());
            assert!(m.max_velocity <= 2.0 + 1e-12 && m.max_acceleration <= 1.0 + 1e-12);
            assert_eq!(m.max_jerk, Some(2.0));
        }
        // 10 m: 0.5 s jerk phases, 1.5 s at 1 m/s², 2.5 s ramp, 10/2 − 2.5 = 2.5 s cruise.
        let t: f64 = s_curve(10.0, 2.0, 1.0, 2.0)
            .iter()
            .map(|s| s.duration)
            .sum();
        assert!((t - 7.5).abs() < 1e-12);
    }
}
