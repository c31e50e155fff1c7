//! The planning problem: crane, start state, target, limits and planner settings.
//!
//! Field names match the keys of the problem file (see the README). Units are SI, angles in
//! radians. [`Problem::validate`] enforces every rule the planner relies on and names the key,
//! the value and the rule when one is broken.

use crate::crane::model::ModelKind;
use crate::error::Error;
use serde::{Deserialize, Serialize};

/// Largest magnitude accepted for any value, in its SI unit (m, m/s, rad, s, ...). Cranes
/// live far inside it; beyond it the LP's scaling would lose accuracy.
pub const MAX_MAGNITUDE: f64 = 1e6;
/// Smallest rope length, gravity, limit, sample period and cap accepted, in SI units.
pub const MIN_POSITIVE: f64 = 1e-6;
/// Default gravity (m/s²) when `crane.gravity` is absent.
pub const DEFAULT_GRAVITY: f64 = 9.81;
/// Default cap on the arrival time searched, `planner.max_duration` (s).
pub const DEFAULT_MAX_DURATION: f64 = 600.0;
/// Largest horizon (samples) the planner may be asked to consider:
/// `max_duration / sample_period` must not exceed it. At this size one LP has about a million
/// variables and takes seconds; beyond it, raise the sample period or lower the cap.
pub const MAX_HORIZON_SAMPLES: usize = 200_000;
/// The sample period may be at most this fraction of the pendulum's period `2π √(l/g)`.
/// Coarser sampling loses the swing between samples (and at half a period the swing becomes
/// uncontrollable from the sampled input).
pub const MAX_SAMPLE_PERIOD_FRACTION: f64 = 0.25;

/// Default trolley mass `M` (kg), used only by closed-loop simulation.
pub const DEFAULT_TROLLEY_MASS: f64 = 7.0;
/// Default payload mass `m` (kg), used only by closed-loop simulation.
pub const DEFAULT_PAYLOAD_MASS: f64 = 1.0;
/// Default viscous friction of the trolley on its rail (N·s/m), closed-loop simulation only.
pub const DEFAULT_FRICTION: f64 = 5.0;

/// Crane geometry and, for closed-loop simulation, its masses and friction. The mass defaults
/// model a laboratory testbed of the paper's size (sec. V-B); planning never uses them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Crane {
    /// Rope length `l` (m), > 0.
    pub rope_length: f64,
    /// Gravity `g` (m/s²), > 0.
    #[serde(default = "default_gravity")]
    pub gravity: f64,
    /// Trolley mass `M` (kg), > 0.
    #[serde(default = "default_trolley_mass")]
    pub trolley_mass: f64,
    /// Payload mass `m` (kg), > 0.
    #[serde(default = "default_payload_mass")]
    pub payload_mass: f64,
    /// Viscous friction coefficient of the trolley (N·s/m), ≥ 0.
    #[serde(default = "default_friction")]
    pub friction: f64,
}

fn default_gravity() -> f64 {
    DEFAULT_GRAVITY
}

fn default_trolley_mass() -> f64 {
    DEFAULT_TROLLEY_MASS
}

fn default_payload_mass() -> f64 {
    DEFAULT_PAYLOAD_MASS
}

fn default_friction() -> f64 {
    DEFAULT_FRICTION
}

impl Crane {
    /// A crane with rope length `l` and gravity `g`, and the default masses and friction.
    pub fn new(rope_length: f64, gravity: f64) -> Self {
        Crane {
            rope_length,
            gravity,
            trolley_mass: DEFAULT_TROLLEY_MASS,
            payload_mass: DEFAULT_PAYLOAD_MASS,
            friction: DEFAULT_FRICTION,
        }
    }
}

/// The initial state `q0`. Every field defaults to 0.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Start {
    /// Trolley position `x0` (m).
    pub position: f64,
    /// Trolley velocity `v0` (m/s).
    pub velocity: f64,
    /// Swing angle `θ0` (rad).
    pub swing_angle: f64,
    /// Swing rate `ω0` (rad/s).
    pub swing_rate: f64,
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
            self.acceleration,
        ]
        .iter()
        .all(|v| *v == 0.0)
    }
}

/// The target: the crane ends at `position` at rest, with no swing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Target {
    /// Target trolley position `x_f` (m).
    pub position: f64,
}

/// Bounds C1-C4 of the paper, eq. (16)-(18) and (44).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// C1: `|θ| ≤ θ_max` (rad), > 0.
    pub swing_angle: f64,
    /// C2: `|v| ≤ v_max` (m/s), > 0.
    pub velocity: f64,
    /// C3: `|a| ≤ a_max` (m/s²), > 0.
    pub acceleration: f64,
    /// C4: `|j| ≤ j_max` (m/s³), > 0. When present the jerk-driven model is used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jerk: Option<f64>,
}

/// Settings of the search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Planner {
    /// Sample period `T` (s), > 0 and at most a quarter of the pendulum period.
    pub sample_period: f64,
    /// Remark 2: never pass the target (`x(k) ≤ x_f` on a move in the positive direction,
    /// `x(k) ≥ x_f` otherwise).
    #[serde(default)]
    pub no_overshoot: bool,
    /// Cap on the arrival time searched (s); beyond it the answer is "no plan".
    #[serde(default = "default_max_duration")]
    pub max_duration: f64,
    /// Keep every limit for all `t`, not only at the samples (nonlinear plans always do).
    #[serde(default)]
    pub between_samples: bool,
    /// The pendulum the plan must hold on: the small-angle model or the nonlinear eq. (1).
    #[serde(default)]
    pub model: SwingModel,
}

/// Which pendulum a plan is made for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SwingModel {
    /// `θ'' + (g/l) θ = −x''/l` (eq. 2).
    #[default]
    Linear,
    /// `l θ'' + cos θ x'' + g sin θ = 0` (eq. 1).
    Nonlinear,
}

/// PD gains of the trolley's force controller in closed-loop simulation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerGains {
    /// Proportional gain on the position error (N/m), > 0.
    pub kp: f64,
    /// Derivative gain on the velocity error (N·s/m), > 0.
    pub kd: f64,
}

/// A force on the trolley that the plan does not know about, for closed-loop simulation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Disturbance {
    /// `impulse` (a short pulse) or `step` (a constant force from `time` on, like wind).
    pub kind: DisturbanceKind,
    /// When it starts (s), ≥ 0.
    pub time: f64,
    /// Its force (N).
    pub force: f64,
    /// Length of an impulse's pulse (s), > 0; ignored for a step.
    #[serde(default = "default_pulse")]
    pub duration: f64,
}

fn default_pulse() -> f64 {
    0.05
}

/// The shape of a [`Disturbance`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DisturbanceKind {
    /// `force` for `duration` seconds.
    Impulse,
    /// `force` from `time` on.
    Step,
}

fn default_max_duration() -> f64 {
    DEFAULT_MAX_DURATION
}

/// A complete planning problem.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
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
    /// PD gains for closed-loop simulation (defaults derived from the masses).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<ControllerGains>,
    /// A disturbance force for closed-loop simulation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub disturbance: Option<Disturbance>,
}

impl Problem {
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

    /// Pendulum natural frequency `w = √(g/l)` (rad/s).
    pub fn swing_frequency(&self) -> f64 {
        (self.crane.gravity / self.crane.rope_length).sqrt()
    }

    /// Largest horizon searched: `floor(max_duration / T)` samples (saturating).
    pub fn max_samples(&self) -> usize {
        let samples = (self.planner.max_duration / self.planner.sample_period) * (1.0 + 1e-12);
        samples.floor().min(usize::MAX as f64) as usize
    }

    /// Direction of the move: +1 when `x_f ≥ x0`, -1 otherwise.
    pub fn direction(&self) -> f64 {
        if self.target.position >= self.start.position {
            1.0
        } else {
            -1.0
        }
    }

    /// Checks every rule on values, ranges and the start state.
    pub fn validate(&self) -> Result<(), Error> {
        self.validate_values()?;
        self.validate_start()?;
        self.validate_sampling()
    }

    fn validate_values(&self) -> Result<(), Error> {
        positive("crane.rope_length", self.crane.rope_length, "m")?;
        positive("crane.gravity", self.crane.gravity, "m/s^2")?;
        positive("crane.trolley_mass", self.crane.trolley_mass, "kg")?;
        positive("crane.payload_mass", self.crane.payload_mass, "kg")?;
        finite("crane.friction", self.crane.friction, "N s/m")?;
        if self.crane.friction < 0.0 {
            return Err(Error::invalid(
                "crane.friction",
                self.crane.friction,
                "must be >= 0 (N s/m)",
            ));
        }
        if let Some(c) = &self.controller {
            positive("controller.kp", c.kp, "N/m")?;
            positive("controller.kd", c.kd, "N s/m")?;
        }
        if let Some(d) = &self.disturbance {
            finite("disturbance.time", d.time, "s")?;
            if d.time < 0.0 {
                return Err(Error::invalid(
                    "disturbance.time",
                    d.time,
                    "must be >= 0 (s)",
                ));
            }
            finite("disturbance.force", d.force, "N")?;
            positive("disturbance.duration", d.duration, "s")?;
        }
        let s = &self.start;
        finite("start.position", s.position, "m")?;
        finite("start.velocity", s.velocity, "m/s")?;
        finite("start.swing_angle", s.swing_angle, "rad")?;
        finite("start.swing_rate", s.swing_rate, "rad/s")?;
        finite("start.acceleration", s.acceleration, "m/s^2")?;
        finite("target.position", self.target.position, "m")?;
        positive("limits.swing_angle", self.limits.swing_angle, "rad")?;
        positive("limits.velocity", self.limits.velocity, "m/s")?;
        positive("limits.acceleration", self.limits.acceleration, "m/s^2")?;
        if let Some(j) = self.limits.jerk {
            positive("limits.jerk", j, "m/s^3")?;
        }
        positive("planner.sample_period", self.planner.sample_period, "s")?;
        positive("planner.max_duration", self.planner.max_duration, "s")?;
        if self.limits.swing_angle >= std::f64::consts::FRAC_PI_2 {
            return Err(Error::invalid(
                "limits.swing_angle",
                self.limits.swing_angle,
                "must be < pi/2 rad (the model is a small-angle linearization)",
            ));
        }
        Ok(())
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
                s.acceleration,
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
            // Shown rounded down, so that the value printed is itself allowed.
            let shown = (coarsest * 1e4).floor() / 1e4;
            return Err(Error::invalid(
                "planner.sample_period",
                t,
                format!(
                    "must be at most a quarter of the pendulum period 2 pi sqrt(l/g) = {period:.4} s, \
                     i.e. <= {shown} s"
                ),
            ));
        }
        let samples = self.max_samples();
        if samples > MAX_HORIZON_SAMPLES {
            return Err(Error::invalid(
                "planner.sample_period",
                t,
                format!(
                    "with planner.max_duration = {} s the horizon reaches {samples} samples, \
                     more than the {MAX_HORIZON_SAMPLES} allowed: raise planner.sample_period or \
                     lower planner.max_duration",
                    self.planner.max_duration
                ),
            ));
        }
        if self.max_samples() == 0 {
            return Err(Error::invalid(
                "planner.max_duration",
                self.planner.max_duration,
                format!("must be at least one sample period ({t} s)"),
            ));
        }
        Ok(())
    }
}

fn finite(key: &str, value: f64, unit: &str) -> Result<(), Error> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            value,
            format!("must be a finite number ({unit})"),
        ))
    }
}

fn positive(key: &str, value: f64, unit: &str) -> Result<(), Error> {
    finite(key, value, unit)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(key, value, format!("must be > 0 ({unit})")))
    }
}

fn within(key: &str, value: f64, limit_key: &str, limit: f64, unit: &str) -> Result<(), Error> {
    if value.abs() <= limit {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            value,
            format!("the start already breaks {limit_key} = {limit}: |{key}| must be <= {limit} ({unit})"),
        ))
    }
}

/// The paper's simulation case (sec. V-A, T = 0.02 s), for unit tests.
#[cfg(test)]
pub(crate) fn paper_simulation() -> Problem {
    Problem {
        crane: Crane::new(1.2, 9.8),
        start: Start::default(),
        target: Target { position: 10.0 },
        limits: Limits {
            swing_angle: 0.1,
            velocity: 2.0,
            acceleration: 1.0,
            jerk: None,
        },
        planner: Planner {
            sample_period: 0.02,
            no_overshoot: false,
            max_duration: 600.0,
            between_samples: false,
            model: SwingModel::Linear,
        },
        controller: None,
        disturbance: None,
    }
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
    }

    #[test]
    fn a_horizon_too_long_is_refused() {
        let mut p = paper_simulation();
        p.planner.sample_period = 0.001;
        let msg = p.validate().unwrap_err().to_string();
        assert!(msg.contains("600000 samples"), "{msg}");
    }
}
