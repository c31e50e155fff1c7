//! The planned trolley motion as the simulation reads it: on each sample interval a
//! polynomial in the time `τ` since the interval began.
//!
//! A plan holds its model's input over `[t_k, t_{k+1})` ([`crate::analysis::motion::Motion`]): on
//! interval `k` the acceleration is `a_d(τ) = a_k + j_k τ` (`j_k = 0` in the acceleration
//! model), so
//!
//! ```text
//! v_d(τ) = v_k + a_k τ + j_k τ²/2,   x_d(τ) = x_k + v_k τ + a_k τ²/2 + j_k τ³/6,
//! ```
//!
//! with `(x_k, v_k)` the motion's state at `t_k` ([`crate::analysis::motion::Motion::segment_starts`]).
//! After the last interval the trolley rests: `a_d = 0`, `x_d = x_N + v_N (t − t_N)`.
//!
//! [`Reference::at`] evaluates interval `k` on the closed interval `0 ≤ τ ≤ T`: at `τ = T` it
//! gives the interval's own left limit, where [`crate::analysis::motion::Motion::acceleration_at`]
//! would already read the next interval. That is what keeps the input of every RK4 step
//! smooth; at interior times the two agree (see the tests).

use crate::analysis::motion::Motion;
use crate::crane::trajectory::Trajectory;
use crate::problem::Crane;

/// Where the plan wants the trolley: position (m), velocity (m/s), acceleration (m/s²).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Setpoint {
    /// `x_d`.
    pub x: f64,
    /// `v_d`.
    pub v: f64,
    /// `a_d`.
    pub a: f64,
}

/// The planned motion, interval by interval.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    sample_period: f64,
    /// `(x_k, v_k, a_k, j_k)` for `k = 0 … N−1`.
    intervals: Vec<[f64; 4]>,
    /// `(x_N, v_N)`: where the motion comes to rest.
    end: [f64; 2],
}

impl Reference {
    /// The motion of a planned trajectory sampled at `sample_period`
    /// ([`Motion::from_trajectory`]).
    pub fn new(trajectory: &Trajectory, sample_period: f64, crane: &Crane) -> Self {
        let motion = Motion::from_trajectory(trajectory);
        let starts = motion.segment_starts(crane);
        let intervals = motion
            .segments
            .iter()
            .zip(&starts)
            .map(|(seg, s)| [s.x, s.v, seg.acceleration, seg.jerk])
            .collect();
        let last = starts.last().copied().unwrap_or(motion.start);
        Reference {
            sample_period,
            intervals,
            end: [last.x, last.v],
        }
    }

    /// Number of planned intervals `N`; from `t_N` on the trolley rests.
    pub fn samples(&self) -> usize {
        self.intervals.len()
    }

    /// The setpoint `τ` into interval `k` (`0 ≤ τ ≤ T`); for `k ≥ N`, the rest after the
    /// motion, `(k − N) T + τ` after it ended.
    pub fn at(&self, k: usize, tau: f64) -> Setpoint {
        match self.intervals.get(k) {
            Some(&[x, v, a, j]) => Setpoint {
                x: x + tau * (v + tau * (a / 2.0 + tau * j / 6.0)),
                v: v + tau * (a + tau * j / 2.0),
                a: a + j * tau,
            },
            None => {
                let since = (k - self.samples()) as f64 * self.sample_period + tau;
                Setpoint {
                    x: self.end[0] + self.end[1] * since,
                    v: self.end[1],
                    a: 0.0,
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::motion::Segment;
    use crate::crane::closed_form::CraneState;

    #[test]
    fn interior_times_agree_with_the_motion_and_the_end_is_the_left_limit() {
        let crane = Crane::new(1.2, 9.8);
        let motion = Motion {
            start: CraneState {
                v: 0.3,
                a: 0.5,
                ..Default::default()
            },
            payload: (0.0, 0.0),
            segments: vec![
                Segment {
                    duration: 0.1,
                    acceleration: 0.5,
                    jerk: 1.0,
                },
                Segment {
                    duration: 0.1,
                    acceleration: 0.7,
                    jerk: -3.0,
                },
            ],
        };
        let tr = motion.sample(0.1, 0.2, &crane, true);
        let r = Reference::new(&tr, 0.1, &crane);
        assert_eq!(r.samples(), 2);
        for (k, tau) in [(0, 0.0), (0, 0.037), (1, 0.05), (1, 0.0999), (3, 0.02)] {
            let t = k as f64 * 0.1 + tau;
            let s = motion.state_at(t, &crane);
            let (a, _) = motion.acceleration_at(t);
            let p = r.at(k, tau);
            assert!(
                (p.x - s.x).abs() < 1e-14 && (p.v - s.v).abs() < 1e-14,
                "{k} {tau}"
            );
            assert!((p.a - a).abs() < 1e-14, "{k} {tau}: {} vs {a}", p.a);
        }
        // At τ = T interval 0 reads its own end (0.5 + 1·0.1), not the next interval's 0.7.
        assert!((r.at(0, 0.1).a - 0.6).abs() < 1e-14);
        assert!((r.at(1, 0.1).a - 0.4).abs() < 1e-14);
        assert!((motion.acceleration_at(0.2).0 - 0.0).abs() < 1e-14);
    }
}
