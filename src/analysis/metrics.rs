//! Figures measured on a motion itself, in continuous time, not taken from a method's claims.
//!
//! On each segment of a [`Motion`] the linear crane has a closed-form solution, so every
//! extreme is exact: `|a|` at the segment ends (it is linear), `|v|` at the ends or at the
//! vertex `τ = −a/j` of its parabola, `|θ|` at the ends or where `θ' = 0`
//! ([`closed_form::max_abs_swing`]). The jerk is unbounded where the acceleration jumps,
//! including at the start and at the stop. The residual swing is the amplitude
//! `√(θ² + (ω/w)²)` of the free pendulum after the trolley stops.
//!
//! With hoisting ([`measure_on_rope`]) the swing is integrated ([`Motion::swing_on_rope`])
//! and its extremes are taken at the steps (256 per period of the shortest rope); the
//! arrival is when both the trolley and the rope are at rest, and the residual swing is the
//! amplitude `√(θ² + (l/g) ω²)` there, on the final rope.
//!
//! On the double pendulum each normal mode is a single pendulum driven by the trolley
//! ([`crate::crane::double_pendulum::Mode`]) starting with its share of both blocks' swing
//! ([`Motion::payload`] holds the payload's), so each mode is exact in closed form too; the
//! angles are sums of the two modes, and their largest values over a segment are taken on a
//! grid of [`GRID_PER_PERIOD`] points per period of the fast mode (at least
//! [`GRID_PER_SEGMENT`] per segment). The residual swing is the largest angle the free swing
//! can reach, `max_b Σ_i |shape_bi| A_i` with `A_i` each mode's amplitude.

use crate::analysis::motion::Motion;
use crate::crane::closed_form::{self, advance, CraneState};
use crate::crane::double_pendulum::{free_swing_of_modes, superpose, DoublePendulum};
use crate::planner::verify::LIMIT_TOLERANCE;
use crate::problem::{Crane, Limits, RopeProfile};
use serde::Serialize;

/// Grid points per period of the fast mode for the double pendulum's angles (module docs).
pub const GRID_PER_PERIOD: f64 = 64.0;
/// Fewest grid points per segment for the double pendulum's angles.
pub const GRID_PER_SEGMENT: usize = 16;

/// Acceleration jumps smaller than this, relative to `max(1 m/s², |a|)`, count as continuous.
pub const JUMP_TOLERANCE: f64 = 1e-9;

/// Whether the acceleration jumps from `before` to `after` (m/s²): by more than
/// [`JUMP_TOLERANCE`] of `max(1, |before|, |after|)`.
pub fn jumps(before: f64, after: f64) -> bool {
    let size = 1f64.max(before.abs()).max(after.abs());
    (after - before).abs() > JUMP_TOLERANCE * size
}

/// What a motion does, measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Metrics {
    /// When the trolley comes to rest (s): the end of the motion.
    pub arrival_time: f64,
    /// `max |θ(t)|` (rad) up to arrival.
    pub max_swing: f64,
    /// `max |v(t)|` (m/s).
    pub max_velocity: f64,
    /// `max |a(t)|` (m/s²).
    pub max_acceleration: f64,
    /// `max |j(t)|` (m/s³); `None` when the acceleration jumps (unbounded jerk).
    pub max_jerk: Option<f64>,
    /// Swing amplitude left after arrival (rad).
    pub residual_swing: f64,
}

/// Which of C1-C4 a motion satisfies (each within [`LIMIT_TOLERANCE`]); `jerk` is true when
/// the problem sets no jerk limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Satisfies {
    /// C1.
    pub swing: bool,
    /// C2.
    pub velocity: bool,
    /// C3.
    pub acceleration: bool,
    /// C4.
    pub jerk: bool,
}

impl Satisfies {
    /// All four hold.
    pub fn all(&self) -> bool {
        self.swing && self.velocity && self.acceleration && self.jerk
    }
}

impl Metrics {
    /// Checks the measured extremes against `limits`.
    pub fn satisfies(&self, limits: &Limits) -> Satisfies {
        let within = |value: f64, limit: f64| value <= limit * (1.0 + LIMIT_TOLERANCE);
        Satisfies {
            swing: within(self.max_swing, limits.swing_angle),
            velocity: within(self.max_velocity, limits.velocity),
            acceleration: within(self.max_acceleration, limits.acceleration),
            jerk: match limits.jerk {
                None => true,
                Some(j) => self.max_jerk.is_some_and(|m| within(m, j)),
            },
        }
    }
}

/// Measures `motion` on `crane` (a single or a double pendulum).
pub fn measure(motion: &Motion, crane: &Crane) -> Metrics {
    match DoublePendulum::of(crane) {
        Some(double) => measure_double(motion, &double),
        None => measure_single(motion, crane),
    }
}

/// Measures `motion` on a single pendulum whose rope follows `profile` (module docs).
pub fn measure_on_rope(motion: &Motion, profile: &RopeProfile, gravity: f64) -> Metrics {
    let mut m = measure_trolley(motion);
    m.arrival_time = m.arrival_time.max(profile.end_time());
    let swing = motion.swing_on_rope(profile, gravity, m.arrival_time, &[]);
    m.max_swing = swing.iter().fold(0.0, |peak, s| peak.max(s.1.abs()));
    let &(_, theta, omega) = swing.last().expect("the start at least");
    m.residual_swing = (theta * theta + profile.final_length() / gravity * omega * omega).sqrt();
    m
}

/// The trolley's figures (time, velocity, acceleration, jerk) of `motion`; swing left at 0.
fn measure_trolley(motion: &Motion) -> Metrics {
    // The trolley does not depend on the pendulum: any crane gives the same x, v, a.
    let starts = motion.segment_starts(&Crane::new(1.0, 1.0));
    let mut m = Metrics {
        arrival_time: motion.duration(),
        max_swing: 0.0,
        max_velocity: motion.start.v.abs(),
        max_acceleration: motion.start.a.abs(),
        max_jerk: Some(0.0),
        residual_swing: 0.0,
    };
    let mut previous_a = motion.start.a;
    for (seg, &s) in motion.segments.iter().zip(&starts) {
        if jumps(previous_a, seg.acceleration) {
            m.max_jerk = None;
        }
        let end_a = s.a + seg.jerk * seg.duration;
        previous_a = end_a;
        m.max_jerk = m.max_jerk.map(|j| j.max(seg.jerk.abs()));
        m.max_acceleration = m.max_acceleration.max(s.a.abs()).max(end_a.abs());
        m.max_velocity = m
            .max_velocity
            .max(segment_max_speed(s.v, s.a, seg.jerk, seg.duration));
    }
    if jumps(previous_a, 0.0) {
        m.max_jerk = None;
    }
    m
}

/// The double pendulum's angles over `motion` from its two modes (module docs).
fn measure_double(motion: &Motion, double: &DoublePendulum) -> Metrics {
    let mut m = measure_trolley(motion);
    let modes = double.modes();
    let cranes = modes.map(|mode| mode.single_pendulum());
    // Each mode starts with its share of both blocks' swing.
    let (s, (theta2, omega2)) = (motion.start, motion.payload);
    let shares = double.modal_coordinates(&[s.theta, s.omega, theta2, omega2]);
    let starts: [Vec<CraneState>; 2] = std::array::from_fn(|i| {
        let (theta, omega) = shares[i];
        let start = CraneState { theta, omega, ..s };
        motion.segment_starts_from(start, &cranes[i])
    });
    let fast = modes[1].frequency;
    for (k, seg) in motion.segments.iter().enumerate() {
        let per_period = seg.duration * fast / (2.0 * std::f64::consts::PI) * GRID_PER_PERIOD;
        let points = GRID_PER_SEGMENT.max(per_period.ceil() as usize);
        for p in 0..=points {
            let tau = seg.duration * p as f64 / points as f64;
            let etas: [CraneState; 2] = std::array::from_fn(|i| {
                let c = &cranes[i];
                advance(starts[i][k], seg.jerk, tau, c.rope_length, c.gravity)
            });
            let eta = [etas[0].theta, etas[1].theta];
            for block in 0..2 {
                m.max_swing = m.max_swing.max(superpose(&modes, block, eta).abs());
            }
        }
    }
    let ends: [CraneState; 2] = std::array::from_fn(|i| *starts[i].last().expect("final state"));
    let amplitudes =
        std::array::from_fn(|i| ends[i].theta.hypot(ends[i].omega / modes[i].frequency));
    m.residual_swing = free_swing_of_modes(&modes, amplitudes);
    m
}

/// Measures `motion` on the single pendulum of `crane`.
fn measure_single(motion: &Motion, crane: &Crane) -> Metrics {
    let (l, g) = (crane.rope_length, crane.gravity);
    let starts = motion.segment_starts(crane);
    let mut m = measure_trolley(motion);
    m.max_swing = motion.start.theta.abs();
    for (seg, &s) in motion.segments.iter().zip(&starts) {
        let swing = closed_form::max_abs_swing(s, seg.jerk, seg.duration, l, g);
        m.max_swing = m.max_swing.max(swing);
    }
    let last = starts.last().expect("segment_starts has the final state");
    let w = (g / l).sqrt();
    m.residual_swing = last.theta.hypot(last.omega / w);
    m
}

/// `max |v(τ)|` for `v(τ) = v + a τ + j τ²/2` on `[0, d]`.
fn segment_max_speed(v: f64, a: f64, j: f64, d: f64) -> f64 {
    let at = |tau: f64| (v + a * tau + j * tau * tau / 2.0).abs();
    let mut best = at(0.0).max(at(d));
    if j != 0.0 {
        let vertex = -a / j;
        if vertex > 0.0 && vertex < d {
            best = best.max(at(vertex));
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::motion::Segment;
    use crate::crane::closed_form::CraneState;

    fn crane() -> Crane {
        Crane::new(1.2, 9.8)
    }

    #[test]
    fn a_rigid_trapezoid_leaves_the_swing_of_its_closed_form() {
        // 1 m/s² for 2 s, cruise, −1 m/s² for 2 s. The swing starts at rest and oscillates
        // about −a/g with amplitude a/g: max |θ| = 2 a/g while accelerating.
        let segs = vec![
            Segment {
                duration: 2.0,
                acceleration: 1.0,
                jerk: 0.0,
            },
            Segment {
                duration: 3.0,
                acceleration: 0.0,
                jerk: 0.0,
            },
            Segment {
                duration: 2.0,
                acceleration: -1.0,
                jerk: 0.0,
            },
        ];
        let motion = Motion {
            start: CraneState::default(),
            payload: (0.0, 0.0),
            segments: segs,
        };
        let m = measure(&motion, &crane());
        assert_eq!(m.arrival_time, 7.0);
        assert!((m.max_velocity - 2.0).abs() < 1e-12);
        assert_eq!(m.max_acceleration, 1.0);
        assert_eq!(m.max_jerk, None);
        let w = (9.8f64 / 1.2).sqrt();
        // 2 s is not a whole number of periods, so the peak 2a/g is reached only if a full
        // half period fits: π/w = 1.1 s < 2 s.
        assert!(std::f64::consts::PI / w < 2.0);
        assert!((m.max_swing - 2.0 / 9.8).abs() < 1e-12);
        assert!(m.residual_swing > 0.0);
    }

    #[test]
    fn a_ramp_has_bounded_jerk_and_a_quadratic_speed_peak() {
        // a: 0 → 1 → 0 over 2 s with j = ±1: v peaks at 1 m/s at the end.
        let segs = vec![
            Segment {
                duration: 1.0,
                acceleration: 0.0,
                jerk: 1.0,
            },
            Segment {
                duration: 1.0,
                acceleration: 1.0,
                jerk: -1.0,
            },
        ];
        let motion = Motion {
            start: CraneState::default(),
            payload: (0.0, 0.0),
            segments: segs,
        };
        let m = measure(&motion, &crane());
        assert_eq!(m.max_jerk, Some(1.0));
        assert!((m.max_velocity - 1.0).abs() < 1e-12);
        assert!((m.max_acceleration - 1.0).abs() < 1e-12);
        let limits = Limits {
            swing_angle: 0.2,
            velocity: 1.0,
            acceleration: 1.0,
            jerk: Some(0.9),
        };
        let s = m.satisfies(&limits);
        assert!(s.swing && s.velocity && s.acceleration && !s.jerk);
    }
}
