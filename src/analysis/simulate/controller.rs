//! How the trolley is driven: open loop, or a force from a PD loop with a computed-torque
//! feedforward (the structure of the paper's Fig. 2), plus a disturbance force.
//!
//! **PD with feedforward.** With the setpoint `(x_d, v_d, a_d)` of the plan
//! ([`super::reference`]) and the measured state `(x, v, θ, ω)`:
//!
//! ```text
//! F = F_ff + kp (x_d − x) + kd (v_d − v),
//! F_ff = (M + m) a_d + f v + m l (θ''(a_d) cos θ − ω² sin θ),  θ''(a_d) = −(g sin θ + cos θ a_d)/l
//! ```
//!
//! `F_ff` is the force that gives the trolley exactly the planned acceleration in the
//! measured swing state ([`super::dynamics::Plant::force_for`]). Substituting `F` into the
//! model, the tracking error `e = x_d − x` obeys
//! `(M + m sin² θ) e'' + kd e' + kp e = −F_dist`: the PD loop only has to act on what the
//! feedforward cannot know. A constant disturbance therefore leaves the steady error
//! `x − x_d = F_dist / kp` (the loop has no integral action).
//!
//! **Default gains** ([`default_gains`]), when the problem has no `[controller]`: the loop is
//! made critically damped for the total mass at a bandwidth `ωc` of
//! [`DEFAULT_BANDWIDTH_RATIO`] times the pendulum frequency `w = √(g/l)`:
//! `kp = (M + m) ωc²`, `kd = 2 (M + m) ωc`.
//!
//! **Disturbance** ([`DisturbanceForce`]): on the trolley `F_dist = force` on
//! `[time, time + duration)` for an impulse, on `[time, ∞)` for a step, 0 otherwise; on the
//! payload, horizontally, `F_p = force` on `[time, time + duration)` for a gust, and the
//! seeded random force of [`super::wind`] there for the wind.

use super::dynamics::Plant;
use super::reference::Setpoint;
use super::setup::{ControllerGains, Disturbance, DisturbanceKind};
use super::wind::Wind;
use crate::error::Error;
use serde::Serialize;

/// Default closed-loop bandwidth as a multiple of the pendulum frequency `√(g/l)`.
pub const DEFAULT_BANDWIDTH_RATIO: f64 = 5.0;

/// How the trolley follows the plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum ControllerKind {
    /// The trolley moves exactly as planned (`x'' = a_d(t)`); only the swing is integrated.
    #[default]
    OpenLoop,
    /// A force-driven trolley under PD control with computed-torque feedforward.
    Pd,
    /// The PD-driven trolley of [`ControllerKind::Pd`] tracking a plan made again from the
    /// measured state every replanning period ([`crate::planner::replan::Replanner`]).
    Replan,
}

impl ControllerKind {
    /// The name used in reports: `open-loop`, `pd` or `replan`.
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::OpenLoop => "open-loop",
            ControllerKind::Pd => "pd",
            ControllerKind::Replan => "replan",
        }
    }
}

/// Where the gains came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum GainSource {
    /// `[controller]` in the problem.
    Problem,
    /// [`default_gains`].
    Default,
}

/// The gains a PD simulation used.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Gains {
    /// Proportional gain (N/m).
    pub kp: f64,
    /// Derivative gain (N·s/m).
    pub kd: f64,
    /// `problem` or `default`.
    pub source: GainSource,
}

/// `kp = (M + m) ωc²`, `kd = 2 (M + m) ωc` with `ωc = DEFAULT_BANDWIDTH_RATIO √(g/l)`.
pub fn default_gains(plant: &Plant) -> ControllerGains {
    let mass = plant.trolley_mass + plant.payload_mass;
    let wc = DEFAULT_BANDWIDTH_RATIO * (plant.gravity / plant.rope_length).sqrt();
    ControllerGains {
        kp: mass * wc * wc,
        kd: 2.0 * mass * wc,
    }
}

/// The given gains, or the defaults for `plant`.
pub fn gains(plant: &Plant, given: Option<ControllerGains>) -> Gains {
    match given {
        Some(g) => Gains {
            kp: g.kp,
            kd: g.kd,
            source: GainSource::Problem,
        },
        None => {
            let g = default_gains(plant);
            Gains {
                kp: g.kp,
                kd: g.kd,
                source: GainSource::Default,
            }
        }
    }
}

/// A bound (1/s) on the fastest rate of the tracking-error loop
/// `M_eff e'' + kd e' + kp e = 0` with `M_eff ≥ M`: its roots have magnitude at most
/// `kd/M + √(kp/M)`. The integrator's step is chosen from it.
pub fn loop_rate(plant: &Plant, gains: &Gains) -> f64 {
    let mass = plant.least_effective_mass();
    gains.kd / mass + (gains.kp / mass).sqrt()
}

/// PD tracking of the plan with computed-torque feedforward.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pd {
    /// The plant the feedforward is computed for (the simulated one).
    pub plant: Plant,
    /// The gains.
    pub gains: Gains,
}

impl Pd {
    /// The controller's force (N) in the state `(x, v, θ, ω)` for the setpoint `sp`.
    pub fn force(&self, sp: &Setpoint, x: f64, v: f64, theta: f64, omega: f64) -> f64 {
        let feedforward = self.plant.force_for(sp.a, v, theta, omega);
        feedforward + self.gains.kp * (sp.x - x) + self.gains.kd * (sp.v - v)
    }
}

/// The disturbance forces at one instant (N): on the trolley and, horizontal, on the payload.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Push {
    /// On the trolley.
    pub trolley: f64,
    /// On the payload, horizontal.
    pub payload: f64,
}

/// The disturbance force over time.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DisturbanceForce {
    disturbance: Option<Disturbance>,
    /// The wind's cells, drawn once, for `kind = "wind"`.
    wind: Option<Wind>,
}

impl DisturbanceForce {
    /// The force of `disturbance` (none: no force). Errors for a wind of too many cells
    /// ([`Wind::draw`]).
    pub fn new(disturbance: Option<Disturbance>) -> Result<Self, Error> {
        let wind = match disturbance {
            Some(d) if d.kind == DisturbanceKind::Wind => Some(Wind::draw(&d)?),
            _ => None,
        };
        Ok(DisturbanceForce { disturbance, wind })
    }

    /// The disturbance, if any.
    pub fn disturbance(&self) -> Option<Disturbance> {
        self.disturbance
    }

    /// Whether the force acts on the payload.
    pub fn on_payload(&self) -> bool {
        self.disturbance
            .is_some_and(|d| matches!(d.kind, DisturbanceKind::Gust | DisturbanceKind::Wind))
    }

    /// Whether `t` is within the pulse of `d`.
    fn within(d: &Disturbance, t: f64) -> bool {
        t >= d.time && t < d.time + d.duration
    }

    /// `F_dist(t)` (N) on the trolley, the value just after `t`.
    pub fn at(&self, t: f64) -> f64 {
        match self.disturbance {
            Some(d) if d.kind == DisturbanceKind::Step && t >= d.time => d.force,
            Some(d) if d.kind == DisturbanceKind::Impulse && Self::within(&d, t) => d.force,
            _ => 0.0,
        }
    }

    /// `F_p(t)` (N) on the payload, horizontal, the value just after `t`.
    pub fn payload_at(&self, t: f64) -> f64 {
        match (&self.disturbance, &self.wind) {
            (_, Some(wind)) => wind.at(t),
            (Some(d), None) if d.kind == DisturbanceKind::Gust && Self::within(d, t) => d.force,
            _ => 0.0,
        }
    }

    /// Both forces just after `t`.
    pub fn push_at(&self, t: f64) -> Push {
        Push {
            trolley: self.at(t),
            payload: self.payload_at(t),
        }
    }

    /// The instants where the force jumps, in increasing order.
    pub fn switches(&self) -> Vec<f64> {
        match (&self.disturbance, &self.wind) {
            (_, Some(wind)) => wind.switches().collect(),
            (Some(d), None) if d.kind == DisturbanceKind::Step => vec![d.time],
            (Some(d), None) => vec![d.time, d.time + d.duration],
            (None, _) => Vec::new(),
        }
    }

    /// The last instant the force changes (0 without a disturbance).
    pub fn last_switch(&self) -> f64 {
        self.switches().into_iter().fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::simulate::setup::Masses;
    use crate::problem::{Crane, SwingModel};

    fn plant(l: f64, g: f64) -> Plant {
        Plant::of(&Crane::new(l, g), &Masses::default(), SwingModel::Nonlinear)
    }

    #[test]
    fn default_gains_are_critically_damped_for_the_total_mass() {
        let plant = plant(0.75, 9.8);
        let g = default_gains(&plant);
        let mass = plant.trolley_mass + plant.payload_mass;
        let wc = (g.kp / mass).sqrt();
        assert!((wc - 5.0 * (9.8f64 / 0.75).sqrt()).abs() < 1e-12);
        let zeta = g.kd / (2.0 * (g.kp * mass).sqrt());
        assert!((zeta - 1.0).abs() < 1e-12);
    }

    #[test]
    fn with_no_error_the_force_is_the_feedforward() {
        let plant = plant(1.2, 9.8);
        let pd = Pd {
            plant,
            gains: gains(&plant, None),
        };
        let sp = Setpoint {
            x: 1.0,
            v: 0.5,
            a: 0.3,
        };
        let f = pd.force(&sp, 1.0, 0.5, 0.05, -0.2);
        let (xa, _) = pd.plant.accelerations(0.5, 0.05, -0.2, f);
        assert!((xa - 0.3).abs() < 1e-12);
        // A position error of 1 cm adds kp · 0.01.
        let f2 = pd.force(&sp, 0.99, 0.5, 0.05, -0.2);
        assert!((f2 - f - 0.01 * pd.gains.kp).abs() < 1e-9);
    }

    #[test]
    fn an_impulse_is_on_for_its_duration_and_a_step_stays() {
        let mut d = Disturbance::new(DisturbanceKind::Impulse, 1.0, 3.0, 0.5);
        let f = DisturbanceForce::new(Some(d)).unwrap();
        assert_eq!(
            [f.at(0.99), f.at(1.0), f.at(1.49), f.at(1.5)],
            [0.0, 3.0, 3.0, 0.0]
        );
        assert_eq!(f.switches(), vec![1.0, 1.5]);
        d.kind = DisturbanceKind::Step;
        let f = DisturbanceForce::new(Some(d)).unwrap();
        assert_eq!([f.at(0.99), f.at(1.0), f.at(100.0)], [0.0, 3.0, 3.0]);
        assert_eq!(f.last_switch(), 1.0);
        assert_eq!(f.payload_at(1.2), 0.0);
        d.kind = DisturbanceKind::Gust;
        let f = DisturbanceForce::new(Some(d)).unwrap();
        assert_eq!(
            [f.at(1.2), f.payload_at(1.2), f.payload_at(1.5)],
            [0.0, 3.0, 0.0]
        );
        assert!(f.on_payload());
    }
}
