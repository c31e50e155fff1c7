//! Hoisting: the prescribed rope length `l(t)` of a problem's `[[hoist]]` moves.
//!
//! Each move takes the rope from the length it has when the move starts to its
//! `rope_length`, on the time-optimal rest-to-rest profile under its speed limit `v` and
//! acceleration limit `a`: for a change `D = |Δl|`,
//!
//! ```text
//! D ≥ v²/a (trapezoid):  accelerate v/a,  coast (D − v²/a)/v,  decelerate v/a
//! D < v²/a (triangle):   accelerate √(D/a),  decelerate √(D/a)   (peak speed √(a D))
//! ```
//!
//! so the whole profile is a sequence of [`Piece`]s on which `l` is a polynomial of degree at
//! most 2: `l(t) = l₀ + l'₀ (t − t₀) + l'' (t − t₀)²/2`, with `l''` constant. `l` and `l'` are
//! continuous; `l''` jumps only at the pieces' ends (the [`RopeProfile::breakpoints`]). Before
//! the first move, between moves and after the last one the rope is still.

use serde::{Deserialize, Serialize};

/// One `[[hoist]]` move.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub struct HoistMove {
    /// The rope length this move ends at (m), > 0.
    pub rope_length: f64,
    /// Hoist speed limit (m/s), > 0.
    pub velocity: f64,
    /// Hoist acceleration limit (m/s²), > 0.
    pub acceleration: f64,
    /// When the move starts (s), ≥ 0; `None`: when the previous move ends (0 for the first).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start_time: Option<f64>,
}

impl HoistMove {
    /// A move to `rope_length` (m) at most `velocity` (m/s) and `acceleration` (m/s²),
    /// starting when the previous one ends.
    pub fn new(rope_length: f64, velocity: f64, acceleration: f64) -> Self {
        HoistMove {
            rope_length,
            velocity,
            acceleration,
            start_time: None,
        }
    }

    /// The same move, starting at `start_time` (s).
    pub fn starting_at(self, start_time: f64) -> Self {
        HoistMove {
            start_time: Some(start_time),
            ..self
        }
    }

    /// How long the move takes from `from` (m): the rest-to-rest time of the module docs.
    pub fn duration(&self, from: f64) -> f64 {
        let d = (self.rope_length - from).abs();
        let (v, a) = (self.velocity, self.acceleration);
        if d >= v * v / a {
            d / v + v / a
        } else {
            2.0 * (d / a).sqrt()
        }
    }
}

/// `l(t) = length + rate (t − start) + acceleration (t − start)²/2` on `[start, end]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// Start (s).
    pub start: f64,
    /// End (s).
    pub end: f64,
    /// `l(start)` (m).
    pub length: f64,
    /// `l'(start)` (m/s).
    pub rate: f64,
    /// `l''` on the piece (m/s²).
    pub acceleration: f64,
}

impl Piece {
    /// `(l, l', l'')` at `t` (extrapolated outside the piece).
    fn at(&self, t: f64) -> (f64, f64, f64) {
        let s = t - self.start;
        (
            self.length + self.rate * s + self.acceleration * s * s / 2.0,
            self.rate + self.acceleration * s,
            self.acceleration,
        )
    }
}

/// The rope length over time: the moving pieces of every hoist move, in time order; the rope
/// is still outside them.
#[derive(Debug, Clone, PartialEq)]
pub struct RopeProfile {
    initial: f64,
    pieces: Vec<Piece>,
    /// From when each move's final length is held (s), and that length (m).
    holds: Vec<(f64, f64)>,
}

impl RopeProfile {
    /// The profile from `initial` (m) at `t = 0` through `moves` in order. A move that would
    /// start before the previous one ends starts when it ends (validation refuses such files).
    pub fn new(initial: f64, moves: &[HoistMove]) -> Self {
        let (mut length, mut time) = (initial, 0.0f64);
        let (mut pieces, mut holds) = (Vec::new(), Vec::new());
        for m in moves {
            let start = m.start_time.unwrap_or(time).max(time);
            let d = m.rope_length - length;
            let (v, a, sign) = (m.velocity, m.acceleration, d.signum());
            // (duration, l' at its start, l'') of each phase.
            let phases = if d == 0.0 {
                vec![]
            } else if d.abs() >= v * v / a {
                vec![
                    (v / a, 0.0, sign * a),
                    ((d.abs() - v * v / a) / v, sign * v, 0.0),
                    (v / a, sign * v, -sign * a),
                ]
            } else {
                let ramp = (d.abs() / a).sqrt();
                vec![(ramp, 0.0, sign * a), (ramp, sign * a * ramp, -sign * a)]
            };
            let mut at = start;
            for (duration, rate, acceleration) in phases {
                if duration > 0.0 {
                    let piece = Piece {
                        start: at,
                        end: at + duration,
                        length,
                        rate,
                        acceleration,
                    };
                    length = piece.at(piece.end).0;
                    pieces.push(piece);
                    at += duration;
                }
            }
            length = m.rope_length;
            time = at;
            holds.push((time, length));
        }
        RopeProfile {
            initial,
            pieces,
            holds,
        }
    }

    /// The piece covering `t`, if the rope moves there (the earlier piece at a shared end).
    fn piece(&self, t: f64) -> Option<&Piece> {
        self.pieces.iter().find(|p| p.start <= t && t <= p.end)
    }

    /// The length still held at `t` outside the pieces (m).
    fn still_length(&self, t: f64) -> f64 {
        self.holds
            .iter()
            .rev()
            .find(|(from, _)| *from <= t)
            .map_or(self.initial, |(_, length)| *length)
    }

    /// `(l, l', l'')` at `t` (m, m/s, m/s²); at a breakpoint, `l''` of the piece ending there.
    pub fn at(&self, t: f64) -> (f64, f64, f64) {
        match self.piece(t) {
            Some(p) => p.at(t),
            None => (self.still_length(t), 0.0, 0.0),
        }
    }

    /// `l(t)` (m).
    pub fn length(&self, t: f64) -> f64 {
        self.at(t).0
    }

    /// The instants where `l''` may jump (the pieces' ends), in time order.
    pub fn breakpoints(&self) -> Vec<f64> {
        let mut points: Vec<f64> = self.pieces.iter().flat_map(|p| [p.start, p.end]).collect();
        points.dedup();
        points
    }

    /// Whether the rope is still throughout `[from, to]`.
    pub fn is_still(&self, from: f64, to: f64) -> bool {
        !self.pieces.iter().any(|p| p.start < to && p.end > from)
    }

    /// When the last move ends (s); 0 without hoisting.
    pub fn end_time(&self) -> f64 {
        self.holds.last().map_or(0.0, |(from, _)| *from)
    }

    /// The length at the start (m).
    pub fn initial_length(&self) -> f64 {
        self.initial
    }

    /// The length after the last move (m).
    pub fn final_length(&self) -> f64 {
        self.holds
            .last()
            .map_or(self.initial, |(_, length)| *length)
    }

    /// The shortest length the rope has (m): at a move's end or at the start, since `l` is
    /// monotone on each move.
    pub fn shortest(&self) -> f64 {
        self.holds
            .iter()
            .map(|(_, length)| *length)
            .fold(self.initial, f64::min)
    }

    /// The largest `|l'|` (m/s) and `|l''|` (m/s²) of the profile.
    pub fn fastest(&self) -> (f64, f64) {
        self.pieces.iter().fold((0.0f64, 0.0f64), |(v, a), p| {
            (
                v.max(p.rate.abs()).max(p.at(p.end).1.abs()),
                a.max(p.acceleration.abs()),
            )
        })
    }

    /// Whether there is any move at all.
    pub fn moves(&self) -> bool {
        !self.pieces.is_empty()
    }

    /// The profile from `t0` on, with `t0` as its `t = 0`: `l(t) = l_self(t0 + t)`. A piece
    /// under way at `t0` starts at 0 from its state there; the pieces and holds before `t0`
    /// are gone.
    pub fn after(&self, t0: f64) -> Self {
        let pieces = self
            .pieces
            .iter()
            .filter(|p| p.end > t0)
            .map(|p| {
                let (length, rate, acceleration) = p.at(p.start.max(t0));
                Piece {
                    start: (p.start - t0).max(0.0),
                    end: p.end - t0,
                    length,
                    rate,
                    acceleration,
                }
            })
            .collect();
        RopeProfile {
            initial: self.length(t0),
            pieces,
            holds: self
                .holds
                .iter()
                .filter(|(from, _)| *from > t0)
                .map(|(from, length)| (from - t0, *length))
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_profile_after_a_time_is_the_profile_from_then_on() {
        // Lift 3 m to 1 m, then lower to 2.5 m from t = 6 s; seen from inside each phase.
        let moves = [
            HoistMove::new(1.0, 0.5, 0.5),
            HoistMove::new(2.5, 0.5, 0.5).starting_at(6.0),
        ];
        let profile = RopeProfile::new(3.0, &moves);
        for t0 in [0.0, 0.4, 1.0, 2.5, 4.9, 5.5, 6.0, 7.3, 20.0] {
            let after = profile.after(t0);
            assert_eq!(after.initial_length(), profile.length(t0));
            for i in 0..=300 {
                let t = i as f64 * 0.05;
                let (a, b) = (after.at(t), profile.at(t0 + t));
                for (x, y) in [(a.0, b.0), (a.1, b.1)] {
                    assert!((x - y).abs() < 1e-12, "t0 = {t0}, t = {t}: {a:?} vs {b:?}");
                }
            }
            assert_eq!(after.final_length(), 2.5);
            assert!((after.end_time() - (profile.end_time() - t0).max(0.0)).abs() < 1e-12);
        }
        assert!(!profile.after(20.0).moves());
    }

    #[test]
    fn a_long_lift_is_a_trapezoid_and_a_short_one_a_triangle() {
        // 3 m to 1 m at 0.5 m/s and 0.5 m/s²: 1 s up to speed (0.25 m), 3 s coasting (1.5 m),
        // 1 s down (0.25 m): 5 s.
        let lift = HoistMove::new(1.0, 0.5, 0.5);
        assert!((lift.duration(3.0) - 5.0).abs() < 1e-12);
        let p = RopeProfile::new(3.0, &[lift]);
        assert!((p.end_time() - 5.0).abs() < 1e-12);
        assert_eq!(p.breakpoints(), vec![0.0, 1.0, 4.0, 5.0]);
        assert!((p.length(1.0) - 2.75).abs() < 1e-12);
        assert!((p.length(4.0) - 1.25).abs() < 1e-12);
        assert!((p.length(5.0) - 1.0).abs() < 1e-12);
        assert_eq!(p.at(2.0).1, -0.5);
        assert_eq!(p.at(9.0), (1.0, 0.0, 0.0));
        assert_eq!((p.shortest(), p.final_length()), (1.0, 1.0));
        assert_eq!(p.fastest(), (0.5, 0.5));
        // 0.1 m at the same limits: 2 √(0.1/0.5) s, peak √(0.05) m/s.
        let p = RopeProfile::new(1.0, &[HoistMove::new(1.1, 0.5, 0.5)]);
        let ramp = 0.2f64.sqrt();
        assert!((p.end_time() - 2.0 * ramp).abs() < 1e-12);
        assert!((p.at(ramp).1 - 0.05f64.sqrt()).abs() < 1e-12);
        assert!((p.length(2.0 * ramp) - 1.1).abs() < 1e-12);
    }

    #[test]
    fn moves_follow_each_other_or_their_start_time() {
        let p = RopeProfile::new(
            3.0,
            &[
                HoistMove::new(1.0, 0.5, 0.5),
                HoistMove::new(2.0, 1.0, 1.0).starting_at(8.0),
                HoistMove::new(2.5, 1.0, 1.0),
            ],
        );
        // Still between 5 s and 8 s, lowered 1 m in 2 s, then 0.5 m in 2 √0.5 s.
        assert!(p.is_still(5.0, 8.0) && !p.is_still(4.9, 8.0));
        assert_eq!(p.at(6.5), (1.0, 0.0, 0.0));
        assert!((p.length(10.0) - 2.0).abs() < 1e-12);
        assert!((p.end_time() - (10.0 + 2.0 * 0.5f64.sqrt())).abs() < 1e-12);
        assert!((p.final_length() - 2.5).abs() < 1e-12);
        // l and l' are continuous at every breakpoint.
        for t in p.breakpoints() {
            let (before, after) = (p.at(t - 1e-9), p.at(t + 1e-9));
            assert!((before.0 - after.0).abs() < 1e-8, "{t}");
            assert!((before.1 - after.1).abs() < 1e-8, "{t}");
        }
        // A move to the length the rope already has takes no time.
        let p = RopeProfile::new(2.0, &[HoistMove::new(2.0, 1.0, 1.0)]);
        assert!(!p.moves() && p.end_time() == 0.0);
    }
}
