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
//!   along the plan (how far that component travels; on the double pendulum both angles
//!   share the larger of their two scales, and both rates, since every swing mode moves
//!   both), or within [`ROUNDING_FLOOR`] of the
//!   problem's own size (`|x_0| + |x_f|` for the position, the limit for the others, scaled
//!   down by a move shorter than full speed covers in one sample: by the position's travel
//!   over `v_max T`) where that is larger: floating-point rounding alone lies there. The tolerance follows the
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
//! planner's classical RK4 of [`crate::crane::rk4`]), on the hoisting rope `l(t)` with its
//! `2 l' θ'` term when there is one.
//!
//! A plan with hoisting (`[[hoist]]`) is re-simulated with the same integrator on
//! `l θ'' + 2 l' θ' + g θ = −a` with the problem's rope length `l(t)` (the planner's maps come
//! from Gauss–Legendre collocation of the transition matrix, [`crate::crane::hoisting`]),
//! with the continuous maxima over the steps as below (and, with `planner.between_samples`,
//! C1 and C2 checked at every step).
//!
//! A plan for the double pendulum (`crane.rigging_length`) is re-simulated with the same
//! integrator on the linearized equations as the problem states them, in their mass-matrix
//! form (not the planner's state matrix, nor its matrix exponential):
//!
//! ```text
//! (m1+m2) l1 θ1'' + m2 l2 θ2'' = −(m1+m2) (a + g θ1)
//!         l1 θ1'' +    l2 θ2'' = −(a + g θ2)
//! ```
//!
//! solved by Cramer's rule (determinant `m1 l1 l2`), with [`NONLINEAR_STEPS`] steps per sample
//! or more (`w h ≤` [`NONLINEAR_STEP_RATE`] for the fastest mode `w`). Both angles are held
//! to the swing limit (at every step too with `planner.between_samples`), both end at rest,
//! and the continuous maxima are taken over the steps.

use crate::crane::closed_form::{self, advance, CraneState};
use crate::crane::model::ModelKind;
use crate::crane::trajectory::Trajectory;
use crate::numbers::{approx, grid_time, sci};
use crate::problem::{Limit, Limits, Problem};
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
    /// The payload leaves the straight line of a two-axis move
    /// ([`crate::problem::PathShape::Straight`]).
    #[error(
        "re-simulation leaves the straight path at t = {} s: the payload is {} m from the \
         line, over the tolerance {} m",
        approx(*.time),
        sci(*.distance, 3),
        sci(*.tolerance, 3)
    )]
    OffPath {
        /// When (s).
        time: f64,
        /// How far from the line (m).
        distance: f64,
        /// The tolerance (m).
        tolerance: f64,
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
    let profile = problem.hoists().then(|| problem.rope_profile());
    if profile.is_some() {
        tr = tr.with_rope_columns();
    }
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
        if let Some(profile) = &profile {
            let (length, rate, _) = profile.at(grid_time(k, dt));
            tr.push_rope(length, rate);
        }
        if k < inputs.len() {
            state = step(state, jerk);
        }
    }
    tr
}

/// Re-simulates `inputs` and checks every limit and the arrival; see the module docs.
pub fn verify(problem: &Problem, inputs: Vec<f64>) -> Result<VerifiedPlan, VerificationFailure> {
    if problem.crane.is_double() {
        return verify_double(problem, inputs);
    }
    if problem.hoists() {
        return verify_hoisting(problem, inputs);
    }
    let tr = simulate(problem, &inputs);
    check_samples(problem, &tr, false)?;
    let terminal_error = check_arrival(problem, &tr)?;
    let (max_swing_continuous, max_velocity_continuous) = continuous_maxima(problem, &tr);
    if problem.planner.between_samples {
        check_between_steps(problem, max_swing_continuous, max_velocity_continuous)?;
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
    let g = problem.crane.gravity;
    let dt = problem.planner.sample_period;
    let rate = problem.swing_frequency() * dt / NONLINEAR_STEP_RATE;
    let steps = NONLINEAR_STEPS.max(rate.ceil() as usize);
    let h = dt / steps as f64;
    let (mut swing, mut speed) = ((0.0f64, 0.0), (0.0f64, 0.0));
    let mut k = 0;
    let profile = problem.rope_profile();
    let rope = |t: f64| {
        let (length, rate, _) = profile.at(t);
        (length, rate)
    };
    let tr = run(problem, &inputs, |mut state, jerk| {
        for i in 0..steps {
            let tau = grid_time(k, dt) + i as f64 * h;
            state = three_eighths_step(state, jerk, (tau, h), rope, g);
            let t = tau + h;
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
    Ok(VerifiedPlan {
        verification: stepped_extremes(&tr, swing.0, speed.0, terminal_error),
        inputs,
        trajectory: tr,
    })
}

/// The extremes of a re-simulation by integration steps: the sampled ones of `tr` (both
/// angles on the double pendulum), and over continuous time the larger of those and the
/// largest `|θ|` and `|v|` seen at the steps, `swing` and `speed`.
fn stepped_extremes(tr: &Trajectory, swing: f64, speed: f64, terminal_error: f64) -> Verification {
    let payload = tr.theta2.as_deref().map_or(0.0, Trajectory::max_abs);
    let max_swing = Trajectory::max_abs(&tr.theta).max(payload);
    let max_velocity = Trajectory::max_abs(&tr.v);
    Verification {
        max_swing,
        max_velocity,
        max_acceleration: Trajectory::max_abs(&tr.a),
        max_jerk: tr.jerk.as_deref().map(Trajectory::max_abs),
        max_swing_continuous: swing.max(max_swing),
        max_velocity_continuous: speed.max(max_velocity),
        terminal_error,
    }
}

/// One step of Kutta's 3/8 rule for `y' = f(t, y)` from `(τ, y)`:
///
/// ```text
/// k1 = f(τ, y), k2 = f(τ + h/3, y + h k1/3), k3 = f(τ + 2h/3, y − h k1/3 + h k2),
/// k4 = f(τ + h, y + h (k1 − k2 + k3)),   y(τ + h) ≈ y + h (k1 + 3 k2 + 3 k3 + k4)/8
/// ```
fn three_eighths<const M: usize>(
    tau: f64,
    y: [f64; M],
    h: f64,
    f: impl Fn(f64, [f64; M]) -> [f64; M],
) -> [f64; M] {
    let add = |y: [f64; M], terms: &[(f64, [f64; M])]| {
        std::array::from_fn::<f64, M, _>(|i| {
            y[i] + terms.iter().map(|(c, k)| c * k[i]).sum::<f64>()
        })
    };
    let k1 = f(tau, y);
    let k2 = f(tau + h / 3.0, add(y, &[(h / 3.0, k1)]));
    let k3 = f(tau + 2.0 * h / 3.0, add(y, &[(-h / 3.0, k1), (h, k2)]));
    let k4 = f(tau + h, add(y, &[(h, k1), (-h, k2), (h, k3)]));
    add(
        y,
        &[
            (h / 8.0, k1),
            (3.0 * h / 8.0, k2),
            (3.0 * h / 8.0, k3),
            (h / 8.0, k4),
        ],
    )
}

/// One 3/8-rule step from time `tau` of eq. (1) on the rope `rope(t) = (l, l')`,
/// `[x, v, θ, ω, a]' = [v, a, ω, −(g sin θ + cos θ a + 2 l' ω)/l, j]` (`l' = 0` without
/// hoisting).
fn three_eighths_step(
    s: CraneState,
    jerk: f64,
    (tau, h): (f64, f64),
    rope: impl Fn(f64) -> (f64, f64),
    g: f64,
) -> CraneState {
    let f = |t, y: [f64; 5]| {
        let [_, v, theta, omega, a] = y;
        let (l, rate) = rope(t);
        [
            v,
            a,
            omega,
            -(g * theta.sin() + theta.cos() * a + 2.0 * rate * omega) / l,
            jerk,
        ]
    };
    let [x, v, theta, omega, a] = three_eighths(tau, [s.x, s.v, s.theta, s.omega, s.a], h, f);
    CraneState {
        x,
        v,
        theta,
        omega,
        a,
    }
}

/// The linearized double pendulum `[x, v, θ1, ω1, θ2, ω2, a]' = [v, a, ω1, θ1'', ω2, θ2'', j]`
/// in its mass-matrix form (module docs), solved by Cramer's rule.
fn double_pendulum_rates([l1, l2, m1, m2, g]: [f64; 5], y: [f64; 7], jerk: f64) -> [f64; 7] {
    let [_, v, theta1, omega1, theta2, omega2, a] = y;
    let r1 = -(m1 + m2) * (a + g * theta1);
    let r2 = -(a + g * theta2);
    let det = m1 * l1 * l2;
    let alpha1 = (r1 * l2 - m2 * l2 * r2) / det;
    let alpha2 = ((m1 + m2) * l1 * r2 - l1 * r1) / det;
    [v, a, omega1, alpha1, omega2, alpha2, jerk]
}

/// The double pendulum's parameters `[l1, l2, m1, m2, g]` and start
/// `[x, v, θ1, ω1, θ2, ω2, a]`, for [`double_pendulum_rates`].
fn double_pendulum_start(problem: &Problem) -> ([f64; 5], [f64; 7]) {
    let c = &problem.crane;
    let (Some(l2), Some(m1), Some(m2)) = (c.rigging_length, c.hook_mass, c.payload_mass) else {
        unreachable!("a validated double pendulum has its rigging and both masses");
    };
    let s = &problem.start;
    (
        [c.rope_length, l2, m1, m2, c.gravity],
        [
            s.position,
            s.velocity,
            s.swing_angle,
            s.swing_rate,
            s.swing_angle2,
            s.swing_rate2,
            s.acceleration,
        ],
    )
}

/// Re-simulates `inputs` on the linearized double pendulum (module docs) and checks every
/// limit on both angles and the arrival of both at rest.
fn verify_double(problem: &Problem, inputs: Vec<f64>) -> Result<VerifiedPlan, VerificationFailure> {
    let (parameters, start) = double_pendulum_start(problem);
    let rows = inputs.len() + 1;
    let tr = Trajectory::with_capacity(rows, problem.model_kind() == ModelKind::Jerk)
        .with_payload_columns();
    verify_stepped(
        problem,
        inputs,
        start,
        tr,
        |_, y, jerk| double_pendulum_rates(parameters, y, jerk),
        |y| y[2].abs().max(y[4].abs()),
        |tr, _, y| tr.push_payload(y[4], y[5]),
    )
}

/// The derivative `f(t, y, j)` of a stepped re-simulation's state `y` under the jerk `j`.
trait Rates<const M: usize>: Fn(f64, [f64; M], f64) -> [f64; M] {}
impl<const M: usize, F: Fn(f64, [f64; M], f64) -> [f64; M]> Rates<M> for F {}

/// The start `[x, v, θ, ω, a]` of the linearized crane on a hoisting rope and its derivative
/// `[v, a, ω, −(g θ + a + 2 l' ω)/l, j]` at `(t, y, j)`, `l(t)` the hoist moves' profile.
fn hoisting_model(problem: &Problem) -> ([f64; 5], impl Rates<5>) {
    let profile = problem.rope_profile();
    let g = problem.crane.gravity;
    let s = &problem.start;
    let start = [
        s.position,
        s.velocity,
        s.swing_angle,
        s.swing_rate,
        s.acceleration,
    ];
    let rates = move |tau: f64, y: [f64; 5], jerk: f64| {
        let [_, v, theta, omega, a] = y;
        let (l, l_rate, _) = profile.at(tau);
        [
            v,
            a,
            omega,
            -(g * theta + a + 2.0 * l_rate * omega) / l,
            jerk,
        ]
    };
    (start, rates)
}

/// Re-simulates `inputs` on the linearized crane with the rope length `l(t)` of the problem's
/// hoist moves (module docs), `l θ'' + 2 l' θ' + g θ = −a`, and checks every limit and the
/// arrival at rest; the trajectory gains the rope's length and rate.
fn verify_hoisting(
    problem: &Problem,
    inputs: Vec<f64>,
) -> Result<VerifiedPlan, VerificationFailure> {
    let profile = problem.rope_profile();
    let (start, rates) = hoisting_model(problem);
    let rows = inputs.len() + 1;
    let tr = Trajectory::with_capacity(rows, problem.model_kind() == ModelKind::Jerk)
        .with_rope_columns();
    verify_stepped(
        problem,
        inputs,
        start,
        tr,
        rates,
        |y| y[2].abs(),
        |tr, t, _| {
            let (length, rate, _) = profile.at(t);
            tr.push_rope(length, rate);
        },
    )
}

/// The angles `[θ, θ2]` (`θ2 = 0` on a single pendulum) at the end of every integration step
/// of the stepped re-simulation of `inputs` ([`verify_stepped`]: the double pendulum, or a
/// hoisting rope), [`stepped_steps`] per sample in time order; empty for a problem the
/// closed form re-simulates.
pub(crate) fn step_angles(problem: &Problem, inputs: &[f64]) -> Vec<[f64; 2]> {
    let mut angles = Vec::with_capacity(inputs.len() * stepped_steps(problem));
    if problem.crane.is_double() {
        let (parameters, start) = double_pendulum_start(problem);
        let rates = |_, y, jerk| double_pendulum_rates(parameters, y, jerk);
        integrate(
            problem,
            inputs,
            start,
            rates,
            |_, _, _| {},
            |_, y| angles.push([y[2], y[4]]),
        );
    } else if problem.hoists() {
        let (start, rates) = hoisting_model(problem);
        integrate(
            problem,
            inputs,
            start,
            rates,
            |_, _, _| {},
            |_, y| angles.push([y[2], 0.0]),
        );
    }
    angles
}

/// Integration steps per sample of the stepped re-simulation: [`NONLINEAR_STEPS`] or more,
/// `w h ≤` [`NONLINEAR_STEP_RATE`] for the fastest swing.
pub(crate) fn stepped_steps(problem: &Problem) -> usize {
    let rate = problem.swing_frequency() * problem.planner.sample_period / NONLINEAR_STEP_RATE;
    NONLINEAR_STEPS.max(rate.ceil() as usize)
}

/// Integrates a state `y = [x, v, …, a]` (the acceleration last) from `start` under `inputs`
/// by 3/8-rule steps, [`stepped_steps`] per sample: `on_sample(t, y, jerk)` at every sample
/// (the last one after the inputs included, with input 0), `on_step(t, y)` after every step.
fn integrate<const M: usize>(
    problem: &Problem,
    inputs: &[f64],
    start: [f64; M],
    rates: impl Fn(f64, [f64; M], f64) -> [f64; M],
    mut on_sample: impl FnMut(f64, &[f64; M], f64),
    mut on_step: impl FnMut(f64, &[f64; M]),
) {
    let dt = problem.planner.sample_period;
    let steps = stepped_steps(problem);
    let h = dt / steps as f64;
    let kind = problem.model_kind();
    let acc = M - 1;
    let mut y = start;
    for k in 0..=inputs.len() {
        let u = inputs.get(k).copied().unwrap_or(0.0);
        let jerk = match kind {
            ModelKind::Acceleration => {
                y[acc] = u;
                0.0
            }
            ModelKind::Jerk => u,
        };
        let t = grid_time(k, dt);
        on_sample(t, &y, jerk);
        if k == inputs.len() {
            break;
        }
        for i in 0..steps {
            let tau = t + i as f64 * h;
            y = three_eighths(tau, y, h, |tau, y| rates(tau, y, jerk));
            on_step(tau + h, &y);
        }
    }
}

/// Re-simulates `inputs` from `start` by 3/8-rule steps of a state `y = [x, v, …, a]` (the
/// acceleration last), [`stepped_steps`] per sample ([`integrate`]), into `tr`, and checks
/// it: every limit at the samples, C1 and C2 at every step with `planner.between_samples`,
/// the arrival at rest. `rates(t, y, jerk)` is the derivative, `swing(y)` the largest angle
/// in `y`, `record` what a sample adds to the trajectory beyond the crane state; the
/// continuous maxima are taken over the steps.
fn verify_stepped<const M: usize>(
    problem: &Problem,
    inputs: Vec<f64>,
    start: [f64; M],
    mut tr: Trajectory,
    rates: impl Fn(f64, [f64; M], f64) -> [f64; M],
    swing_of: impl Fn(&[f64; M]) -> f64,
    record: impl Fn(&mut Trajectory, f64, &[f64; M]),
) -> Result<VerifiedPlan, VerificationFailure> {
    let acc = M - 1;
    let (mut swing, mut speed) = ((0.0f64, 0.0), (0.0f64, 0.0));
    integrate(
        problem,
        &inputs,
        start,
        rates,
        |t, y, jerk| {
            let state = CraneState {
                x: y[0],
                v: y[1],
                theta: y[2],
                omega: y[3],
                a: y[acc],
            };
            tr.push(t, &state, jerk);
            record(&mut tr, t, y);
        },
        |t, y| {
            let peak = swing_of(y);
            if peak > swing.0 {
                swing = (peak, t);
            }
            if y[1].abs() > speed.0 {
                speed = (y[1].abs(), t);
            }
        },
    );
    if let Some(k) = (0..tr.t.len()).find(|&k| !(tr.theta[k].is_finite() && tr.x[k].is_finite())) {
        return Err(VerificationFailure::NotFinite { time: tr.t[k] });
    }
    check_samples(problem, &tr, false)?;
    if problem.planner.between_samples {
        check_between_steps(problem, swing, speed)?;
    }
    let terminal_error = check_arrival(problem, &tr)?;
    Ok(VerifiedPlan {
        verification: stepped_extremes(&tr, swing.0, speed.0, terminal_error),
        inputs,
        trajectory: tr,
    })
}

/// C1 and C2 at every integration step (`planner.between_samples`): the largest `|θ|` and
/// `|v|` seen there, each with its time.
fn check_between_steps(
    problem: &Problem,
    (swing, swing_at): (f64, f64),
    (speed, speed_at): (f64, f64),
) -> Result<(), VerificationFailure> {
    let lim = &problem.limits;
    for (limit, value, time, bound) in [
        (Limit::Swing, swing, swing_at, lim.swing_angle),
        (Limit::Velocity, speed, speed_at, lim.velocity),
    ] {
        if value > bound * (1.0 + LIMIT_TOLERANCE) {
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
    Ok(())
}

/// C1-C4 and no overshoot at every sample.
fn check_samples(
    problem: &Problem,
    tr: &Trajectory,
    nonlinear: bool,
) -> Result<(), VerificationFailure> {
    let lim = &problem.limits;
    let mut checks = vec![(Limit::Swing, &tr.theta, lim.swing_angle)];
    if let Some(theta2) = &tr.theta2 {
        checks.push((Limit::Swing, theta2, lim.swing_angle));
    }
    checks.extend([
        (Limit::Velocity, &tr.v, lim.velocity),
        (Limit::Acceleration, &tr.a, lim.acceleration),
    ]);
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
    if let (true, Some(xf)) = (problem.planner.no_overshoot, problem.target.position) {
        let s = problem.direction();
        let allowed = arrival_tolerances(problem, tr)[0].3;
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

/// Each component of the final state that must be at rest: its name, its error, its unit,
/// its tolerance and its scale (module docs), `x − x_f` first (absent for a velocity target,
/// whose end position is free, and whose velocity error is `v − v_f`).
fn arrival_tolerances(
    problem: &Problem,
    tr: &Trajectory,
) -> Vec<(&'static str, f64, &'static str, f64, f64)> {
    let lim = &problem.limits;
    let last = tr.t.len() - 1;
    let excursion =
        |values: &[f64], end: f64| values.iter().fold(0.0f64, |m, x| m.max((x - end).abs()));
    // The floors of the rates, angles and input shrink with a move shorter than full speed
    // covers in one sample: its motion is that much smaller than the limits.
    let small = match problem.target.position {
        Some(xf) => {
            let reach = lim.velocity * problem.planner.sample_period;
            (excursion(&tr.x, xf) / reach).min(1.0)
        }
        None => 1.0,
    };
    let floors = Limits {
        swing_angle: small * lim.swing_angle,
        velocity: small * lim.velocity,
        acceleration: small * lim.acceleration,
        ..*lim
    };
    let rate_floor = floors.swing_angle * problem.swing_frequency();
    // (name, column, its final value's deviation, unit, floor, excursion)
    let mut components = Vec::new();
    match (problem.target.position, problem.target.velocity) {
        (Some(xf), _) => {
            components.push((
                "x - x_f",
                tr.x[last] - xf,
                "m",
                problem.start.position.abs() + xf.abs(),
                excursion(&tr.x, xf),
            ));
            components.push((
                "v",
                tr.v[last],
                "m/s",
                floors.velocity,
                Trajectory::max_abs(&tr.v),
            ));
        }
        (None, v_f) => {
            let v_f = v_f.unwrap_or(0.0);
            components.push((
                "v - v_f",
                tr.v[last] - v_f,
                "m/s",
                floors.velocity,
                excursion(&tr.v, v_f),
            ));
        }
    }
    // On the double pendulum the two angles move together (each mode is both), so they
    // share their scale, the larger excursion of the two, and so do the rates.
    let payload = |column: &Option<Vec<f64>>| column.as_deref().map_or(0.0, Trajectory::max_abs);
    let angles = Trajectory::max_abs(&tr.theta).max(payload(&tr.theta2));
    let rates = Trajectory::max_abs(&tr.omega).max(payload(&tr.omega2));
    components.extend([
        ("theta", tr.theta[last], "rad", floors.swing_angle, angles),
        ("omega", tr.omega[last], "rad/s", rate_floor, rates),
    ]);
    if let (Some(theta2), Some(omega2)) = (&tr.theta2, &tr.omega2) {
        components.push(("theta2", theta2[last], "rad", floors.swing_angle, angles));
        components.push(("omega2", omega2[last], "rad/s", rate_floor, rates));
    }
    components.push((
        "a",
        tr.a[last],
        "m/s^2",
        floors.acceleration,
        Trajectory::max_abs(&tr.a),
    ));
    components
        .into_iter()
        .map(|(name, error, unit, floor, excursion)| {
            let tolerance = (ARRIVAL_TOLERANCE * excursion).max(ROUNDING_FLOOR * floor);
            (name, error, unit, tolerance, excursion)
        })
        .collect()
}

/// Checks the arrival; returns the largest error.
fn check_arrival(problem: &Problem, tr: &Trajectory) -> Result<f64, VerificationFailure> {
    let time = tr.t[tr.t.len() - 1];
    let mut worst = 0.0f64;
    for (quantity, error, unit, tolerance, scale) in arrival_tolerances(problem, tr) {
        if error.abs() > tolerance || error.is_nan() {
            return Err(VerificationFailure::NotAtRest {
                quantity,
                unit,
                time,
                error,
                tolerance,
                scale,
            });
        }
        worst = worst.max(error.abs());
    }
    Ok(worst)
}
