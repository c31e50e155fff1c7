//! What only closed-loop simulation reads: the trolley's and payload's masses, the friction on
//! the rail, the PD gains, a disturbance force and the errors of the measured swing. The
//! problem file holds them as `crane.trolley_mass`, `crane.payload_mass`, `crane.friction`,
//! `[controller]`, `[disturbance]` and `[noise]` ([`crate::schema`]); the planner never reads
//! them.
//!
//! The mass defaults model a laboratory testbed of the paper's size (sec. V-B).

use crate::error::Error;
use crate::schema::{
    self, DEFAULT_FRICTION, DEFAULT_PAYLOAD_MASS, DEFAULT_PULSE, DEFAULT_TROLLEY_MASS,
};
use serde::{Deserialize, Serialize};

/// The simulation setup of a problem.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[non_exhaustive]
pub struct Setup {
    /// Masses and friction (file keys in `[crane]`).
    #[serde(rename = "crane", default)]
    pub masses: Masses,
    /// PD gains; `None`: [`super::controller::default_gains`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<ControllerGains>,
    /// A force the plan does not know about.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub disturbance: Option<Disturbance>,
    /// Errors of the measured swing, which a replanning controller plans from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise: Option<Noise>,
}

/// Gaussian errors of the measured swing, drawn every sample from a seeded generator.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Noise {
    /// Standard deviation of the angle's error (rad), ≥ 0.
    pub swing_angle: f64,
    /// Standard deviation of the rate's error (rad/s), ≥ 0.
    pub swing_rate: f64,
    /// The generator's seed, a whole number from 0 to 1e6: the same seed gives the same
    /// errors.
    pub seed: f64,
}

impl Setup {
    /// Checks every value against its range ([`crate::schema`]).
    pub fn validate(&self) -> Result<(), Error> {
        schema::check_serialized(self)?;
        if let Some(d) = &self.disturbance {
            d.validate()?;
        }
        whole_seed("noise.seed", self.noise.map(|n| n.seed))
    }
}

/// The masses and friction of the force-driven trolley.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Masses {
    /// Trolley mass `M` (kg), > 0.
    pub trolley_mass: f64,
    /// Payload mass `m` (kg), > 0.
    pub payload_mass: f64,
    /// Viscous friction coefficient of the trolley (N·s/m), ≥ 0.
    pub friction: f64,
}

impl Default for Masses {
    fn default() -> Self {
        Masses {
            trolley_mass: DEFAULT_TROLLEY_MASS,
            payload_mass: DEFAULT_PAYLOAD_MASS,
            friction: DEFAULT_FRICTION,
        }
    }
}

/// PD gains of the trolley's force controller in closed-loop simulation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ControllerGains {
    /// Proportional gain on the position error (N/m), > 0.
    pub kp: f64,
    /// Derivative gain on the velocity error (N·s/m), > 0.
    pub kd: f64,
}

/// A force on the trolley that the plan does not know about, for closed-loop simulation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Disturbance {
    /// `impulse` (a short pulse on the trolley), `step` (a constant force on the trolley from
    /// `time` on), `gust` (a pulse on the payload, horizontal: where wind acts) or `wind` (a
    /// seeded random force on the payload, [`super::wind`]).
    pub kind: DisturbanceKind,
    /// When it starts (s), ≥ 0.
    pub time: f64,
    /// Its force (N).
    pub force: f64,
    /// Length of an impulse's or a gust's pulse, or how long the wind blows (s), > 0;
    /// ignored for a step.
    #[serde(default = "default_pulse")]
    pub duration: f64,
    /// Wind only: the standard deviation of the force's turbulent part about `force` (N),
    /// ≥ 0; `None`: 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub turbulence: Option<f64>,
    /// Wind only: the turbulence's correlation time (s), > 0; `None`:
    /// [`schema::DEFAULT_CORRELATION_TIME`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub correlation_time: Option<f64>,
    /// Wind only: the seed of the turbulence's generator, a whole number from 0 to 1e6; the
    /// same seed gives the same wind. `None`: 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<f64>,
}

impl Disturbance {
    /// A disturbance of `kind` with `force` from `time` on, for `duration` (the wind's keys
    /// unset).
    pub fn new(kind: DisturbanceKind, time: f64, force: f64, duration: f64) -> Self {
        Disturbance {
            kind,
            time,
            force,
            duration,
            turbulence: None,
            correlation_time: None,
            seed: None,
        }
    }

    /// Checks what the schema's ranges cannot: the wind's keys only with the wind, a whole
    /// seed.
    fn validate(&self) -> Result<(), Error> {
        let wind_keys = [
            ("disturbance.turbulence", self.turbulence),
            ("disturbance.correlation_time", self.correlation_time),
            ("disturbance.seed", self.seed),
        ];
        if self.kind != DisturbanceKind::Wind {
            if let Some((key, Some(value))) = wind_keys.iter().find(|(_, v)| v.is_some()) {
                return Err(Error::invalid(
                    key,
                    crate::numbers::approx(*value),
                    "is a key of the wind only: kind = \"wind\"",
                ));
            }
        }
        whole_seed("disturbance.seed", self.seed)
    }
}

/// A seed must be a whole number (its range, 0 to 1e6, is the schema's).
fn whole_seed(key: &str, seed: Option<f64>) -> Result<(), Error> {
    match seed {
        Some(s) if s.fract() != 0.0 => Err(Error::invalid(
            key,
            crate::numbers::approx(s),
            "must be a whole number from 0 to 1e6",
        )),
        _ => Ok(()),
    }
}

fn default_pulse() -> f64 {
    DEFAULT_PULSE
}

/// The shape of a [`Disturbance`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum DisturbanceKind {
    /// `force` for `duration` seconds.
    Impulse,
    /// `force` from `time` on.
    Step,
    /// `force` on the payload, horizontally, for `duration` seconds.
    Gust,
    /// `force` plus seeded turbulence on the payload, horizontally, for `duration` seconds.
    Wind,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_value_is_range_checked_by_its_file_key() {
        let mut setup = Setup::default();
        assert!(setup.validate().is_ok());
        setup.controller = Some(ControllerGains { kp: 1e-7, kd: 1.0 });
        let msg = setup.validate().unwrap_err().to_string();
        assert_eq!(msg, "controller.kp = 1e-7: must be at least 1e-6 (N/m)");
        setup.controller = None;
        setup.disturbance = Some(Disturbance::new(
            DisturbanceKind::Step,
            1.0,
            1e7,
            DEFAULT_PULSE,
        ));
        let msg = setup.validate().unwrap_err().to_string();
        assert_eq!(
            msg,
            "disturbance.force = 10000000: must be at most 1e6 in magnitude (N)"
        );
        let mut impulse = Disturbance::new(DisturbanceKind::Impulse, 1.0, 2.0, 0.1);
        impulse.turbulence = Some(0.2);
        setup.disturbance = Some(impulse);
        let msg = setup.validate().unwrap_err().to_string();
        assert_eq!(
            msg,
            "disturbance.turbulence = 0.2: is a key of the wind only: kind = \"wind\""
        );
        let mut wind = Disturbance {
            kind: DisturbanceKind::Wind,
            ..impulse
        };
        assert!(Setup {
            disturbance: Some(wind),
            ..setup
        }
        .validate()
        .is_ok());
        wind.seed = Some(1.5);
        let msg = Setup {
            disturbance: Some(wind),
            ..setup
        }
        .validate()
        .unwrap_err();
        assert_eq!(
            msg.to_string(),
            "disturbance.seed = 1.5: must be a whole number from 0 to 1e6"
        );
        setup.disturbance = None;
        setup.masses.friction = -1.0;
        let msg = setup.validate().unwrap_err().to_string();
        assert_eq!(msg, "crane.friction = -1: must be >= 0 (N s/m)");
    }
}
