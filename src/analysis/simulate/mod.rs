//! Simulation of a planned motion on the **nonlinear** crane (paper eq. 1), open loop or under
//! a PD force controller (the paper's Fig. 2), by fixed-step classical RK4.
//!
//! The planner works on the small-angle pendulum `θ'' + (g/l) θ = −x''/l` (eq. 2). This module
//! asks what the plan does to the real pendulum `l θ'' + cos θ x'' + g sin θ = 0`: how far it
//! swings, how much swing is left at the end, and, under feedback, when the trolley arrives.
//!
//! ```no_run
//! use craneplan::analysis::simulate::{simulate, ControllerKind, SimulationOptions};
//! use craneplan::PlanSettings;
//! let file = craneplan::io::problem_file::load_with_setup("examples/paper-simulation.toml".as_ref())?;
//! let options = SimulationOptions { controller: ControllerKind::Pd, ..Default::default() };
//! let outcome = simulate(&file.problem, &file.setup, &options, &PlanSettings::default())?;
//! if let Some(sim) = &outcome.simulation {
//!     println!("max |θ| = {} rad, residual {} rad", sim.max_swing, sim.residual_swing);
//! }
//! # Ok::<(), craneplan::Error>(())
//! ```
//!
//! **The models** ([`dynamics`]), from the problem's start state `(x0, v0, θ0, ω0)`:
//!
//! * **open loop** ([`ControllerKind::OpenLoop`]): the trolley moves exactly as planned,
//!   `x = x_d(t)`, `x'' = a_d(t)` (the plan's piecewise-linear acceleration,
//!   [`crate::analysis::motion::Motion`]); only the pendulum `θ'' = −(g sin θ + cos θ a_d(t))/l` is
//!   integrated;
//! * **pd** ([`ControllerKind::Pd`]): a trolley of mass `M` (`crane.trolley_mass`) with a
//!   payload `m` (`crane.payload_mass`) and viscous friction `f` (`crane.friction`), all from
//!   the simulation [`Setup`],
//!   `(M + m) x'' + m l (θ'' cos θ − θ'² sin θ) + f x' = F + F_dist` together with eq. (1),
//!   the force `F` from PD tracking of the planned position and velocity plus a
//!   computed-torque feedforward ([`controller`]), and `F_dist` the problem's
//!   `[disturbance]`. Gains from `[controller]`, else [`controller::default_gains`].
//!
//! **Integration** ([`crate::crane::rk4`]): the step is `h = T / n` with `T` the plan's sample period and
//! `n` ([`steps_per_sample`]) the least whole number with `h ≤ MAX_STEP` (1 ms) and
//! `h λ ≤ STEP_RATE` (0.1), `λ` the fastest rate of the system: the pendulum's `√(g/l)` and,
//! under PD, the error loop's `kd/M + √(kp/M)`. The steps are aligned to the sample instants
//! (where the planned acceleration may jump) and split at the instants a disturbance switches,
//! so the input is smooth within every step and RK4 keeps its fourth order.
//!
//! **Window**: from `t = 0` to the planned arrival `N* T` (or the disturbance's last switch,
//! if later) plus a settle window of [`SETTLE_PERIODS`] pendulum periods `2π √(l/g)`, rounded
//! up to a whole number of sample periods. After the planned arrival the setpoint rests at
//! the end of the plan.
//!
//! **Report** ([`Simulation`], measured at every integration step, see [`measure`]):
//! `max_swing` `max |θ(t)|`; `max_tracking_error` `max |x − x_d|` (0 open loop);
//! `arrival_time`, the first time from which on to the end of the window
//! `|x − x_f| ≤` [`POSITION_TOLERANCE`] and `|v| ≤` [`VELOCITY_TOLERANCE`];
//! `residual_swing`, the amplitude of the free swing at the end of the window from the
//! pendulum's energy about the hanging position, `θ_amp = acos(1 − E/(g l))`,
//! `E = ½ l² ω² + g l (1 − cos θ)` per unit payload mass ([`dynamics::swing_amplitude`]). The
//! trolley is at rest there (a note says so when it is not), so the swing is free and `E` is
//! constant: the figure does not depend on when it is taken.
//!
//! **Verdict**: the run keeps a limit when its maximum over the run (`max_swing`, and the
//! trolley's `max_velocity` and `max_acceleration` at every step) is within the limit
//! `(1 + LIMIT_TOLERANCE)` ([`crate::planner::verify::LIMIT_TOLERANCE`]); `passed` is true
//! when it keeps them all and arrives. The command exits 0 then and 1 otherwise. The jerk is
//! not judged: under PD the trolley's acceleration follows from the force, and open loop it
//! is the plan's.
//!
//! **The double pendulum** (`crane.rigging_length`): open loop the trolley follows the plan
//! and the hook and payload angles `[θ1, ω1, θ2, ω2]` are integrated on the nonlinear double
//! pendulum ([`DoublePendulum::angular_accelerations`], or its linearization with
//! [`SwingModel::Linear`]); under PD the force drives the trolley and both masses together
//! ([`double_plant`]: a 3×3 mass matrix), with the feedforward of the same plant and default
//! gains for the whole mass `M + m1 + m2` on the length `l1 + l2`. `max_swing` is over both
//! angles, the step and the settle window use the fast and the slow mode, and
//! `residual_swing` is the largest angle the free swing left at the end reaches on the
//! linearized modes ([`DoublePendulum::free_swing_bound`]).
//!
//! **Hoisting** (`[[hoist]]`): the rope length `l(t)`, `l'`, `l''` of the problem's profile
//! enter both models ([`dynamics`]: the pendulum's `2 l' θ'` and the trolley's `l''` and `l'`
//! terms; the PD feedforward uses the rope as it is at the instant). The step is set by the
//! shortest rope, the settle window and the residual by the final one; the run records the
//! rope's length and rate, and the planned swing drawn against it is the plan's own samples
//! (then at rest).

pub mod controller;
pub mod double_plant;
pub mod dynamics;
pub mod measure;
pub mod random;
pub mod reference;
pub mod setup;
pub mod spherical;
pub mod wind;

pub use controller::{ControllerKind, GainSource, Gains};
pub use setup::{ControllerGains, Disturbance, DisturbanceKind, Masses, Setup};

use crate::analysis::motion::Motion;
use crate::crane::closed_form::CraneState;
use crate::crane::double_pendulum::DoublePendulum;
use crate::crane::trajectory::Trajectory;
use crate::error::Error;
use crate::numbers;
use crate::planner::plan::{plan_with, Plan};
use crate::planner::replan::{KeptReason, Measured, ReplanStatus, Replanner, Thresholds};
use crate::planner::settings::PlanSettings;
use crate::planner::verify::LIMIT_TOLERANCE;
use crate::problem::{Limits, Problem, RopeProfile, SwingModel, Target};
use controller::{DisturbanceForce, Pd, Push};
use double_plant::DoublePlant;
use dynamics::Plant;
use measure::{hermite_peak, Arrival};
use reference::{Reference, Setpoint};
use serde::Serialize;

/// Largest integration step (s).
pub const MAX_STEP: f64 = 1e-3;
/// Largest product of the step and the system's fastest rate (dimensionless). At 0.1 the
/// RK4 error per step on that mode is about `0.1⁵/120 ≈ 1e-7` of it.
pub const STEP_RATE: f64 = 0.1;
/// The settle window after the planned arrival, in pendulum periods `2π √(l/g)`.
pub const SETTLE_PERIODS: f64 = 3.0;
/// Arrival tolerance on the position (m): 1 mm, as `craneplan evaluate`.
pub const POSITION_TOLERANCE: f64 = crate::analysis::ARRIVAL_POSITION_TOLERANCE;
/// Arrival tolerance on the velocity (m/s): 1 mm/s, as `craneplan evaluate`.
pub const VELOCITY_TOLERANCE: f64 = crate::analysis::ARRIVAL_VELOCITY_TOLERANCE;
/// Most integration steps one simulation may take.
pub const MAX_STEPS: usize = 50_000_000;

/// How to simulate. The default: open loop, nonlinear pendulum, [`steps_per_sample`]'s step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulationOptions {
    /// Open loop or PD.
    pub controller: ControllerKind,
    /// The pendulum integrated: [`SwingModel::Nonlinear`] (eq. 1, the default), or the
    /// planner's own [`SwingModel::Linear`] (eq. 2), to check the integrator.
    pub pendulum: SwingModel,
    /// Integration steps per sample period, instead of [`steps_per_sample`]'s choice.
    pub steps_per_sample: Option<usize>,
    /// With [`ControllerKind::Replan`], how often to replan (s): a whole number of sample
    /// periods; `None`: every sample.
    pub replan_period: Option<f64>,
}

impl Default for SimulationOptions {
    fn default() -> Self {
        SimulationOptions {
            controller: ControllerKind::OpenLoop,
            pendulum: SwingModel::Nonlinear,
            steps_per_sample: None,
            replan_period: None,
        }
    }
}

/// A simulated run, sampled at the plan's sample instants `t_k = k T` over the window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulatedTrajectory {
    /// The simulated trolley and payload (`t, x, v, theta, omega, a`; no jerk column).
    #[serde(flatten)]
    pub run: Trajectory,
    /// Planned trolley position `x_d(t_k)` (m).
    pub x_ref: Vec<f64>,
}

/// The result of a simulation. Field names are the JSON interface; SI units, radians.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Simulation {
    /// `open-loop`, `pd` or `replan`.
    pub controller: ControllerKind,
    /// With replanning, the replans made (the first plan included); absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub replans: Option<usize>,
    /// With replanning, the wall time of one replan (ms).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub replan_time_ms: Option<Spread>,
    /// `nonlinear` or `linear`.
    pub pendulum: SwingModel,
    /// `N* T` of the plan (s).
    pub planned_arrival_time: f64,
    /// When the trolley arrived and stayed (s); `None` (JSON `null`) when it is not within the
    /// tolerances at the end of the window.
    pub arrival_time: Option<f64>,
    /// `max |θ(t)|` (rad).
    pub max_swing: f64,
    /// Free-swing amplitude at the end of the window, from the swing's energy (rad).
    pub residual_swing: f64,
    /// `max |x − x_d|` (m); 0 open loop.
    pub max_tracking_error: f64,
    /// `max |v(t)|` of the trolley (m/s).
    pub max_velocity: f64,
    /// `max |a(t)|` of the trolley (m/s²).
    pub max_acceleration: f64,
    /// Which limits the run keeps (module docs).
    pub limits_kept: LimitsKept,
    /// It keeps every limit and arrives.
    pub passed: bool,
    /// `x − x_f` at the end of the window (m); `None` for a velocity target.
    pub final_position_error: Option<f64>,
    /// `v` at the end of the window (m/s).
    pub final_velocity: f64,
    /// The PD gains used (`None` open loop).
    pub gains: Option<Gains>,
    /// The disturbance applied (`None` open loop, or when the problem has none).
    pub disturbance: Option<Disturbance>,
    /// The plan's sample period `T` (s).
    pub sample_period: f64,
    /// The integration step `h = T / steps_per_sample` (s).
    pub step: f64,
    /// Integration steps per sample period.
    pub steps_per_sample: usize,
    /// The settle window after the planned arrival or the disturbance (s).
    pub settle_window: f64,
    /// End of the simulation (s).
    pub end_time: f64,
    /// Arrival tolerance on the position (m).
    pub position_tolerance: f64,
    /// Arrival tolerance on the velocity (m/s).
    pub velocity_tolerance: f64,
    /// The problem's target `x_f` (m); `None` for a velocity target.
    pub target: Option<f64>,
    /// The problem's target velocity `v_f` (m/s), for a velocity target.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target_velocity: Option<f64>,
    /// The problem's limits (the plan keeps them on the linear model).
    pub limits: Limits,
    /// Remarks on the run.
    pub notes: Vec<String>,
    /// The run at the sample instants.
    pub trajectory: SimulatedTrajectory,
    /// The plan over the same instants (after its arrival: at rest), for plotting.
    #[serde(skip)]
    pub planned: Trajectory,
}

/// Which limits a simulated run keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct LimitsKept {
    /// C1.
    pub swing: bool,
    /// C2.
    pub velocity: bool,
    /// C3.
    pub acceleration: bool,
}

impl LimitsKept {
    /// All three hold.
    pub fn all(&self) -> bool {
        self.swing && self.velocity && self.acceleration
    }
}

impl Simulation {
    /// The simulated run as a [`Trajectory`] (no jerk column), for plotting.
    pub fn simulated(&self) -> &Trajectory {
        &self.trajectory.run
    }
}

/// A plan and, when it is optimal, its simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The plan.
    pub plan: Plan,
    /// Its simulation; `None` when the plan is not optimal.
    pub simulation: Option<Simulation>,
}

/// Plans `problem` with `settings`, then simulates the plan with `setup`. Errors only for an
/// invalid problem, setup or options.
pub fn simulate(
    problem: &Problem,
    setup: &Setup,
    options: &SimulationOptions,
    settings: &PlanSettings,
) -> Result<Outcome, Error> {
    problem.validate()?;
    setup.validate()?;
    options.validate()?;
    let plan = plan_with(problem, settings)?;
    let simulation = simulate_plan(problem, setup, &plan, options, settings)?;
    Ok(Outcome { plan, simulation })
}

/// Simulates `plan`, made for `problem` (as [`simulate`] makes it), under `options`,
/// replanning with `settings` when the controller replans: another run of the same plan,
/// under another controller, say. `None` when the plan has no trajectory.
pub fn simulate_plan(
    problem: &Problem,
    setup: &Setup,
    plan: &Plan,
    options: &SimulationOptions,
    settings: &PlanSettings,
) -> Result<Option<Simulation>, Error> {
    plan.trajectory()
        .map(|tr| run(problem, setup, tr, options, Some(settings)))
        .transpose()
}

impl SimulationOptions {
    /// Checks that a given number of steps per sample is at least 1.
    pub fn validate(&self) -> Result<(), Error> {
        match self.steps_per_sample {
            Some(0) => Err(Error::invalid_option(
                "SimulationOptions::steps_per_sample",
                0,
                "must be at least 1",
            )),
            _ => Ok(()),
        }
    }
}

/// Integration steps per sample period `T`: the least `n ≥ 1` with `T/n ≤` [`MAX_STEP`] and
/// `(T/n) · fastest_rate ≤` [`STEP_RATE`].
pub fn steps_per_sample(sample_period: f64, fastest_rate: f64) -> usize {
    let shrink = 1.0 - 1e-12;
    let by_step = (sample_period / MAX_STEP * shrink).ceil();
    let by_rate = (sample_period * fastest_rate / STEP_RATE * shrink).ceil();
    by_step.max(by_rate).max(1.0) as usize
}

/// With `[noise]`, a replan is made when the measured swing is off the plan by more than this
/// many standard deviations ([`crate::planner::replan::Thresholds`]).
pub const NOISE_THRESHOLD: f64 = 3.0;

/// How a quantity spread over its values: the median, the 99th percentile (nearest rank)
/// and the largest.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread {
    /// The median.
    pub median: f64,
    /// The 99th percentile.
    pub p99: f64,
    /// The largest.
    pub max: f64,
}

impl Spread {
    /// The spread of `values` (at least one).
    fn of(values: &[f64]) -> Option<Self> {
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        let rank =
            |q: f64| sorted[((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len()) - 1];
        (!sorted.is_empty()).then(|| Spread {
            median: rank(0.5),
            p99: rank(0.99),
            max: sorted[sorted.len() - 1],
        })
    }
}

/// What a replanning run did, replan by replan.
#[derive(Debug, Default)]
struct ReplanLog {
    /// Each replan's wall time (ms).
    times_ms: Vec<f64>,
    /// Replans within loosened limits.
    relaxed: usize,
    /// Replans that kept the previous plan, and the first one's reason.
    kept: usize,
    /// Replans skipped: the measured state was within the noise's thresholds of the plan.
    followed: usize,
    first_kept: Option<KeptReason>,
}

/// The full state and input of the crane at one instant, as the run observes it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Observed {
    x: f64,
    v: f64,
    theta: f64,
    omega: f64,
    /// The payload's angle and rate on the double pendulum (0 on the single).
    theta2: f64,
    omega2: f64,
    a: f64,
    x_ref: f64,
}

impl Observed {
    /// Open loop: the trolley exactly at the setpoint `sp`, the swing `[θ, ω, θ2, ω2]`.
    fn open_loop(sp: Setpoint, [theta, omega, theta2, omega2]: [f64; 4]) -> Self {
        Observed {
            x: sp.x,
            v: sp.v,
            theta,
            omega,
            theta2,
            omega2,
            a: sp.a,
            x_ref: sp.x,
        }
    }
}

/// The time grid: `K` sample periods of `T`, `n` steps each.
#[derive(Debug, Clone, Copy)]
struct Grid {
    period: f64,
    samples: usize,
    steps: usize,
}

/// What the run measures as it goes.
struct Recorder<'a> {
    /// `x_f`, or `None` for a velocity target.
    target: Option<f64>,
    /// `v_f`: 0, or the velocity target.
    end_velocity: f64,
    /// The rope's profile, recorded at every sample, with hoisting.
    hoisting: Option<&'a RopeProfile>,
    max_swing: f64,
    max_tracking_error: f64,
    max_velocity: f64,
    max_acceleration: f64,
    arrival: Arrival,
    samples: SimulatedTrajectory,
    last: Option<Observed>,
}

impl<'a> Recorder<'a> {
    fn new(
        target: &Target,
        capacity: usize,
        double: bool,
        hoisting: Option<&'a RopeProfile>,
    ) -> Self {
        let mut run = Trajectory::with_capacity(capacity, false);
        if hoisting.is_some() {
            run = run.with_rope_columns();
        }
        Recorder {
            target: target.position,
            end_velocity: target.end_velocity(),
            hoisting,
            max_swing: 0.0,
            max_tracking_error: 0.0,
            max_velocity: 0.0,
            max_acceleration: 0.0,
            arrival: Arrival::default(),
            samples: SimulatedTrajectory {
                run: if double {
                    run.with_payload_columns()
                } else {
                    run
                },
                x_ref: Vec::with_capacity(capacity),
            },
            last: None,
        }
    }

    /// The state at the end of a step of length `h` ending at `t` (or the start, `h = 0`).
    fn step(&mut self, t: f64, h: f64, o: &Observed) {
        let peak = match &self.last {
            Some(p) => hermite_peak(p.theta, p.omega, o.theta, o.omega, h)
                .max(hermite_peak(p.theta2, p.omega2, o.theta2, o.omega2, h)),
            None => o.theta.abs().max(o.theta2.abs()),
        };
        self.max_swing = self.max_swing.max(peak);
        self.max_tracking_error = self.max_tracking_error.max((o.x - o.x_ref).abs());
        self.max_velocity = self.max_velocity.max(o.v.abs());
        self.max_acceleration = self.max_acceleration.max(o.a.abs());
        let arrived = self
            .target
            .is_none_or(|x_f| (o.x - x_f).abs() <= POSITION_TOLERANCE)
            && (o.v - self.end_velocity).abs() <= VELOCITY_TOLERANCE;
        self.arrival.record(t, arrived);
        self.last = Some(*o);
    }

    fn sample(&mut self, t: f64, o: &Observed) {
        let state = CraneState {
            x: o.x,
            v: o.v,
            theta: o.theta,
            omega: o.omega,
            a: o.a,
        };
        self.samples.run.push(t, &state, 0.0);
        self.samples.run.push_payload(o.theta2, o.omega2);
        if let Some(profile) = self.hoisting {
            let (length, rate, _) = profile.at(t);
            self.samples.run.push_rope(length, rate);
        }
        self.samples.x_ref.push(o.x_ref);
    }
}

/// Integrates `y' = rhs(k, τ, y, push)` over the grid, `τ` the time into sample interval `k`,
/// with steps split at the disturbance's switches, recording `observe(k, τ, y, push)` at the
/// end of every step and at every sample instant. `at_sample(k, y)` runs at the start of
/// every interval `k`, before it is integrated (where a replanning controller replans).
fn integrate<const N: usize>(
    y0: [f64; N],
    grid: Grid,
    disturbance: &DisturbanceForce,
    rhs: impl Fn(usize, f64, &[f64; N], Push) -> [f64; N],
    observe: impl Fn(usize, f64, &[f64; N], Push) -> Observed,
    mut at_sample: impl FnMut(usize, &[f64; N]),
    rec: &mut Recorder,
) -> Observed {
    let (period, n) = (grid.period, grid.steps);
    let h = period / n as f64;
    let switches = disturbance.switches();
    let mut y = y0;
    let first = observe(0, 0.0, &y, disturbance.push_at(0.0));
    rec.step(0.0, 0.0, &first);
    rec.sample(0.0, &first);
    let mut cuts = Vec::with_capacity(2 + switches.len());
    for k in 0..grid.samples {
        at_sample(k, &y);
        let t_k = k as f64 * period;
        for i in 0..n {
            let tau0 = i as f64 * h;
            let tau1 = if i + 1 == n {
                period
            } else {
                (i + 1) as f64 * h
            };
            let margin = 1e-9 * h;
            cuts.clear();
            cuts.push(tau0);
            // The switches are in increasing order: those within the step, found by bisection.
            let first = switches.partition_point(|s| s - t_k <= tau0 + margin);
            let inside = switches[first..].partition_point(|s| s - t_k < tau1 - margin);
            cuts.extend(switches[first..first + inside].iter().map(|s| s - t_k));
            cuts.push(tau1);
            for piece in cuts.windows(2) {
                let (a, b) = (piece[0], piece[1]);
                let force = disturbance.push_at(t_k + 0.5 * (a + b));
                y = crate::crane::rk4::step(|tau, y| rhs(k, tau, y, force), a, &y, b - a);
                rec.step(t_k + b, b - a, &observe(k, b, &y, force));
            }
        }
        let t = crate::numbers::grid_time(k + 1, period);
        rec.sample(t, &observe(k + 1, 0.0, &y, disturbance.push_at(t)));
    }
    rec.last.unwrap_or(first)
}

/// The samples between replans: `period` (s) in sample periods `sample_period`, a whole number
/// of them, at least 1; every sample when `None`.
fn replan_samples(period: Option<f64>, sample_period: f64) -> Result<usize, Error> {
    let Some(p) = period else {
        return Ok(1);
    };
    let ratio = p / sample_period;
    let whole = ratio.round();
    if p.is_finite() && whole >= 1.0 && (ratio - whole).abs() <= 1e-9 * ratio && whole < 1e9 {
        return Ok(whole as usize);
    }
    Err(Error::invalid_option(
        "--replan-period",
        format!("{} s", numbers::approx(p)),
        format!(
            "must be a whole number of sample periods, at least one: planner.sample_period = {} s",
            numbers::approx(sample_period)
        ),
    ))
}

/// `trajectory` (sampled every `period`) and then, to `until`, the rest it arrives at: the last
/// sample repeated at every later sample instant (with no acceleration, jerk or rope rate).
fn at_rest_after(trajectory: &Trajectory, period: f64, until: f64) -> Trajectory {
    let mut tr = trajectory.clone();
    let last = tr.t.len() - 1;
    let rest = CraneState {
        x: tr.x[last],
        v: tr.v[last],
        theta: tr.theta[last],
        omega: tr.omega[last],
        a: 0.0,
    };
    let length = tr.rope_length.as_ref().map(|l| l[last]);
    let count = (until / period - 1e-9).ceil().max(0.0) as usize + 1;
    for k in tr.t.len()..count {
        // A velocity target's end keeps its speed.
        let held = CraneState {
            x: rest.x + rest.v * (k - last) as f64 * period,
            ..rest
        };
        tr.push(crate::numbers::grid_time(k, period), &held, 0.0);
        if let Some(length) = length {
            tr.push_rope(length, 0.0);
        }
    }
    tr
}

/// Simulates a planned trajectory of `problem` (sampled at `planner.sample_period`, from the
/// problem's start state, as [`crate::plan()`] returns it) with `setup`.
pub fn simulate_trajectory(
    problem: &Problem,
    setup: &Setup,
    trajectory: &Trajectory,
    options: &SimulationOptions,
) -> Result<Simulation, Error> {
    run(problem, setup, trajectory, options, None)
}

/// [`simulate_trajectory`], replanning with `settings` when the controller replans.
fn run(
    problem: &Problem,
    setup: &Setup,
    trajectory: &Trajectory,
    options: &SimulationOptions,
    settings: Option<&PlanSettings>,
) -> Result<Simulation, Error> {
    problem.validate()?;
    setup.validate()?;
    options.validate()?;
    let crane = &problem.crane;
    let double = DoublePendulum::of(crane);
    let (l, g) = (crane.rope_length, crane.gravity);
    let period = problem.planner.sample_period;
    // The rope length at every instant (still without hoisting), and at the end.
    let profile = problem.rope_profile();
    let hoisting = problem.hoists().then_some(&profile);
    let rope_at = |k: usize, tau: f64| profile.at(k as f64 * period + tau);
    let final_length = profile.final_length();
    let model = options.pendulum;
    let reference = Reference::new(trajectory, period, crane);
    let planned_arrival_time = crate::numbers::grid_time(reference.samples(), period);
    let plant = Plant::of(crane, &setup.masses, model);
    let mut notes = Vec::new();
    if let Some(robust) = &problem.robust {
        notes.push(format!(
            "with [robust] the plan holds every rope length from {} to {} m; it is simulated on \
             crane.rope_length = {} m (set crane.rope_length to another length of the range to \
             simulate that one)",
            crate::numbers::approx(robust.rope_length_min),
            crate::numbers::approx(robust.rope_length_max),
            crate::numbers::approx(l),
        ));
    }

    let (gains, disturbance) = match options.controller {
        ControllerKind::OpenLoop => {
            if setup.disturbance.is_some() {
                notes.push(
                    "the disturbance is ignored open loop: the trolley follows the plan exactly"
                        .to_string(),
                );
            }
            (None, DisturbanceForce::default())
        }
        ControllerKind::Pd | ControllerKind::Replan => {
            // A double pendulum's default gains are for the whole mass on the whole length.
            let for_gains = match &double {
                Some(d) => Plant {
                    payload_mass: d.hook_mass + d.payload_mass,
                    rope_length: d.rope_length + d.rigging_length,
                    ..plant
                },
                None => plant,
            };
            (
                Some(controller::gains(&for_gains, setup.controller)),
                DisturbanceForce::new(setup.disturbance)?,
            )
        }
    };
    // The fastest swing sets the step, the slowest the settle window.
    let (swing_rate, slowest) = match &double {
        Some(d) => (d.mode_frequencies()[1], d.mode_frequencies()[0]),
        None => ((g / profile.shortest()).sqrt(), (g / final_length).sqrt()),
    };
    let fastest = match &gains {
        Some(gains) => swing_rate.max(controller::loop_rate(&plant, gains)),
        None => swing_rate,
    };
    let steps = options
        .steps_per_sample
        .unwrap_or_else(|| steps_per_sample(period, fastest));
    let pendulum_period = 2.0 * std::f64::consts::PI / slowest;
    let settle_window = SETTLE_PERIODS * pendulum_period;
    let until = planned_arrival_time.max(disturbance.last_switch()) + settle_window;
    let samples = (until / period - 1e-9).ceil().max(1.0) as usize;
    let total = samples.saturating_mul(steps);
    if total > MAX_STEPS {
        let rule = format!(
            "the simulation would take {total} integration steps, more than {MAX_STEPS}: \
             {samples} sample periods of {steps} steps (a step is at most {MAX_STEP} s and \
             {STEP_RATE} / {} s for the fastest rate of the crane and its controller)",
            crate::numbers::sci(fastest, 4)
        );
        let approx = crate::numbers::approx;
        return Err(match (options.steps_per_sample, &gains) {
            (Some(n), _) => Error::invalid_option("SimulationOptions::steps_per_sample", n, rule),
            (None, Some(g)) if fastest > swing_rate => match setup.controller {
                Some(_) => Error::invalid("controller.kp", approx(g.kp), rule),
                None => Error::invalid("crane.trolley_mass", approx(plant.trolley_mass), rule),
            },
            _ => Error::invalid("crane.rope_length", approx(l), rule),
        });
    }
    let grid = Grid {
        period,
        samples,
        steps,
    };
    let end_time = crate::numbers::grid_time(samples, period);
    let mut rec = Recorder::new(&problem.target, samples + 1, double.is_some(), hoisting);
    let s0 = (trajectory.x[0], trajectory.v[0]);
    let (th0, om0) = (trajectory.theta[0], trajectory.omega[0]);
    // The payload's start on the double pendulum (0 on a single pendulum).
    let first = |column: &Option<Vec<f64>>| column.as_ref().map_or(0.0, |c| c[0]);
    let (th20, om20) = (first(&trajectory.theta2), first(&trajectory.omega2));

    let mut log = ReplanLog::default();
    let mut replanning = match options.controller {
        ControllerKind::Replan => {
            let Some(settings) = settings else {
                return Err(Error::invalid_option(
                    "SimulationOptions::controller",
                    "replan",
                    "replans with the planner's settings: use simulate, which plans",
                ));
            };
            let every = replan_samples(options.replan_period, period)?;
            let replanner = Replanner::new(problem, settings)?;
            // A noisy swing is replanned from only when it is off the plan by more than
            // NOISE_THRESHOLD standard deviations.
            let replanner = match setup.noise {
                Some(noise) => replanner.with_thresholds(Thresholds {
                    position: f64::INFINITY,
                    velocity: f64::INFINITY,
                    swing_angle: NOISE_THRESHOLD * noise.swing_angle,
                    // At least the angle's at the pendulum's frequency: the plan's rate
                    // is off the crane's by the model's own error too.
                    swing_rate: NOISE_THRESHOLD
                        * noise.swing_rate.max(noise.swing_angle * (g / l).sqrt()),
                }),
                None => replanner,
            };
            Some((replanner, every))
        }
        _ => match options.replan_period {
            Some(p) => {
                return Err(Error::invalid_option(
                    "--replan-period",
                    format!("{} s", numbers::approx(p)),
                    "needs --controller replan (or, in simulate, --versus replan)",
                ))
            }
            None => None,
        },
    };
    // The generator of the measured swing's errors, drawn at every replan.
    let mut errors = setup.noise.map(|noise| random::generator(noise.seed));
    if setup.noise.is_some() && replanning.is_none() {
        notes.push("[noise] is ignored: only --controller replan measures the swing".to_string());
    }
    if let (true, Some(_)) = (disturbance.on_payload(), &double) {
        let kind = match setup.disturbance.map(|d| d.kind) {
            Some(DisturbanceKind::Wind) => "\"wind\"",
            _ => "\"gust\"",
        };
        return Err(Error::invalid(
            "disturbance.kind",
            kind,
            "acts on a single pendulum's payload yet, not on the double pendulum's",
        ));
    }
    // The plan the PD loop follows and the sample it began at: the first plan from 0, then
    // each replan's from where it was made.
    let following = std::cell::RefCell::new((reference.clone(), 0usize));
    let setpoint = |k: usize, tau: f64| {
        let f = following.borrow();
        f.0.at(k.saturating_sub(f.1), tau)
    };
    let every = replanning.as_ref().map_or(usize::MAX, |(_, every)| *every);
    // A replanning instant at sample `k` with the crane in `[x, v, θ, ω, θ2, ω2]`: the
    // measured state (with the sensor's errors on the swing) replanned from.
    let mut at_instant = |k: usize, [x, v, theta, omega, theta2, omega2]: [f64; 6]| {
        let Some((replanner, _)) = replanning.as_mut() else {
            return;
        };
        if !k.is_multiple_of(every) {
            return;
        }
        let mut error = |sigma: f64| match &mut errors {
            Some(rng) => sigma * random::standard_normal(rng),
            None => 0.0,
        };
        let noise = setup.noise.unwrap_or_default();
        let (angle_error, rate_error) = (error(noise.swing_angle), error(noise.swing_rate));
        // The payload's angle on the double pendulum, measured with the same errors.
        let (angle2_error, rate2_error) = match &double {
            Some(_) => (error(noise.swing_angle), error(noise.swing_rate)),
            None => (0.0, 0.0),
        };
        let measured = Measured {
            position: x,
            velocity: v,
            swing_angle: theta + angle_error,
            swing_rate: omega + rate_error,
            swing_angle2: theta2 + angle2_error,
            swing_rate2: omega2 + rate2_error,
            acceleration: setpoint(k, 0.0).a,
            rope_length: hoisting.map(|_| rope_at(k, 0.0).0),
        };
        let answer = replanner.replan(&measured);
        if answer.status == ReplanStatus::Followed {
            log.followed += 1;
            return;
        }
        log.times_ms.push(answer.solve_time.as_secs_f64() * 1e3);
        match answer.status {
            ReplanStatus::Relaxed { .. } => log.relaxed += 1,
            ReplanStatus::Kept { reason } => {
                log.kept += 1;
                log.first_kept.get_or_insert(reason);
                return;
            }
            _ => {}
        }
        if let Some(plan) = replanner.plan() {
            *following.borrow_mut() = (Reference::new(plan, period, crane), k);
        }
    };
    let last = match (&gains, &double) {
        (None, Some(d)) => {
            let linear = d.pendulum();
            let rhs = |k: usize, tau: f64, y: &[f64; 4], _: Push| {
                let a = reference.at(k, tau).a;
                let [alpha1, alpha2] = match model {
                    SwingModel::Nonlinear => d.angular_accelerations(y, a),
                    SwingModel::Linear => std::array::from_fn(|b| {
                        let row = 2 * b + 1;
                        (0..4).map(|j| linear.a[(row, j)] * y[j]).sum::<f64>() + linear.b[row] * a
                    }),
                };
                [y[1], alpha1, y[3], alpha2]
            };
            let observe = |k: usize, tau: f64, y: &[f64; 4], _: Push| {
                Observed::open_loop(reference.at(k, tau), *y)
            };
            let start = [th0, om0, th20, om20];
            integrate(start, grid, &disturbance, rhs, observe, |_, _| {}, &mut rec)
        }
        (None, None) => {
            let rhs = |k: usize, tau: f64, y: &[f64; 2], _: Push| {
                let a = reference.at(k, tau).a;
                let (length, rate, _) = rope_at(k, tau);
                let rope = (length, rate);
                [
                    y[1],
                    dynamics::hoisted_swing_acceleration(model, rope, g, y[0], y[1], a),
                ]
            };
            let observe = |k: usize, tau: f64, y: &[f64; 2], _: Push| {
                Observed::open_loop(reference.at(k, tau), [y[0], y[1], 0.0, 0.0])
            };
            integrate(
                [th0, om0],
                grid,
                &disturbance,
                rhs,
                observe,
                |_, _| {},
                &mut rec,
            )
        }
        (Some(gains), Some(d)) => {
            let double_plant = DoublePlant {
                trolley_mass: plant.trolley_mass,
                friction: plant.friction,
                pendulum: *d,
                model,
            };
            let accelerations = |k: usize, tau: f64, y: &[f64; 6], push: Push| {
                let sp = setpoint(k, tau);
                let swing = [y[2], y[3], y[4], y[5]];
                let feedforward = double_plant.force_for(sp.a, y[1], &swing);
                let force = feedforward + gains.kp * (sp.x - y[0]) + gains.kd * (sp.v - y[1]);
                (
                    sp,
                    double_plant.accelerations(y[1], &swing, force + push.trolley),
                )
            };
            let rhs = |k: usize, tau: f64, y: &[f64; 6], push: Push| {
                let (_, (xa, [alpha1, alpha2])) = accelerations(k, tau, y, push);
                [y[1], xa, y[3], alpha1, y[5], alpha2]
            };
            let observe = |k: usize, tau: f64, y: &[f64; 6], push: Push| {
                let (sp, (xa, _)) = accelerations(k, tau, y, push);
                Observed {
                    x: y[0],
                    v: y[1],
                    theta: y[2],
                    omega: y[3],
                    theta2: y[4],
                    omega2: y[5],
                    a: xa,
                    x_ref: sp.x,
                }
            };
            let start = [s0.0, s0.1, th0, om0, th20, om20];
            let at_sample = |k: usize, y: &[f64; 6]| at_instant(k, *y);
            integrate(start, grid, &disturbance, rhs, observe, at_sample, &mut rec)
        }
        (Some(gains), None) => {
            let at_sample =
                |k: usize, y: &[f64; 4]| at_instant(k, [y[0], y[1], y[2], y[3], 0.0, 0.0]);
            let accelerations = |k: usize, tau: f64, y: &[f64; 4], push: Push| {
                let sp = setpoint(k, tau);
                // The feedforward knows the rope as it is at the instant.
                let plant = plant.on_rope(rope_at(k, tau));
                let pd = Pd {
                    plant,
                    gains: *gains,
                };
                let force = pd.force(&sp, y[0], y[1], y[2], y[3]) + push.trolley;
                let pushed = plant.accelerations_pushed(y[1], y[2], y[3], force, push.payload);
                (sp, pushed)
            };
            let rhs = |k: usize, tau: f64, y: &[f64; 4], push: Push| {
                let (_, (xa, tha)) = accelerations(k, tau, y, push);
                [y[1], xa, y[3], tha]
            };
            let observe = |k: usize, tau: f64, y: &[f64; 4], push: Push| {
                let (sp, (xa, _)) = accelerations(k, tau, y, push);
                Observed {
                    x: y[0],
                    v: y[1],
                    theta: y[2],
                    omega: y[3],
                    theta2: 0.0,
                    omega2: 0.0,
                    a: xa,
                    x_ref: sp.x,
                }
            };
            integrate(
                [s0.0, s0.1, th0, om0],
                grid,
                &disturbance,
                rhs,
                observe,
                at_sample,
                &mut rec,
            )
        }
    };

    // Under a trolley at constant speed the pendulum swings as under one at rest.
    let v_f = problem.target.end_velocity();
    if (last.v - v_f).abs() > VELOCITY_TOLERANCE || last.a.abs() > 1e-6 {
        notes.push(format!(
            "the trolley is still changing speed at the end (v = {} m/s, a = {} m/s^2): the \
             residual swing is not that of a free swing",
            numbers::sci(last.v, 4),
            numbers::sci(last.a, 4)
        ));
    }
    let within = |value: f64, bound: f64| value <= bound * (1.0 + LIMIT_TOLERANCE);
    let lim = &problem.limits;
    let limits_kept = LimitsKept {
        swing: within(rec.max_swing, lim.swing_angle),
        velocity: within(rec.max_velocity, lim.velocity),
        acceleration: within(rec.max_acceleration, lim.acceleration),
    };
    let planned = match hoisting {
        // The plan's own samples (its swing on the varying rope), then at rest at the target.
        Some(_) => at_rest_after(trajectory, period, end_time),
        None => Motion::from_trajectory(trajectory).sample(
            period,
            end_time,
            crane,
            trajectory.jerk.is_some(),
        ),
    };
    let replans = replanning.as_ref().map(|_| log.times_ms.len());
    if log.followed > 0 {
        notes.push(format!(
            "{} of {} replanning instants followed the plan: the measured swing was within {} \
             standard deviations of the noise of it",
            log.followed,
            log.followed + log.times_ms.len(),
            NOISE_THRESHOLD
        ));
    }
    if log.relaxed > 0 {
        notes.push(format!(
            "{} replans were made within limits loosened to what the measured state broke",
            log.relaxed
        ));
    }
    if let Some(reason) = &log.first_kept {
        notes.push(format!(
            "{} replans kept the plan they had; the first because: {reason}",
            log.kept
        ));
    }
    Ok(Simulation {
        controller: options.controller,
        replans,
        replan_time_ms: replans.and_then(|_| Spread::of(&log.times_ms)),
        pendulum: model,
        planned_arrival_time,
        arrival_time: rec.arrival.time(),
        max_swing: rec.max_swing,
        residual_swing: match &double {
            Some(d) => d.free_swing_bound(&[last.theta, last.omega, last.theta2, last.omega2]),
            None => dynamics::swing_amplitude(model, final_length, g, last.theta, last.omega),
        },
        max_tracking_error: rec.max_tracking_error,
        max_velocity: rec.max_velocity,
        max_acceleration: rec.max_acceleration,
        limits_kept,
        passed: limits_kept.all() && rec.arrival.time().is_some(),
        final_position_error: problem.target.position.map(|x_f| last.x - x_f),
        final_velocity: last.v,
        gains,
        disturbance: disturbance.disturbance(),
        sample_period: period,
        step: period / steps as f64,
        steps_per_sample: steps,
        settle_window,
        end_time,
        position_tolerance: POSITION_TOLERANCE,
        velocity_tolerance: VELOCITY_TOLERANCE,
        target: problem.target.position,
        target_velocity: problem.target.velocity,
        limits: problem.limits,
        notes,
        trajectory: rec.samples,
        planned,
    })
}
