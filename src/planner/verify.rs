//! Independent verification of a plan: re-simulate from the inputs alone, check every limit.
//!
//! The re-simulation uses the closed-form interval solution ([`crate::crane::closed_form`]), not the
//! matrix exponential the LP was built from, and starts from the problem's own start state.
//! It checks, at every sample `k = 0 … N`:
//!
//! * C1 `|θ_k| ≤ θ_max`, C2 `|v_k| ≤ v_max`, C3 `|a_k| ≤ a_max`, C4 `|j_k| ≤ j_max`, each
//!   within a relative tolerance [`LIMIT_TOLERANCE`];
//! * no overshoot, when asked, `s (x_k − x_f) ≤ TERMINAL_TOLERANCE`;
//! * arrival: `|x_N − x_f|`, `|v_N|`, `|θ_N|`, `|ω_N|`, `|a_N|` each at most
//!   [`TERMINAL_TOLERANCE`] (in m, m/s, rad, rad/s, m/s²);
//! * with `planner.between_samples`, C1 and C2 for all `t`: the exact maxima of `|θ(t)|` and
//!   `|v(t)|` over each interval (the acceleration is held or linear, so C3 and C4 at the
//!   samples already hold everywhere).
//!
//! The LP solver works to a relative accuracy of about 1e-8; the tolerances leave room for
//! that and for rounding over a long horizon, and no more.

use crate::crane::closed_form::{self, advance, CraneState};
use crate::crane::model::ModelKind;
use crate::crane::nonlinear;
use crate::crane::trajectory::Trajectory;
use crate::problem::Problem;
use serde::Serialize;

/// Relative tolerance on C1-C4: a limit `L` is met when `|value| ≤ L (1 + LIMIT_TOLERANCE)`.
pub const LIMIT_TOLERANCE: f64 = 1e-6;
/// Absolute tolerance on the terminal state (m, m/s, rad, rad/s, m/s²) and on overshoot (m).
pub const TERMINAL_TOLERANCE: f64 = 1e-6;

/// The extremes of a verified plan.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Verification {
    /// `max |θ_k|` (rad).
    pub max_swing: f64,
    /// `max |v_k|` (m/s).
    pub max_velocity: f64,
    /// `max |a_k|` (m/s²).
    pub max_acceleration: f64,
    /// `max |j_k|` (m/s³), jerk model only.
    pub max_jerk: Option<f64>,
    /// `max |θ(t)|` over continuous time (rad): exact, from the closed form of each interval.
    pub max_swing_continuous: f64,
    /// `max |v(t)|` over continuous time (m/s); differs from the sampled maximum only in the
    /// jerk model, where `v` is quadratic between samples.
    pub max_velocity_continuous: f64,
    /// Largest terminal deviation from rest at the target, over all components.
    pub terminal_error: f64,
}

/// A plan that passed verification: its inputs, the re-simulated trajectory and its extremes.
#[derive(Debug, Clone, PartialEq)]
pub struct VerifiedPlan {
    /// The model's input at samples `0 … N−1`.
    pub inputs: Vec<f64>,
    /// The re-simulated trajectory, `N + 1` samples.
    pub trajectory: Trajectory,
    /// Its extremes.
    pub verification: Verification,
}

/// A broken check: what, where and by how much.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct VerificationFailure(pub String);

/// Re-simulates `inputs` (the model's input held over each sample) from the problem's start.
pub fn simulate(problem: &Problem, inputs: &[f64]) -> Trajectory {
    let (l, g) = (problem.crane.rope_length, problem.crane.gravity);
    let dt = problem.planner.sample_period;
    run(problem, inputs, |state, jerk| {
        advance(state, jerk, dt, l, g)
    })
}

/// The samples of `inputs` from the problem's start, with `step(state, jerk)` advancing one
/// sample period (the held input sets the acceleration, or the jerk of the jerk model).
fn run(
    problem: &Problem,
    inputs: &[f64],
    mut step: impl FnMut(CraneState, f64) -> CraneState,
) -> Trajectory {
    let dt = problem.planner.sample_period;
    let kind = problem.model_kind();
    let s = &problem.start;
    let mut state = CraneState {
        x: s.position,
        v: s.velocity,
        theta: s.swing_angle,
        omega: s.swing_rate,
        a: s.acceleration,
    };
    let rows = inputs.len() + 1;
    let mut tr = Trajectory::with_capacity(rows, kind == ModelKind::Jerk);
    for k in 0..rows {
        let u = inputs.get(k).copied().unwrap_or(0.0);
        let jerk = match kind {
            ModelKind::Acceleration => {
                state.a = u;
                0.0
            }
            ModelKind::Jerk => u,
        };
        tr.push(k as f64 * dt, &state, jerk);
        if k < inputs.len() {
            state = step(state, jerk);
        }
    }
    tr
}

/// Re-simulates `inputs` and checks every limit and the arrival; see the module docs.
pub fn verify(problem: &Problem, inputs: Vec<f64>) -> Result<VerifiedPlan, VerificationFailure> {
    let tr = simulate(problem, &inputs);
    let lim = &problem.limits;
    check_limit("swing angle (C1)", &tr.t, &tr.theta, lim.swing_angle, "rad")?;
    check_limit("velocity (C2)", &tr.t, &tr.v, lim.velocity, "m/s")?;
    check_limit("acceleration (C3)", &tr.t, &tr.a, lim.acceleration, "m/s^2")?;
    if let (Some(j), Some(j_max)) = (&tr.jerk, lim.jerk) {
        check_limit("jerk (C4)", &tr.t, j, j_max, "m/s^3")?;
    }
    if problem.planner.no_overshoot {
        check_overshoot(problem, &tr)?;
    }
    let terminal_error = check_arrival(problem, &tr)?;
    let (max_swing_continuous, max_velocity_continuous) = continuous_maxima(problem, &tr);
    if problem.planner.between_samples {
        let allowed = |limit: f64| limit * (1.0 + LIMIT_TOLERANCE);
        if max_swing_continuous > allowed(lim.swing_angle) {
            return Err(VerificationFailure(format!(
                "between samples the swing reaches {max_swing_continuous} rad, over {} rad",
                lim.swing_angle
            )));
        }
        if max_velocity_continuous > allowed(lim.velocity) {
            return Err(VerificationFailure(format!(
                "between samples the velocity reaches {max_velocity_continuous} m/s, over {} m/s",
                lim.velocity
            )));
        }
    }
    let verification = Verification {
        max_swing: Trajectory::max_abs(&tr.theta),
        max_velocity: Trajectory::max_abs(&tr.v),
        max_acceleration: Trajectory::max_abs(&tr.a),
        max_jerk: tr.jerk.as_deref().map(Trajectory::max_abs),
        max_swing_continuous,
        max_velocity_continuous,
        terminal_error,
    };
    Ok(VerifiedPlan {
        inputs,
        trajectory: tr,
        verification,
    })
}

/// Re-simulates `inputs` on the nonlinear crane (eq. 1) with RK4 at twice the planner's
/// substeps ([`nonlinear::SUBSTEPS`]) and checks every limit at the samples and at every
/// substep (the continuous maxima are taken over that fine grid), and the arrival at rest.
pub fn verify_nonlinear(
    problem: &Problem,
    inputs: Vec<f64>,
) -> Result<VerifiedPlan, VerificationFailure> {
    let (l, g) = (problem.crane.rope_length, problem.crane.gravity);
    let dt = problem.planner.sample_period;
    let substeps = 2 * nonlinear::SUBSTEPS;
    let (mut swing, mut speed) = (0.0f64, 0.0f64);
    let tr = run(problem, &inputs, |mut state, jerk| {
        for _ in 0..substeps {
            state = nonlinear::flow(state, jerk, dt / substeps as f64, 1, l, g);
            swing = swing.max(state.theta.abs());
            speed = speed.max(state.v.abs());
        }
        state
    });
    let lim = &problem.limits;
    check_limit("swing angle (C1)", &tr.t, &tr.theta, lim.swing_angle, "rad")?;
    check_limit("velocity (C2)", &tr.t, &tr.v, lim.velocity, "m/s")?;
    check_limit("acceleration (C3)", &tr.t, &tr.a, lim.acceleration, "m/s^2")?;
    if let (Some(j), Some(j_max)) = (&tr.jerk, lim.jerk) {
        check_limit("jerk (C4)", &tr.t, j, j_max, "m/s^3")?;
    }
    let swing = swing.max(Trajectory::max_abs(&tr.theta));
    let speed = speed.max(Trajectory::max_abs(&tr.v));
    if swing > lim.swing_angle * (1.0 + LIMIT_TOLERANCE) {
        return Err(VerificationFailure(format!(
            "on the nonlinear model the swing reaches {swing} rad between samples, over {} rad",
            lim.swing_angle
        )));
    }
    if problem.planner.no_overshoot {
        check_overshoot(problem, &tr)?;
    }
    let terminal_error = check_arrival(problem, &tr)?;
    let verification = Verification {
        max_swing: Trajectory::max_abs(&tr.theta),
        max_velocity: Trajectory::max_abs(&tr.v),
        max_acceleration: Trajectory::max_abs(&tr.a),
        max_jerk: tr.jerk.as_deref().map(Trajectory::max_abs),
        max_swing_continuous: swing,
        max_velocity_continuous: speed,
        terminal_error,
    };
    Ok(VerifiedPlan {
        inputs,
        trajectory: tr,
        verification,
    })
}

/// Exact `max |θ(t)|` and `max |v(t)|` over every interval `[t_k, t_{k+1})`: the swing from
/// [`closed_form::max_abs_swing`], the velocity `v_k + a_k τ + j_k τ²/2` at its ends or vertex.
fn continuous_maxima(problem: &Problem, tr: &Trajectory) -> (f64, f64) {
    let (l, g) = (problem.crane.rope_length, problem.crane.gravity);
    let mut swing = Trajectory::max_abs(&tr.theta);
    let mut speed = Trajectory::max_abs(&tr.v);
    for k in 0..tr.samples() {
        let dt = tr.t[k + 1] - tr.t[k];
        let jerk = tr.jerk.as_ref().map_or(0.0, |j| j[k]);
        let state = CraneState {
            x: tr.x[k],
            v: tr.v[k],
            theta: tr.theta[k],
            omega: tr.omega[k],
            a: tr.a[k],
        };
        swing = swing.max(closed_form::max_abs_swing(state, jerk, dt, l, g));
        if jerk != 0.0 {
            let vertex = -tr.a[k] / jerk;
            if vertex > 0.0 && vertex < dt {
                let v = tr.v[k] + tr.a[k] * vertex + jerk * vertex * vertex / 2.0;
                speed = speed.max(v.abs());
            }
        }
    }
    (swing, speed)
}

fn check_limit(
    name: &str,
    t: &[f64],
    values: &[f64],
    limit: f64,
    unit: &str,
) -> Result<(), VerificationFailure> {
    let allowed = limit * (1.0 + LIMIT_TOLERANCE);
    match values.iter().position(|v| v.abs() > allowed) {
        None => Ok(()),
        Some(k) => Err(VerificationFailure(format!(
            "re-simulation breaks the {name} limit at t = {:.4} s: |{}| > {limit} {unit}",
            t[k], values[k]
        ))),
    }
}

fn check_overshoot(problem: &Problem, tr: &Trajectory) -> Result<(), VerificationFailure> {
    let (s, xf) = (problem.direction(), problem.target.position);
    match tr.x.iter().position(|x| s * (x - xf) > TERMINAL_TOLERANCE) {
        None => Ok(()),
        Some(k) => Err(VerificationFailure(format!(
            "re-simulation overshoots the target {xf} m at t = {:.4} s: x = {} m",
            tr.t[k], tr.x[k]
        ))),
    }
}

fn check_arrival(problem: &Problem, tr: &Trajectory) -> Result<f64, VerificationFailure> {
    let last = tr.t.len() - 1;
    let errors = [
        ("x - x_f", tr.x[last] - problem.target.position, "m"),
        ("v", tr.v[last], "m/s"),
        ("theta", tr.theta[last], "rad"),
        ("omega", tr.omega[last], "rad/s"),
        ("a", tr.a[last], "m/s^2"),
    ];
    for (name, err, unit) in errors {
        if err.abs() > TERMINAL_TOLERANCE {
            return Err(VerificationFailure(format!(
                "re-simulation does not arrive at rest: at t = {:.4} s {name} = {err:e} {unit}, \
                 tolerance {TERMINAL_TOLERANCE:e}",
                tr.t[last]
            )));
        }
    }
    Ok(errors.iter().fold(0.0, |m, e| m.max(e.1.abs())))
}
