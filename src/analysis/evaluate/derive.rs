//! The columns a recording leaves out, derived from the ones it has.
//!
//! With rows `k = 0 … n−1` at times `t_k` (strictly increasing, `n ≥ 2`):
//!
//! * **velocity from position**, and the swing rate from the swing angle: central differences
//!   `v_k = (x_(k+1) − x_(k−1)) / (t_(k+1) − t_(k−1))` inside, one-sided at the ends. The
//!   one-sided difference is the slope at the end row of the parabola through the three rows
//!   nearest that end; on a uniform grid `v_0 = (−3 x_0 + 4 x_1 − x_2) / (2 Δt)` and
//!   `v_(n−1) = (3 x_(n−1) − 4 x_(n−2) + x_(n−3)) / (2 Δt)`. It is exact for a constant
//!   acceleration, so a motion that starts from rest, or stops at its last row, under a
//!   constant acceleration over its first (last) two intervals shows `v = 0` there. (The
//!   two-row slope `(x_1 − x_0) / (t_1 − t_0)` would show the mean velocity of the first
//!   interval instead, and the swing simulated from it would miss that velocity step.) With
//!   only two rows it is that two-row slope. Inside, on a uniform grid with the acceleration
//!   held per sample, `v_k` is the mean velocity over `[t_(k−1), t_(k+1)]`; the acceleration
//!   derived from it is `(a_(k−1) + 2 a_k + a_(k+1)) / 4`, the held acceleration smoothed
//!   over a sample either side, and never beyond its extremes.
//! * **acceleration from velocity**: forward differences over each interval, `a_k = (v_(k+1) − v_k) / (t_(k+1) − t_k)` for `k < n−1`, and `a_(n−1) = 0`. This
//!   is the acceleration held on `[t_k, t_(k+1))`, as in craneplan's zero-order-hold plans,
//!   whose input's last entry is 0.
//! * **swing angle and rate** (when `theta` is not recorded): the linearized pendulum
//!   `θ'' + (g/l) θ = −a(t)/l` solved exactly ([`crate::crane::closed_form::advance`], no numerical
//!   integration), from the problem's start swing `θ_0 = start.swing_angle`,
//!   `ω_0 = start.swing_rate`, under the recorded acceleration: `a_k` held on
//!   `[t_k, t_(k+1))`, or `a_k + jerk_k τ` when both `a` and `jerk` were recorded (as in
//!   craneplan's jerk-model output). For a craneplan plan this reproduces its `theta` and
//!   `omega` columns to rounding.
//!
//!   With hoisting (`[[hoist]]`) there is no closed form: the swing of
//!   `l θ'' + 2 l' θ' + g θ = −a` on the problem's rope profile is integrated
//!   ([`crate::analysis::motion::Motion::swing_on_rope`], RK4 with 256 steps per period of
//!   the shortest rope, cut at every row and every breakpoint of the profile), the time
//!   counted from the first row.
//!
//! * **both angles on the double pendulum** ([`double_pendulum_swing`]): each normal mode
//!   ([`crate::crane::double_pendulum::Mode`]) is a single pendulum driven by the trolley, solved
//!   the same way from its share of the start's swing (both blocks split into the modes), and
//!   the hook's and the payload's angles are their sums.
//!
//! The jerk is never derived: without a `jerk` column the acceleration is held over each
//! row, so its jerk is 0 inside the rows and unbounded where it jumps between them
//! ([`super::recording`]).

use super::recording::Recording;
use crate::analysis::motion::{Motion, Segment};
use crate::crane::closed_form::{advance, CraneState};
use crate::crane::double_pendulum::{superpose, DoublePendulum};
use crate::problem::Problem;

/// Central differences of `y` over `t`, one-sided (three rows) at the ends (module docs).
/// Needs at least two rows.
pub fn central_difference(t: &[f64], y: &[f64]) -> Vec<f64> {
    let n = t.len();
    assert!(n >= 2 && y.len() == n, "two or more rows, one value each");
    let mut d: Vec<f64> = (0..n)
        .map(|k| {
            let (before, after) = (k.saturating_sub(1), (k + 1).min(n - 1));
            (y[after] - y[before]) / (t[after] - t[before])
        })
        .collect();
    if n >= 3 {
        d[0] = end_slope([t[0], t[1], t[2]], [y[0], y[1], y[2]]);
        d[n - 1] = end_slope(
            [t[n - 1], t[n - 2], t[n - 3]],
            [y[n - 1], y[n - 2], y[n - 3]],
        );
    }
    d
}

/// Slope at `t[0]` of the parabola through the three points, `t[0]` at one end (either
/// direction): `y'(t_0) = −(2h_1 + h_2)/(h_1 (h_1 + h_2)) y_0 + (h_1 + h_2)/(h_1 h_2) y_1
/// − h_1/(h_2 (h_1 + h_2)) y_2` with `h_1 = t_1 − t_0`, `h_2 = t_2 − t_1`.
fn end_slope(t: [f64; 3], y: [f64; 3]) -> f64 {
    let (h1, h2) = (t[1] - t[0], t[2] - t[1]);
    -(2.0 * h1 + h2) / (h1 * (h1 + h2)) * y[0] + (h1 + h2) / (h1 * h2) * y[1]
        - h1 / (h2 * (h1 + h2)) * y[2]
}

/// Forward differences of `y` over `t`, the value held on each interval; the last entry is 0.
pub fn forward_difference(t: &[f64], y: &[f64]) -> Vec<f64> {
    assert!(y.len() == t.len(), "one value per row");
    let mut d: Vec<f64> = t
        .windows(2)
        .zip(y.windows(2))
        .map(|(t, y)| (y[1] - y[0]) / (t[1] - t[0]))
        .collect();
    d.push(0.0);
    d
}

/// The swing angle and rate at every row of `recording` under its trolley acceleration, from
/// `problem`'s start swing, on its crane (module docs).
pub fn simulate_swing(recording: &Recording, problem: &Problem) -> (Vec<f64>, Vec<f64>) {
    if problem.hoists() {
        return hoisting_swing(recording, problem);
    }
    let (l, g) = (problem.crane.rope_length, problem.crane.gravity);
    let r = recording;
    let n = r.len();
    let mut theta = Vec::with_capacity(n);
    let mut omega = Vec::with_capacity(n);
    let (mut th, mut om) = (problem.start.swing_angle, problem.start.swing_rate);
    for k in 0..n {
        theta.push(th);
        omega.push(om);
        if k + 1 < n {
            let state = CraneState {
                x: r.x[k],
                v: r.v[k],
                theta: th,
                omega: om,
                a: r.a[k],
            };
            let jerk = r.jerk_at(k);
            let next = advance(state, jerk, r.t[k + 1] - r.t[k], l, g);
            (th, om) = (next.theta, next.omega);
        }
    }
    (theta, omega)
}

/// [`simulate_swing`] on the hoisting rope: the recorded acceleration as a [`Motion`] (held,
/// or linear with the recorded jerk, on each row), its swing integrated on the problem's rope
/// profile ([`Motion::swing_at`]) with the time counted from the first row (module docs).
fn hoisting_swing(r: &Recording, problem: &Problem) -> (Vec<f64>, Vec<f64>) {
    let n = r.len();
    let segments = (0..n.saturating_sub(1))
        .map(|k| Segment {
            duration: r.t[k + 1] - r.t[k],
            acceleration: r.a[k],
            jerk: r.jerk_at(k),
        })
        .collect();
    let motion = Motion {
        start: CraneState {
            x: r.x[0],
            v: r.v[0],
            theta: problem.start.swing_angle,
            omega: problem.start.swing_rate,
            a: 0.0,
        },
        // A single pendulum's (each mode of a double pendulum is one).
        payload: (0.0, 0.0),
        segments,
    };
    let times: Vec<f64> = r.t.iter().map(|t| t - r.t[0]).collect();
    motion
        .swing_at(&problem.rope_profile(), problem.crane.gravity, &times)
        .into_iter()
        .unzip()
}

/// The hook's and the payload's angles and rates `[θ1, ω1, θ2, ω2]` at every row of
/// `recording` under its trolley motion, on `double` from the problem's start swing (both
/// blocks; module docs).
pub fn double_pendulum_swing(
    recording: &Recording,
    problem: &Problem,
    double: &DoublePendulum,
) -> [Vec<f64>; 4] {
    let modes = double.modes();
    let s = &problem.start;
    let start =
        double.modal_coordinates(&[s.swing_angle, s.swing_rate, s.swing_angle2, s.swing_rate2]);
    let runs = std::array::from_fn::<_, 2, _>(|i| {
        let mut single = problem.clone();
        single.crane = modes[i].single_pendulum();
        (single.start.swing_angle, single.start.swing_rate) = start[i];
        (single.start.swing_angle2, single.start.swing_rate2) = (0.0, 0.0);
        simulate_swing(recording, &single)
    });
    let sum = |block: usize, rate: bool| -> Vec<f64> {
        let pick = |i: usize, k: usize| if rate { runs[i].1[k] } else { runs[i].0[k] };
        (0..recording.len())
            .map(|k| superpose(&modes, block, [pick(0, k), pick(1, k)]))
            .collect()
    };
    [sum(0, false), sum(0, true), sum(1, false), sum(1, true)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn differences_of_a_quadratic() {
        // x = t² on a non-uniform grid: the secant over [t_(k-1), t_(k+1)] is
        // t_(k-1) + t_(k+1); the ends are exact, 2 t.
        let t = [0.0, 0.1, 0.3, 0.4];
        let x: Vec<f64> = t.iter().map(|t| t * t).collect();
        let v = central_difference(&t, &x);
        let expected = [0.0, 0.3, 0.5, 0.8];
        for (p, q) in v.iter().zip(expected) {
            assert!((p - q).abs() < 1e-12, "{v:?}");
        }
        let a = forward_difference(&t, &v);
        assert!((a[0] - 3.0).abs() < 1e-12 && (a[1] - 1.0).abs() < 1e-12);
        assert_eq!(a[3], 0.0);
        // Two rows: the secant.
        assert_eq!(central_difference(&[0.0, 0.5], &[1.0, 2.0]), vec![2.0, 2.0]);
    }
}
