//! A trolley motion in continuous time, for any method: the acceleration is piecewise linear
//! (constant jerk on each segment) and may jump between segments.
//!
//! This covers every profile craneplan compares: zero-order-hold plans (constant `a` per
//! sample, or constant jerk per sample), bang-bang control, and input-shaped trapezoids and
//! S-curves (a convolution with impulses keeps the acceleration piecewise linear). After the
//! last segment the acceleration is zero: a motion that ends at rest stays there while the
//! payload swings freely.
//!
//! The state along the motion comes from the exact interval solution
//! ([`crate::crane::closed_form::advance`]), so sampling and measuring need no numerical
//! integration. With hoisting the swing has no closed form: [`Motion::swing_on_rope`]
//! integrates `l θ'' + 2 l' θ' + g θ = −a` (RK4, the steps cut at every segment boundary and
//! every breakpoint of the rope's profile, so that `a` and `l''` are smooth within a step).

use crate::crane::closed_form::{advance, CraneState};
use crate::crane::double_pendulum::{superpose, DoublePendulum};
use crate::crane::trajectory::Trajectory;
use crate::problem::{Crane, RopeProfile};

/// Longest integration step of [`Motion::swing_on_rope`], in periods `2π √(l/g)` of the
/// shortest rope.
pub const ROPE_STEP_PERIODS: f64 = 1.0 / 256.0;

/// Times closer than this (s) to a segment boundary count as on it.
pub const BOUNDARY_TOLERANCE: f64 = 1e-9;

/// One piece of a motion: `a(τ) = acceleration + jerk τ` for `0 ≤ τ < duration`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Length (s), > 0.
    pub duration: f64,
    /// Trolley acceleration at the start of the segment (m/s²).
    pub acceleration: f64,
    /// Constant jerk over the segment (m/s³).
    pub jerk: f64,
}

/// A trolley motion from a start state: a sequence of segments, then rest.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    /// State at `t = 0`; its `a` is the acceleration just before `t = 0`, from which the
    /// first segment may jump.
    pub start: CraneState,
    /// The payload's angle and rate `(θ2, ω2)` at `t = 0` on a double pendulum (`start`'s
    /// swing is then the hook's); `(0, 0)` on a single pendulum.
    pub payload: (f64, f64),
    /// The segments, in time order.
    pub segments: Vec<Segment>,
}

impl Motion {
    /// The motion a planned trajectory describes: over `[t_k, t_{k+1})` the held input of its
    /// model (acceleration, or jerk from the sampled acceleration). In the acceleration model
    /// the trolley's acceleration before `t = 0` is 0; in the jerk model it is `a_0`.
    pub fn from_trajectory(tr: &Trajectory) -> Self {
        let start = CraneState {
            x: tr.x[0],
            v: tr.v[0],
            theta: tr.theta[0],
            omega: tr.omega[0],
            a: if tr.jerk.is_some() { tr.a[0] } else { 0.0 },
        };
        let segments = (0..tr.samples())
            .map(|k| Segment {
                duration: tr.t[k + 1] - tr.t[k],
                acceleration: tr.a[k],
                jerk: tr.jerk.as_ref().map_or(0.0, |j| j[k]),
            })
            .collect();
        let first = |column: &Option<Vec<f64>>| column.as_ref().map_or(0.0, |c| c[0]);
        Motion {
            start,
            payload: (first(&tr.theta2), first(&tr.omega2)),
            segments,
        }
    }

    /// Total length of the segments (s): when the trolley comes to rest.
    pub fn duration(&self) -> f64 {
        self.segments.iter().map(|s| s.duration).sum()
    }

    /// The state at the start of each segment, and after the last one (`segments.len() + 1`
    /// entries).
    pub fn segment_starts(&self, crane: &Crane) -> Vec<CraneState> {
        self.segment_starts_from(self.start, crane)
    }

    /// [`Motion::segment_starts`] from `start` instead of the motion's own (a mode of the
    /// double pendulum starts with its share of the swing).
    pub fn segment_starts_from(&self, start: CraneState, crane: &Crane) -> Vec<CraneState> {
        let mut states = Vec::with_capacity(self.segments.len() + 1);
        let mut s = start;
        for seg in &self.segments {
            s.a = seg.acceleration;
            states.push(s);
            s = advance(s, seg.jerk, seg.duration, crane.rope_length, crane.gravity);
        }
        s.a = 0.0;
        states.push(s);
        states
    }

    /// The state at time `t ≥ 0` (after the motion: at rest, swinging freely).
    pub fn state_at(&self, t: f64, crane: &Crane) -> CraneState {
        let starts = self.segment_starts(crane);
        let (index, offset) = self.locate(t);
        let jerk = self.segments.get(index).map_or(0.0, |s| s.jerk);
        advance(
            starts[index],
            jerk,
            offset,
            crane.rope_length,
            crane.gravity,
        )
    }

    /// Acceleration and jerk just after time `t` (both 0 before the start and after the end).
    pub fn acceleration_at(&self, t: f64) -> (f64, f64) {
        if t < 0.0 {
            return (0.0, 0.0);
        }
        match self.locate(t) {
            (i, offset) if i < self.segments.len() => {
                let seg = &self.segments[i];
                (seg.acceleration + seg.jerk * offset, seg.jerk)
            }
            _ => (0.0, 0.0),
        }
    }

    /// The segment holding time `t` and the time into it; past the end, the rest phase.
    /// A time within [`BOUNDARY_TOLERANCE`] of a segment's end belongs to the next segment, so
    /// that samples on a boundary (the usual case for plans) read the new acceleration
    /// whatever the rounding in the sum of durations.
    fn locate(&self, t: f64) -> (usize, f64) {
        let mut begin = 0.0;
        for (i, seg) in self.segments.iter().enumerate() {
            if t < begin + seg.duration - BOUNDARY_TOLERANCE {
                return (i, (t - begin).max(0.0));
            }
            begin += seg.duration;
        }
        (self.segments.len(), t - begin)
    }

    /// Samples the motion at `t_k = k dt`, `k = 0 … ⌈until/dt⌉`. The `a` column is the
    /// acceleration just after `t_k`; the `jerk` column is present when `with_jerk`.
    /// On the double pendulum `theta`, `omega` are the hook's and `theta2`, `omega2` the
    /// payload's, each the sum of the two modes ([`crate::crane::double_pendulum::Mode`]).
    pub fn sample(&self, dt: f64, until: f64, crane: &Crane, with_jerk: bool) -> Trajectory {
        match DoublePendulum::of(crane) {
            Some(double) => self.sample_double(dt, until, &double, with_jerk),
            None => self.sample_single(dt, until, crane, with_jerk),
        }
    }

    fn sample_double(
        &self,
        dt: f64,
        until: f64,
        double: &DoublePendulum,
        with_jerk: bool,
    ) -> Trajectory {
        let modes = double.modes();
        let runs = modes.map(|m| self.sample_single(dt, until, &m.single_pendulum(), with_jerk));
        let mut tr = runs[0].clone().with_payload_columns();
        let combine = |b: usize, column: fn(&Trajectory) -> &Vec<f64>| -> Vec<f64> {
            (0..tr.t.len())
                .map(|k| superpose(&modes, b, [column(&runs[0])[k], column(&runs[1])[k]]))
                .collect()
        };
        let (theta, omega) = (combine(0, |t| &t.theta), combine(0, |t| &t.omega));
        let (theta2, omega2) = (combine(1, |t| &t.theta), combine(1, |t| &t.omega));
        tr.theta = theta;
        tr.omega = omega;
        tr.theta2 = Some(theta2);
        tr.omega2 = Some(omega2);
        tr
    }

    /// The swing `(t, θ, ω)` of the linearized pendulum on the rope `profile` (gravity `g`)
    /// under this motion, from its start state, at every step end up to `until` (module
    /// docs); `cuts` are further instants every step ends on (a sampling grid).
    pub fn swing_on_rope(
        &self,
        profile: &RopeProfile,
        gravity: f64,
        until: f64,
        cuts: &[f64],
    ) -> Vec<(f64, f64, f64)> {
        let period = 2.0 * std::f64::consts::PI * (profile.shortest() / gravity).sqrt();
        let max_step = ROPE_STEP_PERIODS * period;
        let mut ends: Vec<f64> = self
            .segments
            .iter()
            .scan(0.0, |t, seg| {
                *t += seg.duration;
                Some(*t)
            })
            .chain(profile.breakpoints())
            .chain(cuts.iter().copied())
            .filter(|&t| t > 0.0 && t < until)
            .collect();
        ends.push(until);
        ends.sort_by(f64::total_cmp);
        ends.dedup_by(|a, b| (*a - *b).abs() <= BOUNDARY_TOLERANCE);
        let mut y = [self.start.theta, self.start.omega];
        let mut out = vec![(0.0, y[0], y[1])];
        let mut from = 0.0;
        for &to in &ends {
            // The segment under this piece, read at its middle, gives `a` on all of it
            // (`locate` would give the next segment at the piece's right end).
            let mid = 0.5 * (from + to);
            let (index, offset) = self.locate(mid);
            let (a0, jerk, begin) = match self.segments.get(index) {
                Some(seg) => (seg.acceleration, seg.jerk, mid - offset),
                None => (0.0, 0.0, mid),
            };
            let rates = |t: f64, y: &[f64; 2]| {
                let (l, rate, _) = profile.at(t);
                let a = a0 + jerk * (t - begin);
                [y[1], -(gravity * y[0] + a + 2.0 * rate * y[1]) / l]
            };
            let steps = ((to - from) / max_step).ceil().max(1.0) as usize;
            let h = (to - from) / steps as f64;
            for i in 0..steps {
                y = crate::crane::rk4::step(rates, from + i as f64 * h, &y, h);
            }
            out.push((to, y[0], y[1]));
            from = to;
        }
        out
    }

    /// The swing `(θ, ω)` on the rope `profile` (gravity `g`) at each of `times` (increasing,
    /// from 0), by [`Motion::swing_on_rope`] with its steps ending on them.
    pub fn swing_at(&self, profile: &RopeProfile, gravity: f64, times: &[f64]) -> Vec<(f64, f64)> {
        let last = times.last().copied().unwrap_or(0.0);
        let swing = self.swing_on_rope(profile, gravity, last, times);
        let mut next = 0;
        times
            .iter()
            .map(|&t| {
                while next + 1 < swing.len() && swing[next].0 < t - BOUNDARY_TOLERANCE {
                    next += 1;
                }
                (swing[next].1, swing[next].2)
            })
            .collect()
    }

    /// [`Motion::sample`] on the rope `profile` (gravity `g`): the trolley's columns exact,
    /// the swing from [`Motion::swing_at`], and the rope's length and rate.
    pub fn sample_on_rope(
        &self,
        dt: f64,
        until: f64,
        profile: &RopeProfile,
        gravity: f64,
        with_jerk: bool,
    ) -> Trajectory {
        // Any rope gives the trolley's own columns.
        let trolley = self.sample_single(dt, until, &Crane::new(1.0, gravity), with_jerk);
        let swing = self.swing_at(profile, gravity, &trolley.t);
        let mut tr = trolley.with_rope_columns();
        for (k, (theta, omega)) in swing.into_iter().enumerate() {
            (tr.theta[k], tr.omega[k]) = (theta, omega);
            let (length, rate, _) = profile.at(tr.t[k]);
            tr.push_rope(length, rate);
        }
        tr
    }

    fn sample_single(&self, dt: f64, until: f64, crane: &Crane, with_jerk: bool) -> Trajectory {
        let starts = self.segment_starts(crane);
        let count = (until / dt - 1e-9).ceil().max(0.0) as usize + 1;
        let mut tr = Trajectory::with_capacity(count, with_jerk);
        for k in 0..count {
            let t = crate::numbers::grid_time(k, dt);
            let (index, offset) = self.locate(t);
            let jerk = self.segments.get(index).map_or(0.0, |s| s.jerk);
            let s = advance(
                starts[index],
                jerk,
                offset,
                crane.rope_length,
                crane.gravity,
            );
            tr.push(t, &s, jerk);
        }
        tr
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn crane() -> Crane {
        Crane::new(1.2, 9.8)
    }

    #[test]
    fn a_trajectory_round_trips_through_its_motion() {
        // Sampling the motion of a sampled trajectory on its own grid gives it back.
        let motion = Motion {
            start: CraneState::default(),
            payload: (0.0, 0.0),
            segments: vec![
                Segment {
                    duration: 0.3,
                    acceleration: 1.0,
                    jerk: 0.0,
                },
                Segment {
                    duration: 0.3,
                    acceleration: -1.0,
                    jerk: 0.0,
                },
            ],
        };
        let tr = motion.sample(0.1, 0.6, &crane(), false);
        assert_eq!(tr.samples(), 6);
        let again = Motion::from_trajectory(&tr).sample(0.1, 0.6, &crane(), false);
        for (p, q) in tr.theta.iter().zip(&again.theta) {
            assert!((p - q).abs() < 1e-15);
        }
        // A triangle of 0.3 s at 1 m/s²: 0.09 m, at rest.
        let end = motion.state_at(0.6, &crane());
        assert!((end.x - 0.09).abs() < 1e-12 && end.v.abs() < 1e-12);
    }

    #[test]
    fn after_the_motion_the_trolley_rests_and_the_payload_swings_freely() {
        let motion = Motion {
            start: CraneState::default(),
            payload: (0.0, 0.0),
            segments: vec![Segment {
                duration: 0.5,
                acceleration: 1.0,
                jerk: 0.0,
            }],
        };
        let c = crane();
        let w = (c.gravity / c.rope_length).sqrt();
        let end = motion.state_at(0.5, &c);
        let later = motion.state_at(0.5 + 2.0 * std::f64::consts::PI / w, &c);
        assert!((later.x - end.x - 2.0 * std::f64::consts::PI / w * end.v).abs() < 1e-12);
        assert!((later.theta - end.theta).abs() < 1e-12);
    }
}
