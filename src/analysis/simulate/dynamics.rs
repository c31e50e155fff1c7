//! The crane's equations of motion, as right-hand sides to integrate.
//!
//! State: trolley position `x`, velocity `v = x'`, swing angle `θ` (rad, 0 hanging straight
//! down, with the paper's sign: an acceleration `x'' > 0` drives `θ` negative), swing rate
//! `ω = θ'`. SI units.
//!
//! **Pendulum** (paper eq. 1), for a rope of length `l` under gravity `g`:
//!
//! ```text
//! l θ'' + cos θ x'' + g sin θ = 0      ⇒   θ'' = −(g sin θ + cos θ x'') / l
//! ```
//!
//! **Trolley** of mass `M` carrying a payload of mass `m`, with viscous friction `f` on the
//! rail, pushed by the force `F` (the controller's plus any disturbance):
//!
//! ```text
//! (M + m) x'' + m l (θ'' cos θ − θ'² sin θ) + f x' = F
//! ```
//!
//! The two equations are linear in the accelerations:
//!
//! ```text
//! ⎡ M + m    m l cos θ ⎤ ⎡ x'' ⎤   ⎡ F − f v + m l ω² sin θ ⎤
//! ⎣ cos θ    l         ⎦ ⎣ θ'' ⎦ = ⎣ −g sin θ               ⎦
//! ```
//!
//! with determinant `l (M + m sin² θ) > 0`, solved by Cramer's rule at every evaluation
//! ([`Plant::accelerations`]).
//!
//! **Hoisting**: with the rope length `l(t)` prescribed (the hoist drive holds it), the
//! payload's horizontal acceleration is `x'' + l'' sin θ + 2 l' θ' cos θ + l θ'' cos θ −
//! l θ'² sin θ` and the pendulum is `l θ'' + 2 l' θ' + g sin θ + x'' cos θ = 0`
//! ([`crate::crane::hoisting`] derives it), so the system gains the terms in `l'` and `l''`:
//!
//! ```text
//! ⎡ M + m    m l cos θ ⎤ ⎡ x'' ⎤   ⎡ F − f v + m l ω² sin θ − m l'' sin θ − 2 m l' ω cos θ ⎤
//! ⎣ cos θ    l         ⎦ ⎣ θ'' ⎦ = ⎣ −g sin θ − 2 l' ω                                    ⎦
//! ```
//!
//! with the same determinant; [`Plant::on_rope`] sets `l`, `l'`, `l''` at an instant.
//!
//! **A force on the payload** `F_p`, horizontal (a gust of wind), does the virtual work
//! `F_p δ(x + l sin θ)`: it adds `F_p` to the trolley's row and `F_p cos θ / m` to the
//! pendulum's ([`Plant::accelerations_pushed`]).
//!
//! [`SwingModel::Linear`] substitutes the small-angle pendulum of the planner (eq. 2):
//! `sin θ → θ`, `cos θ → 1`, and the second-order term `θ'² sin θ → 0`. It exists to check the
//! integrator against the planner's exact solution.

use super::setup::Masses;
use crate::problem::{Crane, SwingModel};

/// The pendulum's trigonometric terms under a model: `(sin θ, cos θ, θ'² sin θ)`, or
/// `(θ, 1, 0)` for the small-angle model.
fn terms(model: SwingModel, theta: f64, omega: f64) -> (f64, f64, f64) {
    match model {
        SwingModel::Nonlinear => {
            let (s, c) = theta.sin_cos();
            (s, c, omega * omega * s)
        }
        SwingModel::Linear => (theta, 1.0, 0.0),
    }
}

/// `θ''` of a pendulum whose suspension point (the trolley) accelerates at `trolley_acc`:
/// `θ'' = −(g sin θ + cos θ x'') / l` (eq. 1), or `−(g θ + x'') / l` (eq. 2, linear).
pub fn swing_acceleration(
    model: SwingModel,
    rope_length: f64,
    gravity: f64,
    theta: f64,
    trolley_acc: f64,
) -> f64 {
    hoisted_swing_acceleration(model, (rope_length, 0.0), gravity, theta, 0.0, trolley_acc)
}

/// `θ''` on a rope of length `l` changing at `l'` (`rope = (l, l')`):
/// `θ'' = −(g sin θ + cos θ x'' + 2 l' ω) / l` (module docs), or its small-angle form.
pub fn hoisted_swing_acceleration(
    model: SwingModel,
    (l, rate): (f64, f64),
    gravity: f64,
    theta: f64,
    omega: f64,
    trolley_acc: f64,
) -> f64 {
    let (s, c, _) = terms(model, theta, 0.0);
    -(gravity * s + c * trolley_acc + 2.0 * rate * omega) / l
}

/// Energy of the swing per unit payload mass (J/kg), with the trolley at rest:
/// `E = ½ l² ω² + g l (1 − cos θ)` (nonlinear), or `½ l² ω² + ½ g l θ²` (linear). Written
/// with `1 − cos θ = 2 sin²(θ/2)`, which keeps its digits for small angles.
pub fn swing_energy(
    model: SwingModel,
    rope_length: f64,
    gravity: f64,
    theta: f64,
    omega: f64,
) -> f64 {
    let kinetic = 0.5 * rope_length * rope_length * omega * omega;
    let potential = match model {
        SwingModel::Nonlinear => 2.0 * gravity * rope_length * (0.5 * theta).sin().powi(2),
        SwingModel::Linear => 0.5 * gravity * rope_length * theta * theta,
    };
    kinetic + potential
}

/// Amplitude (rad) of the free swing through the state `(θ, ω)`: the angle at which all of
/// the swing's energy [`swing_energy`] is potential, i.e. where it turns (`ω = 0`).
///
/// Nonlinear: `g l (1 − cos θ_amp) = E`, so `θ_amp = acos(1 − E/(g l))`. Computed as
/// `2 sin²(θ_amp/2) = E/(g l) = 2 sin²(θ/2) + l ω²/(2g)`, that is
/// `θ_amp = 2 asin √(sin²(θ/2) + l ω²/(4g))`, which loses no digits to `1 − cos`. An energy
/// that carries the payload over the top (`E ≥ 2 g l`) gives π.
///
/// Linear: `θ_amp = √(θ² + l ω²/g)`, the amplitude of `θ'' + (g/l) θ = 0`.
pub fn swing_amplitude(
    model: SwingModel,
    rope_length: f64,
    gravity: f64,
    theta: f64,
    omega: f64,
) -> f64 {
    let ratio = rope_length * omega * omega / gravity;
    match model {
        SwingModel::Nonlinear => {
            let half = ((0.5 * theta).sin().powi(2) + 0.25 * ratio).sqrt();
            2.0 * half.min(1.0).asin()
        }
        SwingModel::Linear => (theta * theta + ratio).sqrt(),
    }
}

/// The trolley and its payload: masses, friction and rope, for the force-driven model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plant {
    /// Trolley mass `M` (kg).
    pub trolley_mass: f64,
    /// Payload mass `m` (kg).
    pub payload_mass: f64,
    /// Viscous friction `f` (N·s/m).
    pub friction: f64,
    /// Rope length `l` (m).
    pub rope_length: f64,
    /// The rope's rate `l'` (m/s): 0 unless hoisting ([`Plant::on_rope`]).
    pub rope_rate: f64,
    /// The rope's acceleration `l''` (m/s²): 0 unless hoisting.
    pub rope_acceleration: f64,
    /// Gravity `g` (m/s²).
    pub gravity: f64,
    /// Which pendulum.
    pub model: SwingModel,
}

impl Plant {
    /// The plant of a problem's crane with the simulation's masses and friction.
    pub fn of(crane: &Crane, masses: &Masses, model: SwingModel) -> Self {
        Plant {
            trolley_mass: masses.trolley_mass,
            payload_mass: masses.payload_mass,
            friction: masses.friction,
            rope_length: crane.rope_length,
            rope_rate: 0.0,
            rope_acceleration: 0.0,
            gravity: crane.gravity,
            model,
        }
    }

    /// The same plant at an instant where the rope has length `l`, rate `l'` and acceleration
    /// `l''` (`rope = (l, l', l'')`, as [`crate::problem::RopeProfile::at`] gives them).
    pub fn on_rope(self, (length, rate, acceleration): (f64, f64, f64)) -> Self {
        Plant {
            rope_length: length,
            rope_rate: rate,
            rope_acceleration: acceleration,
            ..self
        }
    }

    /// `(x'', θ'')` under the force `force` (N) in the state `(v, θ, ω)`: the solution of the
    /// 2×2 system in the module's documentation, by Cramer's rule.
    pub fn accelerations(&self, v: f64, theta: f64, omega: f64, force: f64) -> (f64, f64) {
        self.accelerations_pushed(v, theta, omega, force, 0.0)
    }

    /// [`Plant::accelerations`] with the force `payload_force` (N) on the payload too,
    /// horizontal (module docs).
    pub fn accelerations_pushed(
        &self,
        v: f64,
        theta: f64,
        omega: f64,
        force: f64,
        payload_force: f64,
    ) -> (f64, f64) {
        let (big_m, m, l, g) = (
            self.trolley_mass,
            self.payload_mass,
            self.rope_length,
            self.gravity,
        );
        let (s, c, centripetal) = terms(self.model, theta, omega);
        let (rate, rope_acc) = (self.rope_rate, self.rope_acceleration);
        // [[a11, a12], [a21, a22]] [x'', θ''] = [b1, b2]
        let (a11, a12, a21, a22) = (big_m + m, m * l * c, c, l);
        let b1 = force + payload_force - self.friction * v + m * l * centripetal
            - m * rope_acc * s
            - 2.0 * m * rate * omega * c;
        let b2 = -g * s - 2.0 * rate * omega + payload_force * c / m;
        let det = a11 * a22 - a12 * a21;
        ((b1 * a22 - a12 * b2) / det, (a11 * b2 - a21 * b1) / det)
    }

    /// The force (N) that gives the trolley the acceleration `acc` in the state `(v, θ, ω)`:
    /// the first row of the system solved for `F` with `x'' = acc` and the pendulum's
    /// `θ''(acc) = −(g sin θ + cos θ acc + 2 l' ω)/l`:
    /// `F = (M + m) acc + f v + m l (θ''(acc) cos θ − ω² sin θ) + m l'' sin θ + 2 m l' ω cos θ`.
    pub fn force_for(&self, acc: f64, v: f64, theta: f64, omega: f64) -> f64 {
        let (m, l, rate) = (self.payload_mass, self.rope_length, self.rope_rate);
        let (s, c, centripetal) = terms(self.model, theta, omega);
        let rope = (l, rate);
        let theta_acc =
            hoisted_swing_acceleration(self.model, rope, self.gravity, theta, omega, acc);
        (self.trolley_mass + m) * acc
            + self.friction * v
            + m * l * (theta_acc * c - centripetal)
            + m * self.rope_acceleration * s
            + 2.0 * m * rate * omega * c
    }

    /// The smallest mass the trolley's acceleration answers a force with,
    /// `∂F/∂x'' = M + m sin² θ ≥ M` (kg): the trolley mass `M`.
    pub fn least_effective_mass(&self) -> f64 {
        self.trolley_mass
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plant(model: SwingModel) -> Plant {
        Plant {
            trolley_mass: 7.0,
            payload_mass: 1.5,
            friction: 4.0,
            rope_length: 0.75,
            rope_rate: 0.0,
            rope_acceleration: 0.0,
            gravity: 9.8,
            model,
        }
    }

    #[test]
    fn cramer_matches_the_eliminated_closed_form() {
        // Eliminating θ'': x'' = (F − f v + m l ω² sin θ + m g sin θ cos θ) / (M + m sin² θ).
        let p = plant(SwingModel::Nonlinear);
        for (v, th, om, f) in [
            (0.1, 0.3, -0.7, 12.0),
            (-0.4, -1.1, 2.0, -3.0),
            (0.0, 0.0, 0.0, 1.0),
        ] {
            let (xa, tha) = p.accelerations(v, th, om, f);
            let (s, c) = f64::sin_cos(th);
            let (m, l, g) = (p.payload_mass, p.rope_length, p.gravity);
            let expect = (f - p.friction * v + m * l * om * om * s + m * g * s * c)
                / (p.trolley_mass + m * s * s);
            assert!(
                (xa - expect).abs() < 1e-12 * expect.abs().max(1.0),
                "{xa} {expect}"
            );
            // And the pendulum row holds.
            assert!((l * tha + c * xa + g * s).abs() < 1e-12);
        }
    }

    #[test]
    fn the_feedforward_force_realises_the_acceleration() {
        for model in [SwingModel::Nonlinear, SwingModel::Linear] {
            let p = plant(model);
            for (acc, v, th, om) in [(0.2, 0.05, 0.04, -0.1), (-1.0, 1.5, -0.6, 0.9)] {
                let f = p.force_for(acc, v, th, om);
                let (xa, tha) = p.accelerations(v, th, om, f);
                assert!((xa - acc).abs() < 1e-12, "{model:?}: {xa} vs {acc}");
                let expect = swing_acceleration(model, p.rope_length, p.gravity, th, acc);
                assert!((tha - expect).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn on_a_hoisting_rope_the_force_and_the_accelerations_agree_with_the_payloads_balance() {
        // The payload's horizontal acceleration, written out, satisfies M x'' + m x_p'' = F − f v
        // and the pendulum row holds with its l' term.
        for model in [SwingModel::Nonlinear, SwingModel::Linear] {
            let p = plant(model).on_rope((1.4, -0.5, 0.3));
            let (v, th, om, acc) = (0.4, 0.07, -0.2, 0.6);
            let f = p.force_for(acc, v, th, om);
            let (xa, tha) = p.accelerations(v, th, om, f);
            assert!((xa - acc).abs() < 1e-12, "{model:?}: {xa}");
            let (s, c, cen) = terms(model, th, om);
            let (l, lr, la) = (1.4, -0.5, 0.3);
            let payload = xa + la * s + 2.0 * lr * om * c + l * tha * c - l * cen;
            let balance = p.trolley_mass * xa + p.payload_mass * payload - (f - p.friction * v);
            assert!(balance.abs() < 1e-12, "{model:?}: {balance}");
            assert!((l * tha + 2.0 * lr * om + 9.8 * s + xa * c).abs() < 1e-12);
        }
    }

    #[test]
    fn the_amplitude_is_where_the_energy_is_all_potential() {
        let (l, g) = (1.2, 9.8);
        for model in [SwingModel::Nonlinear, SwingModel::Linear] {
            for (th, om) in [(0.1, 0.0), (0.02, 0.3), (-0.5, -1.2), (1e-4, 1e-4)] {
                let amp = swing_amplitude(model, l, g, th, om);
                let e = swing_energy(model, l, g, th, om);
                let e_amp = swing_energy(model, l, g, amp, 0.0);
                assert!(
                    (e - e_amp).abs() <= 1e-14 * e,
                    "{model:?} {th} {om}: {e} vs {e_amp}"
                );
            }
        }
        // The textbook form acos(1 − E/(g l)) agrees where it has its digits.
        let (th, om) = (0.4_f64, 0.8_f64);
        let e = swing_energy(SwingModel::Nonlinear, l, g, th, om);
        let textbook = (1.0 - e / (g * l)).acos();
        let amp = swing_amplitude(SwingModel::Nonlinear, l, g, th, om);
        assert!((amp - textbook).abs() < 1e-12);
        // Over the top.
        let amp = swing_amplitude(SwingModel::Nonlinear, l, g, 0.0, 10.0);
        assert_eq!(amp, std::f64::consts::PI);
    }
}
