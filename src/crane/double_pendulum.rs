//! The double pendulum: a hook block of mass `m1` on the rope `l1`, and the payload `m2` on
//! rigging `l2` below the hook, both angles absolute (from the vertical), the trolley
//! driven by its acceleration `a`.
//!
//! With the hook at `x + l1 (sin θ1, −cos θ1)` and the payload `l2 (sin θ2, −cos θ2)` below
//! it, the Lagrangian `T − V` (kinetic energy of both masses, `V = −(m1+m2) g l1 cos θ1 −
//! m2 g l2 cos θ2`) gives, with `s12 = sin(θ1 − θ2)`, `c12 = cos(θ1 − θ2)`:
//!
//! ```text
//! (m1+m2) l1 θ1'' + m2 l2 c12 θ2'' + m2 l2 s12 ω2² + (m1+m2) g sin θ1 = −(m1+m2) a cos θ1
//!      l1 c12 θ1'' +     l2 θ2''    −    l1 s12 ω1² +        g sin θ2 = −a cos θ2
//! ```
//!
//! ([`DoublePendulum::angular_accelerations`]; the mass matrix has determinant
//! `l1 l2 (m1 + m2 s12²) > 0`). About rest (`sin θ ≈ θ`, `cos ≈ 1`, no squared rates) they are
//!
//! ```text
//! θ1'' = −((m1+m2) g / (m1 l1)) θ1 + (m2 g / (m1 l1)) θ2 − a / l1
//! θ2'' =  ((m1+m2) g / (m1 l2)) (θ1 − θ2)
//! ```
//!
//! ([`DoublePendulum::linear_model`], state `[x, v, θ1, ω1, θ2, ω2, (a)]`,
//! [`crate::crane::layout`]). Their two normal modes swing at `w = √λ` for the roots of
//! `m1 l1 l2 λ² − (m1+m2) g (l1+l2) λ + (m1+m2) g² = 0` ([`DoublePendulum::mode_frequencies`]).
//! With a light payload (`m2 → 0`) the roots are `g/l1` and `g/l2`: the hook swings on its
//! rope and the payload on its rigging; with a light hook (`m1 → 0`) the slow root is
//! `g/(l1+l2)`, one pendulum of the whole length.

use crate::crane::layout::StateLayout;
use crate::crane::model::{ContinuousModel, ModelKind, Pendulum};
use crate::problem::Crane;
use nalgebra::{DMatrix, DVector};

/// The geometry and masses of a crane whose hook swings too (SI units: m, kg, m/s²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DoublePendulum {
    /// `l1`: trolley to hook (m).
    pub rope_length: f64,
    /// `l2`: hook to the payload's centre of mass (m).
    pub rigging_length: f64,
    /// `m1`: the hook block (kg).
    pub hook_mass: f64,
    /// `m2`: the payload (kg).
    pub payload_mass: f64,
    /// `g` (m/s²).
    pub gravity: f64,
}

/// The angles and rates of both blocks: `[θ1, ω1, θ2, ω2]` (rad, rad/s).
pub type Swing = [f64; 4];

/// One normal mode of the linearized double pendulum: the angles are
/// `[θ1, θ2] = Σ_i shape_i η_i` with `η_i'' = −w_i² η_i − gain_i a`, each mode a single
/// pendulum of length `1/gain_i` under gravity `w_i²/gain_i` driven by the trolley.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    /// `w_i` (rad/s).
    pub frequency: f64,
    /// `gain_i > 0` (1/m).
    pub gain: f64,
    /// `[θ1, θ2]` per unit of `η_i`: the hook's component is 1.
    pub shape: [f64; 2],
}

impl Mode {
    /// The length `1/gain` of the single pendulum this mode is (m).
    pub fn length(&self) -> f64 {
        1.0 / self.gain
    }

    /// The gravity `w²/gain` of the single pendulum this mode is (m/s²).
    pub fn gravity(&self) -> f64 {
        self.frequency * self.frequency / self.gain
    }

    /// The single pendulum this mode is, as a crane: its closed form
    /// ([`crate::crane::closed_form`]) gives `η`, `η'` under any trolley motion.
    pub fn single_pendulum(&self) -> Crane {
        Crane::new(self.length(), self.gravity())
    }
}

/// Angle (or rate) `block` (0 the hook, 1 the payload) from the modes' coordinates (or their
/// rates): `Σ_i shape_i[block] η_i`.
pub fn superpose(modes: &[Mode; 2], block: usize, coordinates: [f64; 2]) -> f64 {
    modes[0].shape[block] * coordinates[0] + modes[1].shape[block] * coordinates[1]
}

/// The largest angle the free swing reaches when the modes swing with `amplitudes`:
/// `max_b Σ_i |shape_i[b]| A_i`, approached arbitrarily closely when the frequencies are
/// incommensurate.
pub fn free_swing_of_modes(modes: &[Mode; 2], amplitudes: [f64; 2]) -> f64 {
    (0..2)
        .map(|b| modes[0].shape[b].abs() * amplitudes[0] + modes[1].shape[b].abs() * amplitudes[1])
        .fold(0.0, f64::max)
}

impl DoublePendulum {
    /// The double pendulum of `crane`, when it has a rigging length and both masses.
    pub fn of(crane: &Crane) -> Option<Self> {
        Some(DoublePendulum {
            rope_length: crane.rope_length,
            rigging_length: crane.rigging_length?,
            hook_mass: crane.hook_mass?,
            payload_mass: crane.payload_mass?,
            gravity: crane.gravity,
        })
    }

    /// Its state layout: two pendulum blocks, the hook first.
    pub fn layout(&self, kind: ModelKind) -> StateLayout {
        StateLayout::new(kind, 2)
    }

    /// The linearized blocks `[θ1, ω1, θ2, ω2]' = A_p [θ1, ω1, θ2, ω2] + B_p a` about rest
    /// (module docs).
    pub fn pendulum(&self) -> Pendulum {
        let (l1, l2, m1, m2, g) = self.parameters();
        #[rustfmt::skip]
        let a = DMatrix::from_row_slice(4, 4, &[
            0.0, 1.0, 0.0, 0.0,
            -(m1 + m2) * g / (m1 * l1), 0.0, m2 * g / (m1 * l1), 0.0,
            0.0, 0.0, 0.0, 1.0,
            (m1 + m2) * g / (m1 * l2), 0.0, -(m1 + m2) * g / (m1 * l2), 0.0,
        ]);
        Pendulum {
            a,
            b: DVector::from_vec(vec![0.0, -1.0 / l1, 0.0, 0.0]),
        }
    }

    /// The linearized model `q' = A q + B u` about rest (module docs), with input `a`
    /// (acceleration model) or `j = a'` (jerk model, `a` the last state).
    pub fn linear_model(&self, kind: ModelKind) -> ContinuousModel {
        ContinuousModel::driven(kind, &self.pendulum())
    }

    /// The two normal-mode angular frequencies (rad/s), the slow one first: `√λ` for the
    /// roots of `m1 l1 l2 λ² − (m1+m2) g (l1+l2) λ + (m1+m2) g² = 0`, written once in
    /// [`Crane::mode_frequencies`] (the problem, which sits below the physics, needs it for
    /// its sampling rule).
    pub fn mode_frequencies(&self) -> [f64; 2] {
        let (l1, l2, m1, m2, g) = self.parameters();
        Crane::double(l1, l2, m1, m2, g)
            .mode_frequencies()
            .expect("a double pendulum has two modes")
    }

    /// The two normal modes, the slow one first. With `θ'' = −K θ − (a/l1) e1` (module docs),
    /// `K [1, r_i]ᵀ = λ_i [1, r_i]ᵀ` gives `r_i = (λ_i − K11)/K12`, and `e1 = Σ_i c_i [1, r_i]ᵀ`
    /// gives `c_1 = r_2/(r_2 − r_1)`, `c_2 = −r_1/(r_2 − r_1)`, so `gain_i = c_i/l1`. A mode
    /// with a negative gain is flipped (`η_i → −η_i`), which keeps the hook's component at
    /// ±1. Requires `m2 > 0` (`K12 ≠ 0`).
    pub fn modes(&self) -> [Mode; 2] {
        let (l1, _, m1, m2, g) = self.parameters();
        let k11 = (m1 + m2) * g / (m1 * l1);
        let k12 = -m2 * g / (m1 * l1);
        let [slow, fast] = self.mode_frequencies();
        let r = [slow, fast].map(|w| (w * w - k11) / k12);
        let c = [r[1] / (r[1] - r[0]), -r[0] / (r[1] - r[0])];
        std::array::from_fn(|i| {
            let sign = c[i].signum();
            Mode {
                frequency: [slow, fast][i],
                gain: sign * c[i] / l1,
                shape: [sign, sign * r[i]],
            }
        })
    }

    /// The largest angle (rad) the free swing from `swing` (the trolley at rest) reaches on
    /// the linearized double pendulum: with `swing` split into the modes, `η = S⁻¹ θ`,
    /// `η' = S⁻¹ ω` (`S` the mode shapes as columns), each mode swings with amplitude
    /// `A_i = √(η_i² + (η_i'/w_i)²)` and `|θ_b| ≤ Σ_i |S_bi| A_i`, a bound the motion comes
    /// arbitrarily close to when the frequencies are incommensurate.
    pub fn free_swing_bound(&self, swing: &Swing) -> f64 {
        let modes = self.modes();
        let coordinates = self.modal_coordinates(swing);
        let amplitudes = std::array::from_fn(|i| {
            let (eta, rate) = coordinates[i];
            eta.hypot(rate / modes[i].frequency)
        });
        free_swing_of_modes(&modes, amplitudes)
    }

    /// `swing` split into the modes: `(η_i, η_i')` with `η = S⁻¹ θ`, `η' = S⁻¹ ω` (`S` the
    /// mode shapes as columns), so that [`superpose`] gives the angles back.
    pub fn modal_coordinates(&self, swing: &Swing) -> [(f64, f64); 2] {
        let modes = self.modes();
        let [t1, w1, t2, w2] = *swing;
        let (a, b, c, d) = (
            modes[0].shape[0],
            modes[1].shape[0],
            modes[0].shape[1],
            modes[1].shape[1],
        );
        let det = a * d - b * c;
        let split = |x1: f64, x2: f64| [(d * x1 - b * x2) / det, (a * x2 - c * x1) / det];
        let (eta, rate) = (split(t1, t2), split(w1, w2));
        [(eta[0], rate[0]), (eta[1], rate[1])]
    }

    /// `[θ1'', θ2'']` of the nonlinear double pendulum (module docs) at `swing` with the
    /// trolley accelerating at `a` (m/s²).
    pub fn angular_accelerations(&self, swing: &Swing, a: f64) -> [f64; 2] {
        let (l1, l2, m1, m2, g) = self.parameters();
        let [t1, w1, t2, w2] = *swing;
        let (s12, c12) = (t1 - t2).sin_cos();
        let (s1, c1) = t1.sin_cos();
        let (s2, c2) = t2.sin_cos();
        // M [θ1'', θ2''] = r, M = [[(m1+m2) l1, m2 l2 c12], [l1 c12, l2]].
        let r1 = -m2 * l2 * s12 * w2 * w2 - (m1 + m2) * (g * s1 + a * c1);
        let r2 = l1 * s12 * w1 * w1 - g * s2 - a * c2;
        let det = l1 * l2 * (m1 + m2 * s12 * s12);
        [
            (l2 * r1 - m2 * l2 * c12 * r2) / det,
            ((m1 + m2) * l1 * r2 - l1 * c12 * r1) / det,
        ]
    }

    /// The energy of both masses with the trolley at rest (J): kinetic plus potential, the
    /// potential zero with both hanging straight down. Conserved by the free motion.
    pub fn energy(&self, swing: &Swing) -> f64 {
        let (l1, l2, m1, m2, g) = self.parameters();
        let [t1, w1, t2, w2] = *swing;
        let hook = l1 * l1 * w1 * w1;
        let payload = hook + l2 * l2 * w2 * w2 + 2.0 * l1 * l2 * w1 * w2 * (t1 - t2).cos();
        let kinetic = 0.5 * (m1 * hook + m2 * payload);
        let potential = (m1 + m2) * g * l1 * (1.0 - t1.cos()) + m2 * g * l2 * (1.0 - t2.cos());
        kinetic + potential
    }

    /// `(l1, l2, m1, m2, g)`.
    pub fn parameters(&self) -> (f64, f64, f64, f64, f64) {
        (
            self.rope_length,
            self.rigging_length,
            self.hook_mass,
            self.payload_mass,
            self.gravity,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::crane::discretize::zero_order_hold;
    use crate::crane::rk4;

    /// A heavy hook block on a container crane: 20 m of rope, 3 m of rigging.
    fn crane() -> DoublePendulum {
        DoublePendulum {
            rope_length: 20.0,
            rigging_length: 3.0,
            hook_mass: 2000.0,
            payload_mass: 10_000.0,
            gravity: 9.81,
        }
    }

    /// `K` of `θ'' = −K θ − …` from the linear model's rows.
    fn stiffness(p: &DoublePendulum) -> [[f64; 2]; 2] {
        let m = p.linear_model(ModelKind::Acceleration);
        let l = p.layout(ModelKind::Acceleration);
        let k = |i: usize, j: usize| -m.a[(l.rate(i), l.swing(j))];
        [[k(0, 0), k(0, 1)], [k(1, 0), k(1, 1)]]
    }

    #[test]
    fn the_mode_frequencies_are_the_eigenvalues_of_the_linear_model() {
        let p = crane();
        let k = stiffness(&p);
        let scale = (k[0][0] * k[1][1]).abs();
        for w in p.mode_frequencies() {
            let lambda = w * w;
            let det = (k[0][0] - lambda) * (k[1][1] - lambda) - k[0][1] * k[1][0];
            assert!(det.abs() < 1e-12 * scale, "{w}: det(K - w² I) = {det}");
        }
        let [slow, fast] = p.mode_frequencies();
        assert!(slow < fast);
    }

    #[test]
    fn the_modes_rebuild_the_linear_model_and_its_response() {
        // A held acceleration from rest: the exact discretization of the 4-state blocks
        // against the sum of the two modes, each the single pendulum's closed form.
        use crate::crane::closed_form::{advance, CraneState};
        use crate::crane::discretize::zero_order_hold;
        for p in [
            crane(),
            DoublePendulum {
                rope_length: 5.0,
                rigging_length: 1.5,
                hook_mass: 1.0,
                payload_mass: 4.0,
                gravity: 9.81,
            },
        ] {
            let modes = p.modes();
            assert!(modes.iter().all(|m| m.gain > 0.0));
            let d = zero_order_hold(&p.linear_model(ModelKind::Acceleration), 0.7);
            let l = p.layout(ModelKind::Acceleration);
            let a = 0.4;
            let mut q = nalgebra::DVector::zeros(l.dim());
            let mut etas = [CraneState::default(); 2];
            for _ in 0..9 {
                q = d.step(&q, a);
                for (eta, m) in etas.iter_mut().zip(&modes) {
                    eta.a = a;
                    *eta = advance(*eta, 0.0, 0.7, m.length(), m.gravity());
                }
                for (b, index) in [l.swing(0), l.swing(1)].into_iter().enumerate() {
                    let sum: f64 = (0..2).map(|i| modes[i].shape[b] * etas[i].theta).sum();
                    assert!((sum - q[index]).abs() < 1e-10, "{sum} vs {}", q[index]);
                }
            }
        }
    }

    #[test]
    fn the_free_swing_bound_is_reached_and_never_passed() {
        // Released from a mixed state, the linear free swing stays within the bound and comes
        // within 1 % of it over a long run (the two frequencies are incommensurate).
        let p = crane();
        let start = [0.02, -0.01, 0.035, 0.02];
        let bound = p.free_swing_bound(&start);
        let model = p.linear_model(ModelKind::Acceleration);
        let l = p.layout(ModelKind::Acceleration);
        let d = crate::crane::discretize::zero_order_hold(&model, 0.05);
        let mut q = nalgebra::DVector::zeros(l.dim());
        for (i, &index) in [l.swing(0), l.rate(0), l.swing(1), l.rate(1)]
            .iter()
            .enumerate()
        {
            q[index] = start[i];
        }
        let mut peak = 0.0f64;
        for _ in 0..200_000 {
            q = d.step(&q, 0.0);
            peak = peak.max(q[l.swing(0)].abs()).max(q[l.swing(1)].abs());
        }
        assert!(peak <= bound * (1.0 + 1e-9), "{peak} > {bound}");
        assert!(peak > 0.99 * bound, "{peak} vs {bound}");
    }

    #[test]
    fn the_problems_sampling_rule_uses_the_fast_mode() {
        // `Problem::swing_frequency` (the sampling rule) is the faster of this module's modes,
        // and the problem's crane reads back as this double pendulum.
        let p = crane();
        let crane = Crane::double(
            p.rope_length,
            p.rigging_length,
            p.hook_mass,
            p.payload_mass,
            p.gravity,
        );
        let fast = p.mode_frequencies()[1];
        assert!((crane.fastest_mode() - fast).abs() < 1e-12 * fast);
        assert_eq!(DoublePendulum::of(&crane), Some(p));
    }

    #[test]
    fn a_light_payload_swings_on_its_rigging_and_a_light_hook_makes_one_long_pendulum() {
        let g: f64 = 9.81;
        let light_payload = DoublePendulum {
            payload_mass: 1e-9,
            ..crane()
        };
        let [slow, fast] = light_payload.mode_frequencies();
        assert!((slow / (g / 20.0).sqrt() - 1.0).abs() < 1e-9, "{slow}");
        assert!((fast / (g / 3.0).sqrt() - 1.0).abs() < 1e-9, "{fast}");
        let light_hook = DoublePendulum {
            hook_mass: 1e-6,
            ..crane()
        };
        let [slow, _] = light_hook.mode_frequencies();
        assert!((slow / (g / 23.0).sqrt() - 1.0).abs() < 1e-6, "{slow}");
    }

    #[test]
    fn the_linear_model_is_the_nonlinear_one_to_first_order_about_rest() {
        let p = crane();
        let m = p.linear_model(ModelKind::Acceleration);
        let l = p.layout(ModelKind::Acceleration);
        let h = 1e-6;
        // Columns θ1, ω1, θ2, ω2 of the state, then the input a.
        let columns = [l.swing(0), l.rate(0), l.swing(1), l.rate(1)];
        for (position, &column) in columns.iter().enumerate() {
            let mut plus = [0.0; 4];
            let mut minus = [0.0; 4];
            plus[position] = h;
            minus[position] = -h;
            let (up, down) = (
                p.angular_accelerations(&plus, 0.0),
                p.angular_accelerations(&minus, 0.0),
            );
            for block in 0..2 {
                let derivative = (up[block] - down[block]) / (2.0 * h);
                let linear = m.a[(l.rate(block), column)];
                assert!(
                    (derivative - linear).abs() < 1e-6,
                    "∂θ{}''/∂q{column}",
                    block + 1
                );
            }
        }
        let (up, down) = (
            p.angular_accelerations(&[0.0; 4], h),
            p.angular_accelerations(&[0.0; 4], -h),
        );
        for block in 0..2 {
            let derivative = (up[block] - down[block]) / (2.0 * h);
            assert!((derivative - m.b[l.rate(block)]).abs() < 1e-9);
        }
    }

    #[test]
    fn the_free_nonlinear_double_pendulum_keeps_its_energy() {
        // Large angles, where every nonlinear term matters: a wrong sign or factor in
        // the equations of motion shows as a drift of the energy.
        let p = crane();
        let f = |_: f64, y: &Swing| {
            let [t1a, t2a] = p.angular_accelerations(y, 0.0);
            [y[1], t1a, y[3], t2a]
        };
        let mut y: Swing = [0.6, 0.0, -0.9, 0.4];
        let start = p.energy(&y);
        let h = 1e-3;
        for i in 0..20_000 {
            y = rk4::step(f, i as f64 * h, &y, h);
        }
        let drift = (p.energy(&y) - start).abs() / start;
        assert!(drift < 1e-9, "relative energy drift {drift:e} over 20 s");
    }

    #[test]
    fn a_normal_mode_released_at_rest_swings_at_its_frequency_through_the_exact_discretization() {
        let p = crane();
        let k = stiffness(&p);
        let l = p.layout(ModelKind::Acceleration);
        for w in p.mode_frequencies() {
            // The mode shape: (K − w² I) v = 0 with v = (k01, w² − k00).
            let shape = [k[0][1], w * w - k[0][0]];
            let mut q = DVector::zeros(l.dim());
            q[l.swing(0)] = shape[0];
            q[l.swing(1)] = shape[1];
            let t = 0.37;
            let d = zero_order_hold(&p.linear_model(ModelKind::Acceleration), t);
            let mut state = q.clone();
            for _ in 0..10 {
                state = d.step(&state, 0.0);
            }
            let expected = (10.0 * w * t).cos();
            for (block, &s) in shape.iter().enumerate() {
                let got = state[l.swing(block)];
                assert!(
                    (got - expected * s).abs() < 1e-12 * s.abs(),
                    "{w}: {got} vs {}",
                    expected * s
                );
            }
            // The drive is untouched by the swing: the model drives the pendulum, not back.
            assert!(state[l.position()].abs() < 1e-15);
        }
    }

    #[test]
    fn the_jerk_model_embeds_the_acceleration_model() {
        let p = crane();
        let acc = p.linear_model(ModelKind::Acceleration);
        let jerk = p.linear_model(ModelKind::Jerk);
        let a = p.layout(ModelKind::Jerk).acceleration().unwrap();
        assert_eq!(jerk.a.view((0, 0), (6, 6)), acc.a);
        assert_eq!(jerk.a.view((0, a), (6, 1)).column(0), acc.b);
        assert_eq!(jerk.b[a], 1.0);
    }
}
