//! The planning problem: crane, start state, target, limits, planner settings and the hoist
//! moves (`[[hoist]]`, whose rope-length profile is [`RopeProfile`]).
//!
//! Field names match the keys of the problem file ([`crate::schema`]). Units are SI, angles
//! in radians. [`Problem::validate`] enforces every rule the planner relies on and names the
//! key, the value and the rule when one is broken: the range of every value
//! ([`crate::schema`]), the start within the limits, the sample period within a quarter of
//! the pendulum period (of the shortest rope with hoisting), hoist moves in time order, and
//! the horizon cap. What only closed-loop simulation reads (masses,
//! friction, gains, a disturbance) is not here: see [`crate::analysis::simulate::Setup`].
//!
//! ```
//! use craneplan::problem::{Crane, Limits, Problem};
//! let mut problem = Problem::new(Crane::new(1.2, 9.8), 10.0, Limits::new(0.1, 2.0, 1.0), 0.02);
//! problem.limits.jerk = Some(2.0);
//! assert!(problem.validate().is_ok());
//! ```

use crate::error::Error;
use crate::numbers::{approx, significant};
use crate::schema::{self, DEFAULT_GRAVITY, DEFAULT_MAX_DURATION};
use serde::{Deserialize, Serialize};

mod axes;
mod hoist;
mod robust;
pub use axes::{component_error, PathShape, SwingLimit, TwoAxisProblem, AXIS_NAMES};
pub use hoist::{HoistMove, Piece, RopeProfile};
pub use robust::Robust;

/// Largest horizon (samples) the planner may be asked to consider:
/// `max_duration / sample_period` must not exceed it. Every problem within it plans in
/// bounded time and memory (the README states the figures measured at the cap); beyond it,
/// raise the sample period or lower the cap. The default `planner.max_duration` shrinks to
/// fit it.
pub const MAX_HORIZON_SAMPLES: usize = 50_000;
/// The sample period may be at most this fraction of the pendulum's period `2π √(l/g)`.
/// Coarser sampling loses the swing between samples (and at half a period the swing becomes
/// uncontrollable from the sampled input).
pub const MAX_SAMPLE_PERIOD_FRACTION: f64 = 0.25;

/// Which input drives the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum ModelKind {
    /// Input `a` (m/s²), state `[x, v, θ, ω]` (eq. 7-9).
    Acceleration,
    /// Input `j` (m/s³), state `[x, v, θ, ω, a]` (eq. 41-43).
    Jerk,
}

impl ModelKind {
    /// Number of states: 4 for the acceleration-driven model, 5 for the jerk-driven one.
    pub fn state_dim(self) -> usize {
        match self {
            ModelKind::Acceleration => 4,
            ModelKind::Jerk => 5,
        }
    }

    /// The name used in files and reports: `"acceleration"` or `"jerk"`.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Acceleration => "acceleration",
            ModelKind::Jerk => "jerk",
        }
    }
}

/// The crane's geometry as the planner sees it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct Crane {
    /// Rope length `l` (m), > 0.
    pub rope_length: f64,
    /// Gravity `g` (m/s²), > 0.
    #[serde(default = "default_gravity")]
    pub gravity: f64,
    /// Hook to the payload's centre of mass `l2` (m), > 0: present, the crane is a double
    /// pendulum (the hook on the rope, the payload on the rigging), and `rope_length` is
    /// trolley to hook.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rigging_length: Option<f64>,
    /// The hook block's mass `m1` (kg), > 0; required with `rigging_length`, read only then.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hook_mass: Option<f64>,
    /// The payload's mass `m2` (kg), > 0; required with `rigging_length`. Without it, only
    /// closed-loop simulation reads it ([`crate::analysis::simulate::Setup`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub payload_mass: Option<f64>,
}

fn default_gravity() -> f64 {
    DEFAULT_GRAVITY
}

impl Crane {
    /// A crane with rope length `l` (m) and gravity `g` (m/s²).
    pub fn new(rope_length: f64, gravity: f64) -> Self {
        Crane {
            rope_length,
            gravity,
            rigging_length: None,
            hook_mass: None,
            payload_mass: None,
        }
    }

    /// A double pendulum: the hook `hook_mass` (kg) on the rope `rope_length` (m), the
    /// payload `payload_mass` (kg) on `rigging_length` (m) below it.
    pub fn double(
        rope_length: f64,
        rigging_length: f64,
        hook_mass: f64,
        payload_mass: f64,
        gravity: f64,
    ) -> Self {
        Crane {
            rope_length,
            gravity,
            rigging_length: Some(rigging_length),
            hook_mass: Some(hook_mass),
            payload_mass: Some(payload_mass),
        }
    }

    /// Whether the hook swings too (`rigging_length` is set).
    pub fn is_double(&self) -> bool {
        self.rigging_length.is_some()
    }

    /// The double pendulum's two normal-mode angular frequencies (rad/s), the slow one first:
    /// `√λ` for the roots of `m1 l1 l2 λ² − (m1+m2) g (l1+l2) λ + (m1+m2) g² = 0`
    /// ([`crate::crane::double_pendulum`], which tests them against its model's eigenvalues);
    /// `None` without a rigging and both masses.
    pub fn mode_frequencies(&self) -> Option<[f64; 2]> {
        let (l1, g) = (self.rope_length, self.gravity);
        let (l2, m1, m2) = (self.rigging_length?, self.hook_mass?, self.payload_mass?);
        let (qa, qb, qc) = (m1 * l1 * l2, -(m1 + m2) * g * (l1 + l2), (m1 + m2) * g * g);
        // Both roots are positive (qb < 0 < qa, qc); the larger by the stable formula, the
        // smaller from the product of the roots, qc / qa.
        let fast = (-qb + (qb * qb - 4.0 * qa * qc).max(0.0).sqrt()) / (2.0 * qa);
        let slow = qc / (qa * fast);
        Some([slow.sqrt(), fast.sqrt()])
    }

    /// The angular frequency of the fastest swing mode (rad/s): `√(g/l)` for the single
    /// pendulum, the faster of [`Crane::mode_frequencies`] for the double pendulum.
    pub fn fastest_mode(&self) -> f64 {
        match self.mode_frequencies() {
            Some([_, fast]) => fast,
            None => (self.gravity / self.rope_length).sqrt(),
        }
    }
}

/// The initial state `q0`. Every field defaults to 0.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Start {
    /// Trolley position `x0` (m).
    pub position: f64,
    /// Trolley velocity `v0` (m/s).
    pub velocity: f64,
    /// Swing angle `θ0` (rad).
    pub swing_angle: f64,
    /// Swing rate `ω0` (rad/s).
    pub swing_rate: f64,
    /// The payload's angle `θ2(0)` (rad) on the double pendulum (`swing_angle` is then the
    /// hook's); 0 on a single pendulum.
    pub swing_angle2: f64,
    /// The payload's rate `ω2(0)` (rad/s) on the double pendulum; 0 on a single pendulum.
    pub swing_rate2: f64,
    /// Trolley acceleration `a0` (m/s²); jerk-driven model only.
    pub acceleration: f64,
}

impl Start {
    /// Whether the crane starts at rest: no velocity, swing, swing rate or acceleration.
    pub fn is_at_rest(&self) -> bool {
        [
            self.velocity,
            self.swing_angle,
            self.swing_rate,
            self.swing_angle2,
            self.swing_rate2,
            self.acceleration,
        ]
        .iter()
        .all(|v| *v == 0.0)
    }
}

/// The target: exactly one of `position` (the crane ends there at rest, with no swing) and
/// `velocity` (the joystick: the crane ends moving at that speed, with no swing and, in the
/// jerk model, no acceleration; where it is then is free).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Target {
    /// Target trolley position `x_f` (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<f64>,
    /// Target trolley velocity `v_f` (m/s), `|v_f| ≤ v_max`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<f64>,
}

impl Target {
    /// End at rest at `position` (m).
    pub fn at(position: f64) -> Self {
        Target {
            position: Some(position),
            velocity: None,
        }
    }

    /// End moving at `velocity` (m/s), wherever that is.
    pub fn moving_at(velocity: f64) -> Self {
        Target {
            position: None,
            velocity: Some(velocity),
        }
    }

    /// Whether the move ends at a commanded velocity (the position free) rather than at rest
    /// at a position.
    pub fn is_velocity(&self) -> bool {
        self.position.is_none()
    }

    /// The velocity the move ends at (m/s): `v_f`, or 0 at a position.
    pub fn end_velocity(&self) -> f64 {
        self.velocity.unwrap_or(0.0)
    }
}

/// Bounds C1-C4 of the paper, eq. (16)-(18) and (44).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct Limits {
    /// C1: `|θ| ≤ θ_max` (rad), > 0 and < π/2.
    pub swing_angle: f64,
    /// C2: `|v| ≤ v_max` (m/s), > 0.
    pub velocity: f64,
    /// C3: `|a| ≤ a_max` (m/s²), > 0.
    pub acceleration: f64,
    /// C4: `|j| ≤ j_max` (m/s³), > 0. When present the jerk-driven model is used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jerk: Option<f64>,
}

impl Limits {
    /// Swing (rad), velocity (m/s) and acceleration (m/s²) limits, no jerk limit.
    pub fn new(swing_angle: f64, velocity: f64, acceleration: f64) -> Self {
        Limits {
            swing_angle,
            velocity,
            acceleration,
            jerk: None,
        }
    }

    /// The same limits with `|j| ≤ jerk` (m/s³): the jerk-driven model.
    pub fn with_jerk(self, jerk: f64) -> Self {
        Limits {
            jerk: Some(jerk),
            ..self
        }
    }
}

/// One limit a motion can break: C1-C4, the no-overshoot rule, or a robust plan's residual
/// swing. Serialized as its [`Limit::name`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Limit {
    /// C1, `|θ| ≤ limits.swing_angle` (rad).
    Swing,
    /// C2, `|v| ≤ limits.velocity` (m/s).
    Velocity,
    /// C3, `|a| ≤ limits.acceleration` (m/s²).
    Acceleration,
    /// C4, `|jerk| ≤ limits.jerk` (m/s³).
    Jerk,
    /// `planner.no_overshoot`: never pass the target (m).
    Overshoot,
    /// `robust.residual_swing`: the residual swing amplitude at arrival of every rope length
    /// of the range (rad).
    ResidualSwing,
}

impl Limit {
    /// `swing`, `velocity`, `acceleration`, `jerk`, `overshoot` or `residual_swing`.
    pub fn name(self) -> &'static str {
        match self {
            Limit::Swing => "swing",
            Limit::Velocity => "velocity",
            Limit::Acceleration => "acceleration",
            Limit::Jerk => "jerk",
            Limit::Overshoot => "overshoot",
            Limit::ResidualSwing => "residual_swing",
        }
    }

    /// The paper's name with the quantity: `swing angle (C1)`, ..., `overshoot`.
    pub fn label(self) -> &'static str {
        match self {
            Limit::Swing => "swing angle (C1)",
            Limit::Velocity => "velocity (C2)",
            Limit::Acceleration => "acceleration (C3)",
            Limit::Jerk => "jerk (C4)",
            Limit::Overshoot => "overshoot",
            Limit::ResidualSwing => "residual swing",
        }
    }

    /// The SI unit of the limited quantity.
    pub fn unit(self) -> &'static str {
        match self {
            Limit::Swing => "rad",
            Limit::Velocity => "m/s",
            Limit::Acceleration => "m/s^2",
            Limit::Jerk => "m/s^3",
            Limit::Overshoot => "m",
            Limit::ResidualSwing => "rad",
        }
    }
}

/// Settings of the search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct Planner {
    /// Sample period `T` (s), > 0 and at most a quarter of the pendulum period.
    pub sample_period: f64,
    /// Remark 2: never pass the target (`x(k) ≤ x_f` on a move in the positive direction,
    /// `x(k) ≥ x_f` otherwise).
    #[serde(default)]
    pub no_overshoot: bool,
    /// Cap on the arrival time searched (s); beyond it the answer is "no plan". `None`: the
    /// default, [`DEFAULT_MAX_DURATION`] or less when [`MAX_HORIZON_SAMPLES`] demands
    /// ([`Problem::max_duration`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_duration: Option<f64>,
    /// Keep every limit for all `t`, not only at the samples (nonlinear plans always do).
    #[serde(default)]
    pub between_samples: bool,
    /// The pendulum the plan must hold on: the small-angle model or the nonlinear eq. (1).
    #[serde(default)]
    pub model: SwingModel,
}

impl Planner {
    /// Sample period `T` (s), and the defaults for everything else.
    pub fn new(sample_period: f64) -> Self {
        Planner {
            sample_period,
            no_overshoot: false,
            max_duration: None,
            between_samples: false,
            model: SwingModel::Linear,
        }
    }
}

/// Which pendulum a plan is made for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum SwingModel {
    /// `θ'' + (g/l) θ = −x''/l` (eq. 2).
    #[default]
    Linear,
    /// `l θ'' + cos θ x'' + g sin θ = 0` (eq. 1).
    Nonlinear,
}

impl SwingModel {
    /// `linear` or `nonlinear`, as in files and reports.
    pub fn name(self) -> &'static str {
        match self {
            SwingModel::Linear => "linear",
            SwingModel::Nonlinear => "nonlinear",
        }
    }
}

/// A complete planning problem.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct Problem {
    /// Crane geometry.
    pub crane: Crane,
    /// Initial state (defaults to rest at the origin).
    #[serde(default)]
    pub start: Start,
    /// Target position.
    pub target: Target,
    /// Bounds on swing, velocity, acceleration and optionally jerk.
    pub limits: Limits,
    /// Search settings.
    pub planner: Planner,
    /// Hoist moves, in time order (`[[hoist]]`); empty: the rope keeps its length.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub hoist: Vec<HoistMove>,
    /// An uncertain rope length (`[robust]`); `None`: the rope length is known exactly.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robust: Option<Robust>,
    /// A time the move must take at most (`[requirement]`); `None`: only plan it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub requirement: Option<Requirement>,
    /// Where the move starts on the hoist moves' clock, for a plan made during them (a
    /// replan, [`crate::planner::replan`]); `None`: at its 0. Not a file key.
    #[serde(skip)]
    pub hoist_clock: Option<HoistClock>,
}

/// A move that starts at `time` on the hoist moves' clock: their profile runs from
/// `initial_length` at its 0, and the move sees it from `time` on, as its own `t = 0`
/// ([`RopeProfile::after`]). `crane.rope_length` is then the length at `time`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoistClock {
    /// The rope length at the clock's 0 (m), from which `hoist` runs.
    pub initial_length: f64,
    /// The move's start on that clock (s), ≥ 0.
    pub time: f64,
}

/// A time the move must take at most: `plan` answers whether it can, and when not, by how
/// much every limit would have to loosen (`analysis::requirement`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct Requirement {
    /// The required arrival time (s), > 0.
    pub arrival_time: f64,
}

impl Requirement {
    /// Arrive within `arrival_time` (s).
    pub fn new(arrival_time: f64) -> Self {
        Requirement { arrival_time }
    }
}

impl Problem {
    /// A move from rest at 0 to `target` (m) on `crane` within `limits`, sampled every
    /// `sample_period` (s), with the default planner settings. Not validated: see
    /// [`Problem::validate`].
    pub fn new(crane: Crane, target: f64, limits: Limits, sample_period: f64) -> Self {
        Problem {
            crane,
            start: Start::default(),
            target: Target::at(target),
            limits,
            planner: Planner::new(sample_period),
            hoist: Vec::new(),
            robust: None,
            requirement: None,
            hoist_clock: None,
        }
    }

    /// The rope length over time that `hoist` prescribes from `crane.rope_length`, from the
    /// move's start (with a [`HoistClock`], from its time on).
    pub fn rope_profile(&self) -> RopeProfile {
        match self.hoist_clock {
            Some(clock) => RopeProfile::new(clock.initial_length, &self.hoist).after(clock.time),
            None => RopeProfile::new(self.crane.rope_length, &self.hoist),
        }
    }

    /// Whether the rope length changes during the move (`[[hoist]]` moves the rope).
    pub fn hoists(&self) -> bool {
        !self.hoist.is_empty()
    }

    /// The model the limits call for: jerk-driven when `limits.jerk` is set.
    pub fn model_kind(&self) -> ModelKind {
        match self.limits.jerk {
            Some(_) => ModelKind::Jerk,
            None => ModelKind::Acceleration,
        }
    }

    /// The bound on the model's input: `a_max` or `j_max`.
    pub fn input_limit(&self) -> f64 {
        self.limits.jerk.unwrap_or(self.limits.acceleration)
    }

    /// Pendulum natural frequency `w = √(g/l)` (rad/s); for the double pendulum, its
    /// fastest mode ([`Crane::fastest_mode`]); with hoisting, at the shortest rope length of
    /// the profile. It sets how fine the sampling must be.
    pub fn swing_frequency(&self) -> f64 {
        match (self.hoists(), &self.robust) {
            (true, _) => (self.crane.gravity / self.rope_profile().shortest()).sqrt(),
            (false, Some(r)) => (self.crane.gravity / r.rope_length_min).sqrt(),
            (false, None) => self.crane.fastest_mode(),
        }
    }

    /// The rope lengths the planner's LP holds (m): `crane.rope_length` first, then
    /// `robust.model_lengths`; only the first without `[robust]`.
    pub fn model_lengths(&self) -> Vec<f64> {
        std::iter::once(self.crane.rope_length)
            .chain(
                self.robust
                    .iter()
                    .flat_map(|r| r.model_lengths.iter().copied()),
            )
            .collect()
    }

    /// The cap on the arrival time searched (s): `planner.max_duration`, or by default
    /// [`DEFAULT_MAX_DURATION`] or [`MAX_HORIZON_SAMPLES`] sample periods, whichever is less.
    pub fn max_duration(&self) -> f64 {
        let t = self.planner.sample_period;
        self.planner
            .max_duration
            .unwrap_or_else(|| DEFAULT_MAX_DURATION.min(MAX_HORIZON_SAMPLES as f64 * t))
    }

    /// Largest horizon searched: `floor(max_duration / T)` samples (saturating).
    pub fn max_samples(&self) -> usize {
        let samples = (self.max_duration() / self.planner.sample_period) * (1.0 + 1e-12);
        samples.floor().min(usize::MAX as f64) as usize
    }

    /// Direction of the move: +1 when `x_f ≥ x0` (for a velocity target `v_f ≥ v0`), -1
    /// otherwise.
    pub fn direction(&self) -> f64 {
        let ahead = match self.target.position {
            Some(x_f) => x_f >= self.start.position,
            None => self.target.end_velocity() >= self.start.velocity,
        };
        if ahead {
            1.0
        } else {
            -1.0
        }
    }

    /// Where the move's deviations are measured from (m): the target position, or the
    /// start's for a velocity target (whose end position is free).
    pub fn reference_position(&self) -> f64 {
        self.target.position.unwrap_or(self.start.position)
    }

    /// Checks every rule on values, ranges and the start state.
    pub fn validate(&self) -> Result<(), Error> {
        schema::check_serialized(self)?;
        self.validate_target()?;
        self.validate_double_pendulum()?;
        self.validate_hoist()?;
        self.validate_robust()?;
        self.validate_requirement()?;
        self.validate_start()?;
        self.validate_sampling()
    }

    /// Exactly one of `target.position` and `target.velocity`; a commanded velocity within
    /// the velocity limit, and nothing that needs a position to arrive at (no overshoot).
    fn validate_target(&self) -> Result<(), Error> {
        let t = &self.target;
        let v_f = match (t.position, t.velocity) {
            (Some(_), None) => return Ok(()),
            (None, Some(v_f)) => v_f,
            (Some(_), Some(v_f)) => {
                return Err(Error::invalid(
                    "target.velocity",
                    approx(v_f),
                    "cannot be given with target.position: a target is a position to end at \
                     rest (m) or a velocity to end moving at (m/s), not both",
                ))
            }
            (None, None) => {
                return Err(Error::invalid(
                    "target",
                    "{}",
                    "needs one of target.position (m: end there at rest) and target.velocity \
                     (m/s: end moving at that speed)",
                ))
            }
        };
        if v_f.abs() > self.limits.velocity {
            let limit = approx(self.limits.velocity);
            return Err(Error::invalid(
                "target.velocity",
                approx(v_f),
                format!(
                    "must be within limits.velocity = {limit}: |target.velocity| <= {limit} (m/s)"
                ),
            ));
        }
        match self.planner.no_overshoot {
            true => Err(Error::invalid(
                "target.velocity",
                approx(v_f),
                "is not supported with planner.no_overshoot: there is no position to overshoot \
                 (m/s)",
            )),
            false => Ok(()),
        }
    }

    /// What the requirement check does not support yet is refused, not ignored.
    fn validate_requirement(&self) -> Result<(), Error> {
        let Some(r) = &self.requirement else {
            return Ok(());
        };
        let unsupported = [(
            self.planner.model == SwingModel::Nonlinear,
            "planner.model = \"nonlinear\"",
        )];
        match unsupported.iter().find(|(used, _)| *used) {
            Some((_, what)) => Err(Error::invalid(
                "requirement.arrival_time",
                approx(r.arrival_time),
                format!(
                    "is not supported with {what} yet: the shortfall is computed on the \
                     linearized single-rope LP (s)"
                ),
            )),
            None => Ok(()),
        }
    }

    /// `rigging_length` needs both masses; the masses alone make no double pendulum; what
    /// the double pendulum does not support yet is refused, not ignored.
    fn validate_double_pendulum(&self) -> Result<(), Error> {
        let c = &self.crane;
        let Some(rigging) = c.rigging_length else {
            let payload = [
                ("start.swing_angle2", self.start.swing_angle2, "rad"),
                ("start.swing_rate2", self.start.swing_rate2, "rad/s"),
            ];
            if let Some((key, value, unit)) = payload.into_iter().find(|p| p.1 != 0.0) {
                return Err(Error::invalid(
                    key,
                    approx(value),
                    format!(
                        "is read only with crane.rigging_length (the payload's swing on the \
                         double pendulum); a single pendulum's swing is start.swing_angle and \
                         start.swing_rate ({unit})"
                    ),
                ));
            }
            return match c.hook_mass {
                Some(m) => Err(Error::invalid(
                    "crane.hook_mass",
                    approx(m),
                    "is read only with crane.rigging_length (the double pendulum); without it \
                     the crane is a single pendulum and has no hook mass (kg)",
                )),
                None => Ok(()),
            };
        };
        for (key, value) in [
            ("crane.hook_mass", c.hook_mass),
            ("crane.payload_mass", c.payload_mass),
        ] {
            if value.is_none() {
                return Err(Error::invalid(
                    "crane.rigging_length",
                    approx(rigging),
                    format!("needs {key} too: the double pendulum needs both masses (kg)"),
                ));
            }
        }
        match self.planner.model {
            SwingModel::Nonlinear => Err(Error::invalid(
                "planner.model",
                "\"nonlinear\"",
                "is not supported with crane.rigging_length (the double pendulum) yet: it plans \
                 on the linearized model",
            )),
            SwingModel::Linear => Ok(()),
        }
    }

    /// Hoist moves in time order, not overlapping; what hoisting does not support yet is
    /// refused, not ignored.
    fn validate_hoist(&self) -> Result<(), Error> {
        if let Some(clock) = self.hoist_clock {
            let on_it = self.rope_profile().initial_length();
            let (time, length) = (clock.time, self.crane.rope_length);
            if !(time.is_finite() && time >= 0.0) || (on_it - length).abs() > 1e-9 * length {
                return Err(Error::invalid_option(
                    "Problem::hoist_clock",
                    format!("{} s", approx(time)),
                    format!(
                        "must be a time >= 0 at which the hoist moves' rope is \
                         crane.rope_length = {} m (it is {} m)",
                        approx(length),
                        approx(on_it)
                    ),
                ));
            }
        }
        let mut length = self
            .hoist_clock
            .map_or(self.crane.rope_length, |c| c.initial_length);
        let mut ends = 0.0;
        for (i, m) in self.hoist.iter().enumerate() {
            if let Some(start) = m.start_time {
                if start < ends {
                    return Err(Error::invalid(
                        &format!("hoist[{}].start_time", i + 1),
                        approx(start),
                        format!(
                            "must be at least {} s, when hoist[{i}] ends: hoist moves are in \
                             time order and do not overlap (s)",
                            approx(ends)
                        ),
                    ));
                }
            }
            ends = m.start_time.unwrap_or(ends) + m.duration(length);
            length = m.rope_length;
        }
        if !self.hoists() {
            return Ok(());
        }
        let unsupported = [(
            "crane.rigging_length",
            self.crane.rigging_length.is_some(),
            self.crane.rigging_length.map(approx).unwrap_or_default(),
        )];
        if let Some((key, _, value)) = unsupported.into_iter().find(|u| u.1) {
            return Err(Error::invalid(
                key,
                value,
                "is not supported with [[hoist]] yet: hoisting plans a single pendulum",
            ));
        }
        // Between samples (which nonlinear plans always hold) the argument needs
        // g T² < 8 (l_min − r T) (`planner::lp::intersample`): the rope moves far less than its
        // length per sample.
        let profile = self.rope_profile();
        let t = self.planner.sample_period;
        let (rate, _) = profile.fastest();
        let room = profile.shortest() - self.crane.gravity * t * t / 8.0;
        let between = self.planner.between_samples || self.planner.model == SwingModel::Nonlinear;
        if between && rate * t >= room {
            let (key, value) = match self.planner.between_samples {
                true => ("planner.between_samples", "true"),
                false => ("planner.model", "\"nonlinear\""),
            };
            return Err(Error::invalid(
                key,
                value,
                format!(
                    "with [[hoist]] needs the rope to move less per sample than the shortest rope \
                     {} m less g T^2/8: hoist speed {} m/s times planner.sample_period = {} s \
                     must stay below {} m",
                    approx(profile.shortest()),
                    approx(rate),
                    approx(t),
                    approx(room),
                ),
            ));
        }
        Ok(())
    }

    /// The range around the nominal length; what robust plans do not support yet is refused,
    /// not ignored.
    fn validate_robust(&self) -> Result<(), Error> {
        let Some(robust) = &self.robust else {
            return Ok(());
        };
        robust.validate(self.crane.rope_length, self.limits.swing_angle)?;
        let unsupported = [
            (
                "crane.rigging_length",
                self.crane.rigging_length.is_some(),
                self.crane.rigging_length.map(approx).unwrap_or_default(),
                "a robust plan holds a single pendulum",
            ),
            (
                "hoist[1].rope_length",
                self.hoists(),
                self.hoist
                    .first()
                    .map(|h| approx(h.rope_length))
                    .unwrap_or_default(),
                "a robust plan holds a rope of constant length",
            ),
            (
                "planner.model",
                self.planner.model == SwingModel::Nonlinear,
                "\"nonlinear\"".to_string(),
                "a robust plan holds on the linearized pendulum",
            ),
        ];
        match unsupported.into_iter().find(|u| u.1) {
            Some((key, _, value, why)) => Err(Error::invalid(
                key,
                value,
                format!("is not supported with [robust] yet: {why}"),
            )),
            None => Ok(()),
        }
    }

    fn validate_start(&self) -> Result<(), Error> {
        let (s, l) = (&self.start, &self.limits);
        within(
            "start.velocity",
            s.velocity,
            "limits.velocity",
            l.velocity,
            "m/s",
        )?;
        within(
            "start.swing_angle",
            s.swing_angle,
            "limits.swing_angle",
            l.swing_angle,
            "rad",
        )?;
        within(
            "start.swing_angle2",
            s.swing_angle2,
            "limits.swing_angle",
            l.swing_angle,
            "rad",
        )?;
        match self.model_kind() {
            ModelKind::Jerk => within(
                "start.acceleration",
                s.acceleration,
                "limits.acceleration",
                l.acceleration,
                "m/s^2",
            ),
            ModelKind::Acceleration if s.acceleration != 0.0 => Err(Error::invalid(
                "start.acceleration",
                approx(s.acceleration),
                "must be 0 unless limits.jerk is set: the acceleration-driven model has no \
                 acceleration state (m/s^2)",
            )),
            ModelKind::Acceleration => Ok(()),
        }
    }

    fn validate_sampling(&self) -> Result<(), Error> {
        let t = self.planner.sample_period;
        let period = 2.0 * std::f64::consts::PI / self.swing_frequency();
        let coarsest = MAX_SAMPLE_PERIOD_FRACTION * period;
        if t > coarsest {
            // Shown rounded down to 4 significant digits, so that the value printed is itself
            // allowed.
            let digits = 3 - coarsest.log10().floor() as i32;
            let scale = 10f64.powi(digits);
            let shown = approx((coarsest * scale).floor() / scale);
            let profile = self.rope_profile();
            let shortest = profile.shortest();
            let rule = match self.crane.rigging_length {
                None if self.robust.is_some() && !self.hoists() => format!(
                    "must be at most a quarter of the pendulum period 2 pi sqrt(l/g) = {} s \
                     of the shortest rope of the range, robust.rope_length_min = {} m, with \
                     crane.gravity = {} m/s^2, i.e. <= {shown} s",
                    significant(period, 4),
                    approx(self.robust.as_ref().map_or(0.0, |r| r.rope_length_min)),
                    approx(self.crane.gravity),
                ),
                None if shortest < self.crane.rope_length => {
                    let i = self
                        .hoist
                        .iter()
                        .position(|m| m.rope_length == shortest)
                        .map_or(0, |i| i + 1);
                    format!(
                        "must be at most a quarter of the pendulum period 2 pi sqrt(l/g) = {} s \
                         of the shortest rope, hoist[{i}].rope_length = {} m, with \
                         crane.gravity = {} m/s^2, i.e. <= {shown} s",
                        significant(period, 4),
                        approx(shortest),
                        approx(self.crane.gravity),
                    )
                }
                Some(rigging) => format!(
                    "must be at most a quarter of the period {} s of the faster swing mode of \
                     the double pendulum with crane.rope_length = {} m, crane.rigging_length = \
                     {} m and crane.gravity = {} m/s^2, i.e. <= {shown} s",
                    significant(period, 4),
                    approx(self.crane.rope_length),
                    approx(rigging),
                    approx(self.crane.gravity),
                ),
                None => format!(
                    "must be at most a quarter of the pendulum period 2 pi sqrt(l/g) = {} s of \
                     crane.rope_length = {} m and crane.gravity = {} m/s^2, i.e. <= {shown} s",
                    significant(period, 4),
                    approx(self.crane.rope_length),
                    approx(self.crane.gravity),
                ),
            };
            return Err(Error::invalid("planner.sample_period", approx(t), rule));
        }
        let samples = self.max_samples();
        if samples > MAX_HORIZON_SAMPLES {
            return Err(Error::invalid(
                "planner.max_duration",
                approx(self.max_duration()),
                format!(
                    "with planner.sample_period = {} s the horizon reaches {samples} samples, \
                     more than the {MAX_HORIZON_SAMPLES} allowed: lower planner.max_duration to \
                     at most {} s or raise planner.sample_period",
                    approx(t),
                    approx(MAX_HORIZON_SAMPLES as f64 * t),
                ),
            ));
        }
        if samples == 0 {
            return Err(Error::invalid(
                "planner.max_duration",
                approx(self.max_duration()),
                format!(
                    "must be at least one sample period (planner.sample_period = {} s)",
                    approx(t)
                ),
            ));
        }
        Ok(())
    }
}

fn within(key: &str, value: f64, limit_key: &str, limit: f64, unit: &str) -> Result<(), Error> {
    if value.abs() <= limit {
        Ok(())
    } else {
        let limit = approx(limit);
        Err(Error::invalid(
            key,
            approx(value),
            format!(
                "the start already breaks {limit_key} = {limit}: |{key}| must be <= {limit} ({unit})"
            ),
        ))
    }
}

/// The paper's simulation case (sec. V-A, T = 0.02 s), for unit tests.
#[cfg(test)]
pub(crate) fn paper_simulation() -> Problem {
    Problem::new(Crane::new(1.2, 9.8), 10.0, Limits::new(0.1, 2.0, 1.0), 0.02)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_case_is_valid() {
        assert!(paper_simulation().validate().is_ok());
    }

    #[test]
    fn a_start_outside_the_limits_names_both_keys() {
        let mut p = paper_simulation();
        p.start.swing_angle = -0.2;
        let msg = p.validate().unwrap_err().to_string();
        assert!(msg.starts_with("start.swing_angle = -0.2:"), "{msg}");
        assert!(msg.contains("limits.swing_angle = 0.1"), "{msg}");
    }

    #[test]
    fn a_coarse_sample_period_is_refused() {
        let mut p = paper_simulation();
        p.planner.sample_period = 0.6; // quarter period is 0.5494 s
        let msg = p.validate().unwrap_err().to_string();
        assert!(msg.contains("quarter of the pendulum period"), "{msg}");
        assert!(msg.ends_with("= 2.199 s of crane.rope_length = 1.2 m and crane.gravity = 9.8 m/s^2, i.e. <= 0.5496 s"), "{msg}");
    }

    #[test]
    fn a_tiny_rope_names_the_rope_and_a_bound_that_is_not_zero() {
        let mut p = paper_simulation();
        p.crane.rope_length = 1e-6;
        let msg = p.validate().unwrap_err().to_string();
        assert!(msg.contains("crane.rope_length = 1e-6 m"), "{msg}");
        assert!(msg.ends_with("= 0.002007 s of crane.rope_length = 1e-6 m and crane.gravity = 9.8 m/s^2, i.e. <= 0.0005017 s"), "{msg}");
        p.crane.rope_length = 1e-7;
        let msg = p.validate().unwrap_err().to_string();
        assert!(
            msg.starts_with("crane.rope_length = 1e-7: must be at least 1e-6 (m)"),
            "{msg}"
        );
    }

    #[test]
    fn every_value_out_of_range_is_refused_by_its_key() {
        let mut p = paper_simulation();
        p.target.position = Some(5e6);
        let msg = p.validate().unwrap_err().to_string();
        assert_eq!(
            msg,
            "target.position = 5000000: must be at most 1e6 in magnitude (m)"
        );
        let mut p = paper_simulation();
        p.limits.velocity = 1e300;
        let msg = p.validate().unwrap_err().to_string();
        assert!(
            msg.starts_with("limits.velocity = 1e300: must be at most"),
            "{msg}"
        );
        let mut p = paper_simulation();
        p.start.swing_rate = f64::NAN;
        let msg = p.validate().unwrap_err().to_string();
        assert!(
            msg.starts_with("start.swing_rate = NaN: must be a finite number"),
            "{msg}"
        );
    }

    #[test]
    fn a_double_pendulum_needs_both_masses_and_refuses_what_it_cannot_plan_yet() {
        let double = || {
            let mut p = paper_simulation();
            p.crane = Crane::double(5.0, 1.5, 1.0, 4.0, 9.81);
            p.planner.sample_period = 0.05;
            p
        };
        assert!(double().validate().is_ok());
        let mut p = double();
        p.crane.hook_mass = None;
        assert_eq!(
            p.validate().unwrap_err().to_string(),
            "crane.rigging_length = 1.5: needs crane.hook_mass too: the double pendulum needs \
             both masses (kg)"
        );
        let mut p = paper_simulation();
        p.crane.hook_mass = Some(1.0);
        let msg = p.validate().unwrap_err().to_string();
        assert!(
            msg.starts_with("crane.hook_mass = 1: is read only with crane.rigging_length"),
            "{msg}"
        );
        // A payload mass alone is the simulation's, as before.
        let mut p = paper_simulation();
        p.crane.payload_mass = Some(1.0);
        assert!(p.validate().is_ok());
        // Both blocks may start swinging, each angle within the limit; a single pendulum
        // has no payload block.
        let mut p = double();
        (
            p.start.swing_angle,
            p.start.swing_angle2,
            p.start.swing_rate2,
        ) = (0.01, -0.02, 0.1);
        assert!(p.validate().is_ok());
        p.start.swing_angle2 = 0.2;
        let msg = p.validate().unwrap_err().to_string();
        assert!(
            msg.starts_with(
                "start.swing_angle2 = 0.2: the start already breaks limits.swing_angle"
            ),
            "{msg}"
        );
        let mut p = paper_simulation();
        p.start.swing_rate2 = 0.1;
        let msg = p.validate().unwrap_err().to_string();
        assert!(
            msg.starts_with("start.swing_rate2 = 0.1: is read only with crane.rigging_length"),
            "{msg}"
        );
        // Limits between samples are supported.
        let mut p = double();
        p.planner.between_samples = true;
        assert!(p.validate().is_ok());
        let mut p = double();
        p.planner.model = SwingModel::Nonlinear;
        let msg = p.validate().unwrap_err().to_string();
        assert!(
            msg.starts_with("planner.model = \"nonlinear\": is not supported"),
            "{msg}"
        );
    }

    #[test]
    fn the_sample_period_is_held_to_the_fastest_mode_of_the_double_pendulum() {
        // l1 = 5 m, l2 = 1.5 m, 1 kg and 4 kg: the fast mode swings at 6.399 rad/s, a quarter
        // period of 0.2455 s, where the rope alone (1.401 rad/s) would allow 1.121 s.
        let mut p = paper_simulation();
        p.crane = Crane::double(5.0, 1.5, 1.0, 4.0, 9.81);
        assert!(
            (p.swing_frequency() - 6.3987).abs() < 1e-4,
            "{}",
            p.swing_frequency()
        );
        p.planner.sample_period = 0.25;
        let msg = p.validate().unwrap_err().to_string();
        assert!(msg.contains("quarter of the period 0.982 s of the faster swing mode of the double pendulum with crane.rope_length = 5 m, crane.rigging_length = 1.5 m"), "{msg}");
        p.planner.sample_period = 0.24;
        assert!(p.validate().is_ok());
    }

    #[test]
    fn a_horizon_too_long_is_refused() {
        let mut p = paper_simulation();
        p.planner.sample_period = 0.001;
        p.planner.max_duration = Some(600.0);
        let msg = p.validate().unwrap_err().to_string();
        assert!(msg.contains("600000 samples"), "{msg}");
        // The default cap shrinks to fit.
        p.planner.max_duration = None;
        assert!(p.validate().is_ok());
        assert_eq!(p.max_samples(), MAX_HORIZON_SAMPLES);
    }
}
