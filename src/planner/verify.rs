//! Independent verification of a plan: re-simulate from the inputs alone, check every limit.
//!
//! The re-simulation uses the closed-form interval solution ([`crate::crane::closed_form`]),
//! not the matrix exponential the LP was built from, and starts from the problem's own start
//! state. It checks, at every sample `k = 0 … N`:
//!
//! * C1 `|θ_k| ≤ θ_max`, C2 `|v_k| ≤ v_max`, C3 `|a_k| ≤ a_max`, C4 `|j_k| ≤ j_max`, each
//!   within a relative tolerance [`LIMIT_TOLERANCE`];
//! * no overshoot, when asked: `s (x_k − x_f)` at most the position's arrival tolerance;
//! * arrival at rest at the target: each component `c` of the final state (`x − x_f`, `v`,
//!   `θ`, `ω`, `a`) within [`ARRIVAL_TOLERANCE`] of its scale `S_c`, the largest `|c_k − c_f|`
//!   along the plan (how far that component travels), or within [`ROUNDING_FLOOR`] of the
//!   problem's own size (`|x_0| + |x_f|` for the position, the limit for the others) where
//!   that is larger: floating-point rounding alone lies there. The tolerance follows the
//!   move: a 10 m move from the origin may end 10 µm off, a 1e-7 m move 1e-13 m off. A plan that gets the size of its move
//!   wrong therefore never passes, however small the move: a 1e-9 m move cannot be made in
//!   2 samples (it needs 4), and re-simulating such inputs leaves a swing as large as the
//!   swing of the move itself;
//! * with `planner.between_samples`, C1 and C2 for all `t`: the exact maxima of `|θ(t)|` and
//!   `|v(t)|` over each interval (the acceleration is held or linear, so C3 and C4 at the
//!   samples already hold everywhere).
//!
//! A plan for the nonlinear crane (eq. 1) is checked by [`verify_nonlinear`] with an
//! integrator of this module's own (Kutta's 3/8 rule, which shares no code with the
//! planner's classical RK4 of [`crate::crane::rk4`]).

use crate::crane::closed_form::{self, advance, CraneState};
use crate::crane::model::ModelKind;
use crate::crane::trajectory::Trajectory;
use crate::numbers::{approx, grid_time, sci};
use crate::problem::{Limit, Problem};
use serde::Serialize;

/// Relative tolerance on C1-C4: a limit `L` is met when `|value| ≤ L (1 + LIMIT_TOLERANCE)`.
pub const LIMIT_TOLERANCE: f64 = 1e-6;
/// Relative tolerance on the arrival: each component of the final state within this fraction
/// of its scale (module docs).
pub const ARRIVAL_TOLERANCE: f64 = 1e-6;
/// The least arrival tolerance, relative to the problem's own size (module docs).
pub const ROUNDING_FLOOR: f64 = 1e-12;
/// Fewest steps per sample interval of the nonlinear re-simulation.
pub const NONLINEAR_STEPS: usize = 40;
/// Largest `w h` of a nonlinear re-simulation step (`w = √(g/l)`).
pub const NONLINEAR_STEP_RATE: f64 = 0.01;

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
    /// Largest terminal deviation from rest at the target, over all components (each in its
    /// SI unit).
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
#[non_exhaustive]
pub enum VerificationFailure {
    /// A limit is broken at a sample, or between samples.
    #[error(
        "re-simulation{} breaks the {} limit {} t = {} s: |{}| > {} {}",
        if *.nonlinear { " on the nonlinear model" } else { "" },
        .limit.label(),
        if *.between_samples { "between samples near" } else { "at" },
        approx(*.time),
        approx(*.value),
        approx(*.bound),
        .limit.unit()
    )]
    Limit {
        /// Which.
        limit: Limit,
        /// When (s).
        time: f64,
        /// The value there.
        value: f64,
        /// The limit.
        bound: f64,
        /// Found between samples.
        between_samples: bool,
        /// On the nonlinear model.
        nonlinear: bool,
    },
    /// The trolley passes the target.
    #[error(
        "re-simulation overshoots the target {} m at t = {} s: x = {} m",
        approx(*.target),
        approx(*.time),
        approx(*.position)
    )]
    Overshoot {
        /// When (s).
        time: f64,
        /// Where (m).
        position: f64,
        /// The target (m).
        target: f64,
    },
    /// The final state is not at rest at the target.
    #[error(
        "re-simulation does not arrive at rest: at t = {} s {quantity} = {} {unit}, over the \
         tolerance {} {unit} ({ARRIVAL_TOLERANCE:e} of its travel {} {unit})",
        approx(*.time),
        sci(*.error, 3),
        sci(*.tolerance, 3),
        sci(*.scale, 3)
    )]
    NotAtRest {
        /// `x - x_f`, `v`, `theta`, `omega` or `a`.
        quantity: &'static str,
        /// The unit.
        unit: &'static str,
        /// When (s): the plan's end.
        time: f64,
        /// The error.
        error: f64,
        /// The tolerance (module docs).
        tolerance: f64,
        /// The component's travel along the plan.
        scale: f64,
    },
    /// The re-simulation leaves the numbers (a diverging nonlinear run).
    #[error("re-simulation is not finite at t = {} s", approx(*.time))]
    NotFinite {
        /// When (s).
        time: f64,
    },
}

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
        tr.push(grid_time(k, dt), &state, jerk);
        if k < inputs.len() {
            state = step(state, jerk);
        }
    }
    tr
}

/// Re-simulates `inputs` and checks every limit and the arrival; see the module docs.
pub fn verify(problem: &Problem, inputs: Vec<f64>) -> Result<VerifiedPlan, VerificationFailure> {
    let tr = simulate(problem, &inputs);
    check_samples(problem, &tr, false)?;
    let terminal_error = check_arrival(problem, &tr)?;
    let (max_swing_continuous, max_velocity_continuous) = continuous_maxima(problem, &tr);
    if problem.planner.between_samples {
        let lim = &problem.limits;
        for (limit, value, bound) in [
            (Limit::Swing, max_swing_continuous.0, lim.swing_angle),
            (Limit::Velocity, max_velocity_continuous.0, lim.velocity),
        ] {
            if value > bound * (1.0 + LIMIT_TOLERANCE) {
                let time = if limit == Limit::Swing {
                    max_swing_continuous.1
                } else {
                    max_velocity_continuous.1
                };
                return Err(VerificationFailure::Limit {
                    limit,
                    time,
                    value,
                    bound,
                    between_samples: true,
                    nonlinear: false,
                });
            }
        }
    }
    let verification = Verification {
        max_swing: Trajectory::max_abs(&tr.theta),
        max_velocity: Trajectory::max_abs(&tr.v),
        max_acceleration: Trajectory::max_abs(&tr.a),
        max_jerk: tr.jerk.as_deref().map(Trajectory::max_abs),
        max_swing_continuous: max_swing_continuous.0,
        max_velocity_continuous: max_velocity_continuous.0,
        terminal_error,
    };
    Ok(VerifiedPlan {
        inputs,
        trajectory: tr,
        verification,
    })
}

/// Re-simulates `inputs` on the nonlinear crane (eq. 1) with this module's own integrator,
/// [`NONLINEAR_STEPS`] steps per sample or more (`w h ≤` [`NONLINEAR_STEP_RATE`]), and
/// checks every limit at the samples and the swing
/// and velocity at every step (the continuous maxima are taken over that fine grid), and the
/// arrival at rest.
pub fn verify_nonlinear(
    problem: &Problem,
    inputs: Vec<f64>,
) -> Result<VerifiedPlan, VerificationFailure> {
    let (l, g) = (problem.crane.rope_length, problem.crane.gravity);
    let dt = problem.planner.sample_period;
    let rate = problem.swing_frequency() * dt / NONLINEAR_STEP_RATE;
    let steps = NONLINEAR_STEPS.max(rate.ceil() as usize);
    let h = dt / steps as f64;
    let (mut swing, mut speed) = ((0.0f64, 0.0), (0.0f64, 0.0));
    let mut k = 0;
    let tr = run(problem, &inputs, |mut state, jerk| {
        for i in 0..steps {
            state = three_eighths_step(state, jerk, h, l, g);
            let t = grid_time(k, dt) + (i + 1) as f64 * h;
            if state.theta.abs() > swing.0 {
                swing = (state.theta.abs(), t);
            }
            if state.v.abs() > speed.0 {
                speed = (state.v.abs(), t);
            }
        }
        k += 1;
        state
    });
    if let Some(k) = (0..tr.t.len()).find(|&k| !(tr.theta[k].is_finite() && tr.x[k].is_finite())) {
        return Err(VerificationFailure::NotFinite { time: tr.t[k] });
    }
    check_samples(problem, &tr, true)?;
    let lim = &problem.limits;
    if swing.0 > lim.swing_angle * (1.0 + LIMIT_TOLERANCE) {
        return Err(VerificationFailure::Limit {
            limit: Limit::Swing,
            time: swing.1,
            value: swing.0,
            bound: lim.swing_angle,
            between_samples: true,
            nonlinear: true,
        });
    }
    let terminal_error = check_arrival(problem, &tr)?;
    let verification = Verification {
        max_swing: Trajectory::max_abs(&tr.theta),
        max_velocity: Trajectory::max_abs(&tr.v),
        max_acceleration: Trajectory::max_abs(&tr.a),
        max_jerk: tr.jerk.as_deref().map(Trajectory::max_abs),
        max_swing_continuous: swing.0.max(Trajectory::max_abs(&tr.theta)),
        max_velocity_continuous: speed.0.max(Trajectory::max_abs(&tr.v)),
        terminal_error,
    };
    Ok(VerifiedPlan {
        inputs,
        trajectory: tr,
        verification,
    })
}

/// One step of Kutta's 3/8 rule for eq. (1), `[x, v, θ, ω, a]' = [v, a, ω,
/// −(g sin θ + cos θ a)/l, j]`:
///
/// ```text
/// k1 = f(y), k2 = f(y + h k1/3), k3 = f(y − h k1/3 + h k2), k4 = f(y + h (k1 − k2 + k3)),
/// y(τ + h) ≈ y + h (k1 + 3 k2 + 3 k3 + k4)/8
/// ```
fn three_eighths_step(s: CraneState, jerk: f64, h: f64, l: f64, g: f64) -> CraneState {
    let f = |y: [f64; 5]| {
        let [_, v, theta, omega, a] = y;
        [v, a, omega, -(g * theta.sin() + theta.cos() * a) / l, jerk]
    };
    let add = |y: [f64; 5], terms: &[(f64, [f64; 5])]| {
        std::array::from_fn::<f64, 5, _>(|i| {
            y[i] + terms.iter().map(|(c, k)| c * k[i]).sum::<f64>()
        })
    };
    let y = [s.x, s.v, s.theta, s.omega, s.a];
    let k1 = f(y);
    let k2 = f(add(y, &[(h / 3.0, k1)]));
    let k3 = f(add(y, &[(-h / 3.0, k1), (h, k2)]));
    let k4 = f(add(y, &[(h, k1), (-h, k2), (h, k3)]));
    let [x, v, theta, omega, a] = add(
        y,
        &[
            (h / 8.0, k1),
            (3.0 * h / 8.0, k2),
            (3.0 * h / 8.0, k3),
            (h / 8.0, k4),
        ],
    );
    CraneState {
        x,
        v,
        theta,
        omega,
        a,
    }
}

/// C1-C4 and no overshoot at every sample.
fn check_samples(
    problem: &Problem,
    tr: &Trajectory,
    nonlinear: bool,
) -> Result<(), VerificationFailure> {
    let lim = &problem.limits;
    let mut checks = vec![
        (Limit::Swing, &tr.theta, lim.swing_angle),
        (Limit::Velocity, &tr.v, lim.velocity),
        (Limit::Acceleration, &tr.a, lim.acceleration),
    ];
    if let (Some(j), Some(j_max)) = (&tr.jerk, lim.jerk) {
        checks.push((Limit::Jerk, j, j_max));
    }
    for (limit, values, bound) in checks {
        let allowed = bound * (1.0 + LIMIT_TOLERANCE);
        if let Some(k) = values.iter().position(|v| v.abs() > allowed) {
            return Err(VerificationFailure::Limit {
                limit,
                time: tr.t[k],
                value: values[k],
                bound,
                between_samples: false,
                nonlinear,
            });
        }
    }
    if problem.planner.no_overshoot {
        let (s, xf) = (problem.direction(), problem.target.position);
        let allowed = arrival_tolerances(problem, tr)[0].0;
        if let Some(k) = tr.x.iter().position(|x| s * (x - xf) > allowed) {
            return Err(VerificationFailure::Overshoot {
                time: tr.t[k],
                position: tr.x[k],
                target: xf,
            });
        }
    }
    Ok(())
}

/// Exact `max |θ(t)|` and `max |v(t)|` over every interval `[t_k, t_{k+1})`, each with a time
/// it is reached: the swing from [`closed_form::max_abs_swing`], the velocity
/// `v_k + a_k τ + j_k τ²/2` at its ends or vertex.
fn continuous_maxima(problem: &Problem, tr: &Trajectory) -> ((f64, f64), (f64, f64)) {
    let (l, g) = (problem.crane.rope_length, problem.crane.gravity);
    let at_sample = |values: &[f64]| {
        let k = (0..values.len())
            .max_by(|&a, &b| values[a].abs().total_cmp(&values[b].abs()))
            .unwrap_or(0);
        (
            values.get(k).map_or(0.0, |v| v.abs()),
            tr.t.get(k).copied().unwrap_or(0.0),
        )
    };
    let mut swing = at_sample(&tr.theta);
    let mut speed = at_sample(&tr.v);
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
        let peak = closed_form::max_abs_swing(state, jerk, dt, l, g);
        if peak > swing.0 {
            swing = (peak, tr.t[k]);
        }
        if jerk != 0.0 {
            let vertex = -tr.a[k] / jerk;
            if vertex > 0.0 && vertex < dt {
                let v = tr.v[k] + tr.a[k] * vertex + jerk * vertex * vertex / 2.0;
                if v.abs() > speed.0 {
                    speed = (v.abs(), tr.t[k] + vertex);
                }
            }
        }
    }
    (swing, speed)
}

/// The tolerance of each arrival error, `[x, v, θ, ω, a]`, and its scale (module docs).
fn arrival_tolerances(problem: &Problem, tr: &Trajectory) -> [(f64, f64); 5] {
    let xf = problem.target.position;
    let lim = &problem.limits;
    let travel = tr.x.iter().fold(0.0f64, |m, x| m.max((x - xf).abs()));
    let floors = [
        problem.start.position.abs() + xf.abs(),
        lim.velocity,
        lim.swing_angle,
        lim.swing_angle * problem.swing_frequency(),
        lim.acceleration,
    ];
    let excursions = [
        travel,
        Trajectory::max_abs(&tr.v),
        Trajectory::max_abs(&tr.theta),
        Trajectory::max_abs(&tr.omega),
        Trajectory::max_abs(&tr.a),
    ];
    std::array::from_fn(|i| {
        let tolerance = (ARRIVAL_TOLERANCE * excursions[i]).max(ROUNDING_FLOOR * floors[i]);
        (tolerance, excursions[i])
    })
}

/// Checks the arrival; returns the largest error.
fn check_arrival(problem: &Problem, tr: &Trajectory) -> Result<f64, VerificationFailure> {
    let last = tr.t.len() - 1;
    let tolerances = arrival_tolerances(problem, tr);
    let errors = [
        ("x - x_f", tr.x[last] - problem.target.position, "m"),
        ("v", tr.v[last], "m/s"),
        ("theta", tr.theta[last], "rad"),
        ("omega", tr.omega[last], "rad/s"),
        ("a", tr.a[last], "m/s^2"),
    ];
    let mut worst = 0.0f64;
    for ((quantity, error, unit), (tolerance, scale)) in errors.into_iter().zip(tolerances) {
        let arrived = error.abs() <= tolerance;
        if !arrived {
            return Err(VerificationFailure::NotAtRest {
                quantity,
                unit,
                time: tr.t[last],
                error,
                tolerance,
                scale,
            });
        }
        worst = worst.max(error.abs());
    }
    Ok(worst)
}
