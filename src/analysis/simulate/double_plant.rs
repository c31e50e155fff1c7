//! The force-driven trolley carrying a double pendulum: the hook (mass `m1`) on the rope
//! `l1`, the payload (`m2`) on the rigging `l2` below it, for `simulate --controller pd`.
//!
//! With the hook at `x + l1 sin θ1` and the payload at `x + l1 sin θ1 + l2 sin θ2` (the
//! paper's sign: a trolley acceleration drives the angles negative), the Lagrangian of the
//! trolley (mass `M`, viscous friction `f`, pushed by `F`) and both masses gives, with
//! `s_i = sin θ_i`, `c_i = cos θ_i`, `s12 = sin(θ1 − θ2)`, `c12 = cos(θ1 − θ2)`:
//!
//! ```text
//! ⎡ M+m1+m2       (m1+m2) l1 c1   m2 l2 c2   ⎤ ⎡ x''  ⎤   ⎡ F − f v + (m1+m2) l1 ω1² s1 + m2 l2 ω2² s2 ⎤
//! ⎢ (m1+m2) c1    (m1+m2) l1      m2 l2 c12  ⎥ ⎢ θ1'' ⎥ = ⎢ −m2 l2 s12 ω2² − (m1+m2) g s1             ⎥
//! ⎣ c2            l1 c12          l2         ⎦ ⎣ θ2'' ⎦   ⎣ l1 s12 ω1² − g s2                          ⎦
//! ```
//!
//! The last two rows are the double pendulum of
//! [`crate::crane::double_pendulum::DoublePendulum::angular_accelerations`] with `a = x''`;
//! the first is the horizontal balance of everything the force moves. The matrix is the
//! system's mass matrix (symmetric once row 3 is scaled by `m2 l2`, positive definite), so
//! the system always has one solution. [`SwingModel::Linear`] takes `sin → θ`, `cos → 1` and
//! drops the squared rates, the planner's eq. (2) for both blocks.

use crate::crane::double_pendulum::{DoublePendulum, Swing};
use crate::problem::SwingModel;
use nalgebra::{Matrix3, Vector3};

/// The trolley and its double pendulum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DoublePlant {
    /// Trolley mass `M` (kg).
    pub trolley_mass: f64,
    /// Viscous friction `f` (N·s/m).
    pub friction: f64,
    /// The pendulum: lengths, masses, gravity.
    pub pendulum: DoublePendulum,
    /// Which pendulum equations.
    pub model: SwingModel,
}

/// `(s1, c1, s2, c2, s12, c12, ω1² , ω2²)` under a model (the small-angle one: `θ`, 1, `θ`,
/// 1, 0, 1 and no squared rates).
fn terms(model: SwingModel, swing: &Swing) -> [f64; 8] {
    let [t1, w1, t2, w2] = *swing;
    match model {
        SwingModel::Nonlinear => {
            let (s1, c1) = t1.sin_cos();
            let (s2, c2) = t2.sin_cos();
            let (s12, c12) = (t1 - t2).sin_cos();
            [s1, c1, s2, c2, s12, c12, w1 * w1, w2 * w2]
        }
        SwingModel::Linear => [t1, 1.0, t2, 1.0, 0.0, 1.0, 0.0, 0.0],
    }
}

impl DoublePlant {
    /// The mass matrix and right-hand side of the module's system at trolley velocity `v`
    /// under the force `force` (N).
    fn system(&self, v: f64, swing: &Swing, force: f64) -> (Matrix3<f64>, Vector3<f64>) {
        let (l1, l2, m1, m2, g) = self.pendulum.parameters();
        let [s1, c1, s2, c2, s12, c12, w1sq, w2sq] = terms(self.model, swing);
        let (m12, big) = (m1 + m2, self.trolley_mass + m1 + m2);
        #[rustfmt::skip]
        let mass = Matrix3::new(
            big,      m12 * l1 * c1, m2 * l2 * c2,
            m12 * c1, m12 * l1,      m2 * l2 * c12,
            c2,       l1 * c12,      l2,
        );
        let rhs = Vector3::new(
            force - self.friction * v + m12 * l1 * w1sq * s1 + m2 * l2 * w2sq * s2,
            -m2 * l2 * s12 * w2sq - m12 * g * s1,
            l1 * s12 * w1sq - g * s2,
        );
        (mass, rhs)
    }

    /// `(x'', [θ1'', θ2''])` under the force `force` (N) at trolley velocity `v` and `swing`.
    pub fn accelerations(&self, v: f64, swing: &Swing, force: f64) -> (f64, [f64; 2]) {
        let (mass, rhs) = self.system(v, swing, force);
        // The mass matrix is invertible (module docs); a singular one would mean NaN lengths.
        let solved = mass
            .lu()
            .solve(&rhs)
            .unwrap_or_else(|| Vector3::from_element(f64::NAN));
        (solved[0], [solved[1], solved[2]])
    }

    /// The force (N) that gives the trolley the acceleration `acc` at velocity `v` and
    /// `swing`: the first row with `x'' = acc` and the angles' accelerations the pendulum
    /// answers `acc` with (the last two rows).
    pub fn force_for(&self, acc: f64, v: f64, swing: &Swing) -> f64 {
        let (mass, rhs) = self.system(v, swing, 0.0);
        // Rows 2-3 with x'' = acc: the 2×2 system in (θ1'', θ2'').
        let (a, b, c, d) = (mass[(1, 1)], mass[(1, 2)], mass[(2, 1)], mass[(2, 2)]);
        let (r1, r2) = (rhs[1] - mass[(1, 0)] * acc, rhs[2] - mass[(2, 0)] * acc);
        let det = a * d - b * c;
        let (alpha1, alpha2) = ((d * r1 - b * r2) / det, (a * r2 - c * r1) / det);
        // Row 1: F = M x'' + ... − (what rhs[0] holds besides F).
        mass[(0, 0)] * acc + mass[(0, 1)] * alpha1 + mass[(0, 2)] * alpha2 - rhs[0]
    }

    /// The energy of the trolley and both masses (J): kinetic plus potential, the potential
    /// zero hanging straight down. Its rate is the power `(F − f v) v` the force and the
    /// friction put in (the test of [`DoublePlant::accelerations`]).
    pub fn energy(&self, v: f64, swing: &Swing) -> f64 {
        let (l1, l2, m1, m2, g) = self.pendulum.parameters();
        let [t1, w1, t2, w2] = *swing;
        // Horizontal and vertical velocities of the hook and the payload.
        let (hx, hy) = (v + l1 * t1.cos() * w1, l1 * t1.sin() * w1);
        let (px, py) = (hx + l2 * t2.cos() * w2, hy + l2 * t2.sin() * w2);
        let kinetic =
            0.5 * (self.trolley_mass * v * v + m1 * (hx * hx + hy * hy) + m2 * (px * px + py * py));
        let potential = (m1 + m2) * g * l1 * (1.0 - t1.cos()) + m2 * g * l2 * (1.0 - t2.cos());
        kinetic + potential
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plant() -> DoublePlant {
        DoublePlant {
            trolley_mass: 7.0,
            friction: 2.0,
            pendulum: DoublePendulum {
                rope_length: 5.0,
                rigging_length: 1.5,
                hook_mass: 1.0,
                payload_mass: 4.0,
                gravity: 9.8,
            },
            model: SwingModel::Nonlinear,
        }
    }

    #[test]
    fn the_energy_changes_at_the_power_the_force_and_the_friction_put_in() {
        // d E/dt from the accelerations, by the chain rule, against (F − f v) v: an
        // independent check of the three rows (the energy is written from the positions).
        let p = plant();
        for (v, swing, force) in [
            (0.3, [0.2, -0.4, -0.5, 0.7], 12.0),
            (-1.1, [-0.9, 1.3, 0.6, -0.2], -40.0),
            (0.0, [1.2, 0.0, -1.0, 2.0], 0.0),
        ] {
            let (xa, [a1, a2]) = p.accelerations(v, &swing, force);
            let h = 1e-6;
            let ahead = [
                swing[0] + h * swing[1],
                swing[1] + h * a1,
                swing[2] + h * swing[3],
                swing[3] + h * a2,
            ];
            let behind = [
                swing[0] - h * swing[1],
                swing[1] - h * a1,
                swing[2] - h * swing[3],
                swing[3] - h * a2,
            ];
            let rate = (p.energy(v + h * xa, &ahead) - p.energy(v - h * xa, &behind)) / (2.0 * h);
            let power = (force - p.friction * v) * v;
            assert!(
                (rate - power).abs() < 1e-5 * (1.0 + power.abs()),
                "{rate} vs {power}"
            );
        }
    }

    #[test]
    fn the_feedforward_force_realises_the_acceleration_and_the_pendulum_is_the_crane_s() {
        for model in [SwingModel::Nonlinear, SwingModel::Linear] {
            let p = DoublePlant { model, ..plant() };
            let (v, swing) = (0.8, [0.1, -0.3, -0.2, 0.5]);
            for acc in [-0.7, 0.0, 0.45] {
                let force = p.force_for(acc, v, &swing);
                let (xa, alphas) = p.accelerations(v, &swing, force);
                assert!((xa - acc).abs() < 1e-12, "{model:?}: {xa} vs {acc}");
                if model == SwingModel::Nonlinear {
                    let expected = p.pendulum.angular_accelerations(&swing, acc);
                    for (a, e) in alphas.iter().zip(expected) {
                        assert!((a - e).abs() < 1e-12, "{a} vs {e}");
                    }
                }
            }
        }
    }
}
