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
        match self.noise {
            Some(n) if n.seed.fract() != 0.0 => Err(Error::invalid(
                "noise.seed",
                crate::numbers::approx(n.seed),
                "must be a whole number from 0 to 1e6",
            )),
            _ => Ok(()),
        }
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
    /// `time` on) or `gust` (a pulse on the payload, horizontal: where wind acts).
    pub kind: DisturbanceKind,
    /// When it starts (s), ≥ 0.
    pub time: f64,
    /// Its force (N).
    pub force: f64,
    /// Length of an impulse's or a gust's pulse (s), > 0; ignored for a step.
    #[serde(default = "default_pulse")]
    pub duration: f64,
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
        setup.disturbance = Some(Disturbance {
            kind: DisturbanceKind::Step,
            time: 1.0,
            force: 1e7,
            duration: DEFAULT_PULSE,
        });
        let msg = setup.validate().unwrap_err().to_string();
        assert_eq!(
            msg,
            "disturbance.force = 10000000: must be at most 1e6 in magnitude (N)"
        );
        setup.disturbance = None;
        setup.masses.friction = -1.0;
        let msg = setup.validate().unwrap_err().to_string();
        assert_eq!(msg, "crane.friction = -1: must be >= 0 (N s/m)");
    }
}
