//! A two-axis plan on the nonlinear spherical pendulum, open loop: the trolley's suspension
//! point `S(t) = (X(t), Y(t), 0)` moves exactly as planned (each axis's acceleration held over
//! a sample, or linear in the jerk model), and the payload swings in three dimensions on a
//! rope of fixed length `l`, not as two planar pendulums.
//!
//! With `r = P − S` the payload's position from the suspension point (`z` up, `|r| = l`), the
//! rope's tension per unit payload mass `μ r` and the trolley's acceleration `a_S`:
//!
//! ```text
//! r'' = −g e_z − a_S − μ r,     μ = (|r'|² − g r_z − r · a_S) / l²
//! ```
//!
//! (`μ` keeps `|r|² = l²`: its second derivative `2 (r · r'' + |r'|²)` vanishes). The state
//! `(r, r')` is integrated with classical RK4 at [`STEPS_PER_SAMPLE`] steps per sample or
//! more (`w h ≤` [`STEP_RATE`], `w = √(g/l)`), each step followed by its projection back onto
//! the constraint (`r ← l r/|r|`, `r'` less its part along `r`). The angle components are
//! those the linearized axes plan, in the x-z and y-z planes, `θ_x = atan2(r_x, −r_z)` and
//! `θ_y = atan2(r_y, −r_z)`; the total angle from the vertical is `acos(−r_z / l)`, which the
//! small-angle model approximates by `√(θ_x² + θ_y²)`.
//!
//! The run lasts the plan and [`super::SETTLE_PERIODS`] pendulum periods after it, the
//! trolley at rest at its target; the residual swing is the angle the payload's energy about
//! the hanging position reaches, `acos(1 − E/(g l))`, `E = ½ |r'|² + g (r_z + l)`, at the end.
//! The run keeps the swing limit when the largest total angle (with
//! [`SwingLimit::Total`]), or each component's (per axis), is within it
//! `(1 + LIMIT_TOLERANCE)` ([`crate::planner::verify::LIMIT_TOLERANCE`]).

use crate::crane::trajectory::Trajectory;
use crate::error::Error;
use crate::planner::verify::LIMIT_TOLERANCE;
use crate::problem::{SwingLimit, TwoAxisProblem};
use serde::Serialize;

/// Least RK4 steps per sample period.
pub const STEPS_PER_SAMPLE: usize = 64;
/// Largest `w h` of a step.
pub const STEP_RATE: f64 = 0.02;

/// What the run measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct SphericalRun {
    /// `N* T` of the plan (s).
    pub planned_arrival_time: f64,
    /// The end of the run (s).
    pub window: f64,
    /// The largest total angle from the vertical (rad).
    pub max_total_swing: f64,
    /// The largest `|θ_x|` and `|θ_y|` (rad).
    pub max_swing: [f64; 2],
    /// The angle the swing's energy reaches at the end of the run (rad).
    pub residual_swing: f64,
    /// The largest `| |r| − l |` before each projection, relative to `l`: how far RK4 left
    /// the constraint in one step.
    pub constraint_drift: f64,
    /// The run kept the swing limit (module docs).
    pub limits_kept: bool,
    /// The integration step (s).
    pub step: f64,
}

/// `(r, r')` per unit payload mass.
type State = [f64; 6];

/// `(r', r'')` of the spherical pendulum under the suspension point's acceleration `a`.
fn derivative(y: State, a: [f64; 2], l: f64, g: f64) -> State {
    let (r, v) = ([y[0], y[1], y[2]], [y[3], y[4], y[5]]);
    let v2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    let ra = r[0] * a[0] + r[1] * a[1];
    let mu = (v2 - g * r[2] - ra) / (l * l);
    [
        v[0],
        v[1],
        v[2],
        -a[0] - mu * r[0],
        -a[1] - mu * r[1],
        -g - mu * r[2],
    ]
}

fn rk4(y: State, a0: [f64; 2], a1: [f64; 2], h: f64, l: f64, g: f64) -> State {
    let mid = [(a0[0] + a1[0]) / 2.0, (a0[1] + a1[1]) / 2.0];
    let add = |y: State, k: State, c: f64| -> State { std::array::from_fn(|i| y[i] + c * k[i]) };
    let k1 = derivative(y, a0, l, g);
    let k2 = derivative(add(y, k1, h / 2.0), mid, l, g);
    let k3 = derivative(add(y, k2, h / 2.0), mid, l, g);
    let k4 = derivative(add(y, k3, h), a1, l, g);
    std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// `r` and `r'` of the angle components `θ` and their rates `ω` (the start): `r = l u/|u|`
/// with `u = (tan θ_x, tan θ_y, −1)`, and its derivative.
fn start_state(theta: [f64; 2], omega: [f64; 2], l: f64) -> State {
    let u = [theta[0].tan(), theta[1].tan(), -1.0];
    let du = [
        omega[0] / theta[0].cos().powi(2),
        omega[1] / theta[1].cos().powi(2),
        0.0,
    ];
    let norm = (u[0] * u[0] + u[1] * u[1] + 1.0).sqrt();
    let dot = u[0] * du[0] + u[1] * du[1];
    std::array::from_fn(|i| match i {
        0..=2 => l * u[i] / norm,
        _ => l * (du[i - 3] / norm - u[i - 3] * dot / norm.powi(3)),
    })
}

/// Whether the spherical pendulum models `problem`'s crane: a fixed rope and a single
/// pendulum; otherwise the key it does not model, as an invalid option of `source` (the
/// problem's file, or what the caller names it).
pub fn check_model(problem: &TwoAxisProblem, source: &str) -> Result<(), Error> {
    let x = &problem.axes[0];
    let unmodelled = [
        (x.hoists(), "[[hoist]]", "a fixed rope only"),
        (
            x.crane.is_double(),
            "crane.rigging_length",
            "a single pendulum only",
        ),
    ];
    match unmodelled.iter().find(|u| u.0) {
        Some((_, what, rule)) => Err(Error::invalid_option(
            what,
            source,
            format!("simulate on two axes: {rule} (the spherical pendulum, open loop)"),
        )),
        None => Ok(()),
    }
}

/// Runs the plan of `problem`'s two axes (`trajectories`, the re-simulated plans of equal
/// length) on the spherical pendulum (module docs). For a fixed rope and a single pendulum
/// ([`check_model`]).
pub fn run_spherical(problem: &TwoAxisProblem, trajectories: [&Trajectory; 2]) -> SphericalRun {
    let x = &problem.axes[0];
    let (l, g, t) = (
        x.crane.rope_length,
        x.crane.gravity,
        x.planner.sample_period,
    );
    let w = (g / l).sqrt();
    let steps = STEPS_PER_SAMPLE.max((w * t / STEP_RATE).ceil() as usize);
    let h = t / steps as f64;
    let samples = trajectories[0].t.len().saturating_sub(1);
    let settle = super::SETTLE_PERIODS * std::f64::consts::TAU / w;
    let rest = (settle / t).ceil() as usize;
    // The trolley's acceleration at `τ` into interval `k` (at rest after the plan).
    let acceleration = |k: usize, tau: f64| -> [f64; 2] {
        trajectories.map(|tr| {
            if k >= samples {
                return 0.0;
            }
            let jerk = tr.jerk.as_ref().map_or(0.0, |j| j[k]);
            tr.a[k] + jerk * tau
        })
    };
    let s = problem
        .axes
        .each_ref()
        .map(|a| (a.start.swing_angle, a.start.swing_rate));
    let mut y = start_state([s[0].0, s[1].0], [s[0].1, s[1].1], l);
    let (mut total, mut components, mut drift) = (0.0f64, [0.0f64; 2], 0.0f64);
    let mut measure = |y: &State| {
        total = total.max((-y[2] / l).clamp(-1.0, 1.0).acos());
        components[0] = components[0].max(y[0].atan2(-y[2]).abs());
        components[1] = components[1].max(y[1].atan2(-y[2]).abs());
    };
    measure(&y);
    for k in 0..samples + rest {
        for i in 0..steps {
            let tau = i as f64 * h;
            y = rk4(y, acceleration(k, tau), acceleration(k, tau + h), h, l, g);
            let norm = (y[0] * y[0] + y[1] * y[1] + y[2] * y[2]).sqrt();
            drift = drift.max((norm - l).abs() / l);
            let radial = (y[0] * y[3] + y[1] * y[4] + y[2] * y[5]) / (norm * norm);
            for c in 0..3 {
                y[c + 3] -= radial * y[c];
                y[c] *= l / norm;
            }
            measure(&y);
        }
    }
    let speed2 = y[3] * y[3] + y[4] * y[4] + y[5] * y[5];
    let energy = 0.5 * speed2 + g * (y[2] + l);
    let residual_swing = (1.0 - energy / (g * l)).clamp(-1.0, 1.0).acos();
    let limit = x.limits.swing_angle * (1.0 + LIMIT_TOLERANCE);
    let limits_kept = match problem.swing_limit {
        SwingLimit::Total => total <= limit,
        _ => components.iter().all(|&c| c <= limit),
    };
    SphericalRun {
        planned_arrival_time: crate::numbers::grid_time(samples, t),
        window: crate::numbers::grid_time(samples + rest, t),
        max_total_swing: total,
        max_swing: components,
        residual_swing,
        constraint_drift: drift,
        limits_kept,
        step: h,
    }
}
