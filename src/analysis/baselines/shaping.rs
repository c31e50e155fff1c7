//! Input shaping (Singer and Seering, 1990): convolve a rigid-body acceleration profile with
//! positive impulses that cancel the residual swing at the pendulum frequency `w = √(g/l)`.
//!
//! * ZV: amplitudes `1/2, 1/2` at `0, π/w`;
//! * ZVD: `1/4, 1/2, 1/4` at `0, π/w, 2π/w` (zero vibration and zero derivative: robust to
//!   rope-length errors);
//! * EI (extra insensitive, Singhose, Seering, Singer 1994): `(1+V)/4, (1−V)/2, (1+V)/4` at
//!   `0, π/w, 2π/w`, which leaves the fraction `V` of the unshaped vibration at `w` itself
//!   and in exchange keeps it below `V` over a wider band of frequencies than ZVD.
//!
//! The shaped acceleration is `a_s(t) = Σ A_i a(t − τ_i)` with `Σ A_i = 1`, `A_i > 0`. The
//! displacement is unchanged, and as a convex combination of shifted copies `|v|`, `|a|` and
//! `|j|` stay within the rigid profile's limits. The move takes `τ_last` longer. The swing during
//! the move is whatever it is; [`crate::analysis::metrics`] measures it.
//!
//! On the double pendulum the shaper is applied once per normal mode (two-mode shaping: the
//! shaper at the slow mode convolved with the shaper at the fast mode), which cancels both
//! modes' residual swing and adds both delays.
//!
//! Reference: N. C. Singer, W. P. Seering, "Preshaping command inputs to reduce system
//! vibration", ASME J. Dyn. Sys. Meas. Control 112 (1990).

use super::rigid_body::rigid_body_motion;
use super::Unavailable;
use crate::analysis::motion::{Motion, Segment};
use crate::crane::double_pendulum::DoublePendulum;
use crate::problem::Problem;

/// A shaper: impulses `(time, amplitude)` for a pendulum of natural frequency `w` (rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Shaper {
    /// Zero vibration.
    Zv,
    /// Zero vibration and derivative.
    Zvd,
    /// Extra insensitive, with the vibration tolerance `V` in `(0, 1)`: the fraction of the
    /// unshaped vibration it may leave.
    Ei(f64),
}

impl Shaper {
    /// The method's name in reports: `zv`, `zvd`.
    pub fn name(self) -> &'static str {
        match self {
            Shaper::Zv => "zv",
            Shaper::Zvd => "zvd",
            Shaper::Ei(_) => "ei",
        }
    }

    /// The two-mode shaper's name in reports: `zv-zv`, `zvd-zvd`.
    pub fn two_mode_name(self) -> &'static str {
        match self {
            Shaper::Zv => "zv-zv",
            Shaper::Zvd => "zvd-zvd",
            Shaper::Ei(_) => "ei-ei",
        }
    }

    /// The impulses for natural frequency `w`.
    pub fn impulses(self, w: f64) -> Vec<(f64, f64)> {
        let half = std::f64::consts::PI / w;
        match self {
            Shaper::Zv => vec![(0.0, 0.5), (half, 0.5)],
            Shaper::Zvd => vec![(0.0, 0.25), (half, 0.5), (2.0 * half, 0.25)],
            Shaper::Ei(v) => vec![
                (0.0, (1.0 + v) / 4.0),
                (half, (1.0 - v) / 2.0),
                (2.0 * half, (1.0 + v) / 4.0),
            ],
        }
    }
}

/// The rigid-body move of `problem` shaped by `shaper`, once per swing mode of its crane.
pub fn shaped_motion(problem: &Problem, shaper: Shaper) -> Result<Motion, Unavailable> {
    let rigid = rigid_body_motion(problem)?;
    let frequencies = match DoublePendulum::of(&problem.crane) {
        Some(double) => double.mode_frequencies().to_vec(),
        None => vec![problem.crane.fastest_mode()],
    };
    Ok(frequencies
        .into_iter()
        .fold(rigid, |motion, w| convolve(&motion, &shaper.impulses(w))))
}

/// `Σ A_i a(t − τ_i)`, piecewise linear again: breakpoints are the rigid profile's shifted by
/// every `τ_i`; on each piece the acceleration and jerk are the weighted sums, read at the
/// piece's midpoint (a breakpoint itself may round to either side of a shifted edge).
pub fn convolve(motion: &Motion, impulses: &[(f64, f64)]) -> Motion {
    let mut edges = vec![0.0];
    for seg in &motion.segments {
        let end = edges.last().copied().unwrap_or(0.0);
        edges.push(end + seg.duration);
    }
    let mut breaks: Vec<f64> = impulses
        .iter()
        .flat_map(|&(tau, _)| edges.iter().map(move |e| e + tau))
        .collect();
    breaks.sort_by(f64::total_cmp);
    breaks.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    let segments = breaks
        .windows(2)
        .map(|w| {
            let (duration, mid) = (w[1] - w[0], 0.5 * (w[0] + w[1]));
            let (a_mid, j) = impulses.iter().fold((0.0, 0.0), |(a, j), &(tau, amp)| {
                let (ai, ji) = motion.acceleration_at(mid - tau);
                (a + amp * ai, j + amp * ji)
            });
            Segment {
                duration,
                acceleration: a_mid - j * duration / 2.0,
                jerk: j,
            }
        })
        .collect();
    Motion {
        start: motion.start,
        payload: motion.payload,
        segments,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::metrics::measure;
    use crate::problem::paper_simulation;

    fn problem(jerk: Option<f64>) -> Problem {
        let mut p = paper_simulation();
        p.limits.jerk = jerk;
        p
    }

    #[test]
    fn shaped_moves_cancel_the_residual_swing_and_keep_the_limits() {
        for jerk in [None, Some(2.0)] {
            let p = problem(jerk);
            let rigid = measure(&rigid_body_motion(&p).unwrap(), &p.crane);
            for shaper in [Shaper::Zv, Shaper::Zvd] {
                let motion = shaped_motion(&p, shaper).unwrap();
                let m = measure(&motion, &p.crane);
                let end = motion.state_at(m.arrival_time, &p.crane);
                assert!(
                    (end.x - 10.0).abs() < 1e-9 && end.v.abs() < 1e-12,
                    "{shaper:?} {jerk:?} {end:?}"
                );
                assert!(
                    m.residual_swing < 1e-12,
                    "{shaper:?} {jerk:?}: {}",
                    m.residual_swing
                );
                let delay = shaper.impulses(p.swing_frequency()).last().unwrap().0;
                assert!((m.arrival_time - rigid.arrival_time - delay).abs() < 1e-9);
                assert!(m.max_velocity <= 2.0 + 1e-12 && m.max_acceleration <= 1.0 + 1e-12);
                assert_eq!(m.max_jerk.is_some(), jerk.is_some());
            }
        }
    }
}
