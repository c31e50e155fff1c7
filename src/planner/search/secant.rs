//! The next horizon by interpolating the margin, instead of blind bisection.
//!
//! Every probe returns the margin `t*(N)`: the relative relaxation of all limits at once that
//! makes `N` samples just feasible. For a move from rest, scaling a motion by `1 + t` scales
//! its swing, velocity, acceleration and jerk alike (the model is linear), so
//! `φ(N) = 1 / (1 + t*(N))` is the fraction of the move the crane can make in `N` samples,
//! and `N*` is the least `N` with `φ(N) ≥ 1`. `φ` grows by about `v_max T / L` per sample
//! (one more sample at cruise speed), a little more near `N*` on the paper's cases. So:
//!
//! * the first probe is on a coarser grid ([`CALIBRATION_SAMPLES`]), at the rigid-body bound;
//! * after one probe, step by `(1 − φ) L / (v_max T)` samples;
//! * after two, interpolate `φ` linearly through the bracket's ends when both are probed
//!   (regula falsi), else through the last two probes;
//! * round the root up (the first `N` predicted feasible); the search then probes `N* − 1`;
//! * a guess interpolated near a probe ([`NEAR`]) is most likely `N*` or `N* − 1`: the search
//!   solves it for the sign of its margin only, together with its neighbour below;
//! * once a horizon is feasible, the other steps are solved to a percent of their margin
//!   ([`Precision::Rough`]: the interpolation needs no more); before, the plateau test
//!   ([`FLAT_SHORTFALL`]) compares two margins to 0.2 %, and they are solved to 0.1 %.
//!
//! It is a guess, never trusted: the bracket keeps only what probes showed, candidates are
//! clamped inside it (and in the jerk model, until one is feasible, to [`MAX_GROWTH`] times
//! the largest infeasible one), and after [`MAX_GUESSES`] probes, or when a probe says nothing about the
//! margin (the target out of reach whatever the limits), it bisects. With a moving start the
//! start's own state can bind, and `t*` is flat in `N` once feasible: then only the
//! infeasible probes of the problem's own grid are extrapolated (their margins fall about in
//! proportion to the distance to `N*`), with bisection until there are two.

use super::{bounds, Bracket, HorizonOracle, Precision, Probe, SearchFailure};
use crate::problem::Problem;

/// Interpolated probes before falling back to bisection.
pub const MAX_GUESSES: usize = 16;
/// A guess interpolated within this many samples of a probe, or within `N /`
/// [`NEAR_FRACTION`], is taken as a certification probe, solved only for the sign of its
/// margin ([`crate::planner::lp::LpBackend::solve_for_sign`]). On the paper's simulation cases the
/// interpolation from the first probe on the problem's grid, 4 to 14 samples away, gives
/// `N*` itself (T = 0.02 to 0.005 s); on the experiment cases and the jerk case at the finest
/// periods it falls 1 to 5 samples short (`φ` is convex there).
pub const NEAR: usize = 8;
/// See [`NEAR`].
pub const NEAR_FRACTION: usize = 50;
/// In the jerk model, until a probe is feasible, a guess is at most this many times the
/// largest infeasible horizon. The one-probe model is a rigid body without a jerk limit
/// (`φ` growing as `N²`); where the jerk binds, `φ` grows as `N³` and the model overshoots
/// (a margin of 2.4e4 at 36 samples predicted 5595 for an `N*` of 265), and an LP that far
/// above `N*` costs seconds where the ones near it cost milliseconds. In the acceleration
/// model the same guess is sharp (4861 → 26 000 for an `N*` of 26 084 with every limit at
/// 1e6), and capping it would only add LPs.
pub const MAX_GROWTH: usize = 4;
/// Two infeasible margins on the problem's grid within this fraction of each other (twice
/// the accuracy of each, [`crate::planner::lp::structured::MARGIN_ACCURACY`]) mean the
/// shortfall does not depend on the horizon: what binds is the start's own state (a swing or
/// a speed it cannot shed in time whatever comes after), and no horizon short of the cap is
/// worth an LP. The next probe is then the far end of the bracket, past [`MAX_GROWTH`]: its
/// LP proves "no plan" if the plateau holds, and only moves the bracket if it does not. A
/// soak case (seed 505, case 1594: 0.0186 m with a moving start, margin 6.161e-2 from 8399
/// samples to the 40 000-sample cap) probed 36 700, 36 702, 36 706 and 36 714 on the way.
pub const FLAT_SHORTFALL: f64 = 2e-3;
/// The first probe only calibrates `φ`, so it is solved on a grid `k` times coarser, with
/// `k` the largest factor leaving at least this many samples at the rigid-body bound and the
/// period within a quarter of the pendulum's (none when that is `k < 2`). `φ` at the same time differs between grids by the cost of the
/// coarser staircase, a fraction of a sample (on the paper's case, measured at 0.1 s
/// against 0.02 s: 0.0015, where one sample is 0.0047).
pub const CALIBRATION_SAMPLES: usize = 32;

/// The probes so far, as `(N, φ(N))`.
pub struct Secant {
    /// `φ` gained per sample at cruise speed, `v_max T / L`.
    cruise_rate: f64,
    /// Move length `L` (m), velocity limit (m/s) and sample period (s), for the rigid-body
    /// model of one probe ([`Secant::one_point`]).
    length: f64,
    v_max: f64,
    period: f64,
    points: Vec<(usize, f64)>,
    /// The horizons probed (on the problem's own grid).
    probed: Vec<usize>,
    /// Probes in a row solved for their sign only that came out unexpected.
    misses: usize,
    /// The misses before the last probe, and whether it (or the first of its pair) missed.
    before: (usize, bool),
    /// The start is at rest: `φ` scales (see the module docs), guesses are sharp.
    from_rest: bool,
    blind: bool,
    /// Gallop step once guessing is over and nothing is feasible yet.
    step: usize,
    /// How many of `points` come from the coarse calibration grid (0 or 1, first).
    calibration_points: usize,
    /// The jerk model ([`MAX_GROWTH`]).
    jerk: bool,
}

impl Secant {
    /// The model, calibrated by one LP on a coarse grid when the horizon is long (solved by
    /// `oracle`'s first backend, counted in its budget).
    pub fn new(problem: &Problem, oracle: &HorizonOracle) -> Result<Self, SearchFailure> {
        let t = problem.planner.sample_period;
        // A velocity target's margin grows by about `a_max T / |Δv|` a sample, as a
        // position's by `v_max T / L` at cruise; a swinging start at `v_f` itself needs about
        // one pendulum period, the change `a_max 2π/w` takes.
        let (length, cruise_rate) = match problem.target.position {
            Some(x_f) => {
                let length = (x_f - problem.start.position).abs();
                (length, problem.limits.velocity * t / length)
            }
            None => {
                let a_max = problem.limits.acceleration;
                let period = std::f64::consts::TAU / problem.swing_frequency();
                let dv = problem.target.end_velocity() - problem.start.velocity;
                (0.0, a_max * t / dv.abs().max(a_max * period))
            }
        };
        let mut this = Secant {
            cruise_rate,
            length,
            v_max: problem.limits.velocity,
            period: t,
            points: Vec::new(),
            probed: Vec::new(),
            misses: 0,
            before: (0, false),
            from_rest: problem.start.is_at_rest() && !problem.target.is_velocity(),
            blind: false,
            step: 1,
            calibration_points: 0,
            jerk: problem.limits.jerk.is_some(),
        };
        let lower = bounds::lower_bound_samples(problem);
        // The coarse period stays within a quarter of the pendulum period, like any other.
        let quarter = std::f64::consts::FRAC_PI_2 / problem.swing_frequency();
        let factor = (lower / CALIBRATION_SAMPLES).min((quarter / t).floor() as usize);
        if factor >= 2 {
            let samples = lower.div_ceil(factor);
            let mut coarse = problem.clone();
            coarse.planner.sample_period *= factor as f64;
            let calibration = HorizonOracle::new(&coarse, oracle.backends(), oracle.work());
            if let Some(margin) = calibration.margin(samples)? {
                if margin > -1.0 && margin.is_finite() {
                    this.points.push((samples * factor, 1.0 / (1.0 + margin)));
                    this.calibration_points = 1;
                }
            }
        }
        Ok(this)
    }

    /// Whether the next probe may be solved for its sign only: from rest (elsewhere `t*`
    /// can be flat in `N` and every value counts), and not right after such a probe came out
    /// on the side the model did not expect (the guess was off; a bound would mislead it),
    /// unless the probe is `adjacent` to an end of the bracket and only one miss came
    /// before: there a feasible answer ends the search whatever its margin.
    pub fn may_decide_sign_only(&self, adjacent: bool) -> bool {
        self.from_rest && (self.misses == 0 || (adjacent && self.misses == 1))
    }

    /// Records what a probe at `samples` showed, solved to `precision`, when the model
    /// expected it feasible or not (`expected`); `pair_second` when it was solved together
    /// with the probe recorded just before. A margin solved for its sign only is a bound,
    /// kept out of the interpolation.
    pub fn record(
        &mut self,
        samples: usize,
        probe: &Probe,
        precision: Precision,
        expected: bool,
        pair_second: bool,
    ) {
        self.probed.push(samples);
        let feasible = matches!(probe, Probe::Feasible { .. });
        let missed = precision == Precision::Sign && feasible != expected;
        // A pair solved together counts as one probe: a miss of either is one miss.
        if !pair_second {
            self.before = (self.misses, false);
        }
        let missed = missed || self.before.1;
        self.before.1 = missed;
        self.misses = if missed { self.before.0 + 1 } else { 0 };
        if precision == Precision::Sign {
            return;
        }
        let margin = match probe {
            Probe::Feasible { slack, .. } => Some(-slack),
            Probe::Infeasible(e) => e.limit_shortfall,
        };
        match margin {
            Some(t) if t > -1.0 && t.is_finite() => self.points.push((samples, 1.0 / (1.0 + t))),
            _ => self.blind = true,
        }
    }

    /// The next horizon to probe (the caller clamps it into the bracket), and whether it
    /// was interpolated near a probe ([`NEAR`]): then it is most likely `N*` or `N* − 1`,
    /// and the sign of its margin is all the search needs.
    pub(crate) fn next(&mut self, bracket: &Bracket) -> (usize, bool) {
        if bracket.hi.is_none() && self.flat_shortfall() {
            return (usize::MAX, false);
        }
        let guess = (!self.blind && self.points.len() < MAX_GUESSES)
            .then(|| self.root(bracket))
            .flatten();
        match (guess, &bracket.hi) {
            (Some((root, interpolated)), hi) => {
                let limit = bracket.lo.saturating_mul(MAX_GROWTH).max(bracket.lo + NEAR);
                if self.jerk && hi.is_none() && root > limit {
                    return (limit, false);
                }
                let reach = NEAR.max(root / NEAR_FRACTION);
                let near = self.probed.iter().any(|&n| n.abs_diff(root) <= reach);
                (root, interpolated && near)
            }
            (None, Some(_)) => (bracket.lo + (bracket.hi_samples() - bracket.lo) / 2, false),
            (None, None) => {
                self.step = self.step.saturating_mul(2);
                (bracket.lo.saturating_add(self.step), false)
            }
        }
    }

    /// Whether the last two margins on the problem's grid are infeasible, at different
    /// horizons, and equal within [`FLAT_SHORTFALL`].
    fn flat_shortfall(&self) -> bool {
        match self.points[self.calibration_points..] {
            [.., (n0, f0), (n1, f1)] if n0 != n1 && f0 < 1.0 && f1 < 1.0 => {
                let (t0, t1) = (1.0 / f0 - 1.0, 1.0 / f1 - 1.0);
                (t0 - t1).abs() <= FLAT_SHORTFALL * t0.abs().max(t1.abs())
            }
            _ => false,
        }
    }

    /// The horizon predicted from one probe `φ(n) = f`. From rest, `f L` is the longest move
    /// that fits in `τ_0 = n T`; read as a rigid-body move at `v_max` and an effective
    /// acceleration `A` (what the swing and acceleration limits allow together), it gives `A`:
    /// `A = 4 f L / τ_0²` when the peak `2 f L / τ_0` stays below `v_max` (a triangle),
    /// else `A = v_max² / (v_max τ_0 − f L)` (a trapezoid). The full move then takes
    /// [`bounds::rest_to_rest_time`]`(L, v_max, A)`. On a cruise-limited move this is the
    /// step at the cruise rate `v_max T / L`; where the velocity limit never binds, `φ` grows
    /// with `N²` and the step is `n/√f − n`. With a moving start `φ` is no such fraction, and
    /// the step is the cruise rate's.
    fn one_point(&self, n: usize, f: f64) -> f64 {
        let cruise = n as f64 + (1.0 - f) / self.cruise_rate;
        if !(self.from_rest && f > 0.0 && f < 1.0) {
            return cruise;
        }
        let (tau, reach) = (n as f64 * self.period, f * self.length);
        let a = if 2.0 * reach / tau <= self.v_max {
            4.0 * reach / (tau * tau)
        } else {
            self.v_max * self.v_max / (self.v_max * tau - reach)
        };
        let seconds = bounds::rest_to_rest_time(self.length, self.v_max, a);
        if seconds.is_finite() && a > 0.0 {
            seconds / self.period
        } else {
            cruise
        }
    }

    /// On a flat feasible side, where the margin `t = 1/φ − 1` of two infeasible probes,
    /// extrapolated linearly, reaches 0; `None` (bisect) when that is at or past the feasible
    /// end of the bracket, where the model has nothing to say.
    fn flat_root(
        &self,
        (n0, f0): (usize, f64),
        (n1, f1): (usize, f64),
        bracket: &Bracket,
    ) -> Option<(usize, bool)> {
        let (t0, t1) = (1.0 / f0 - 1.0, 1.0 / f1 - 1.0);
        if n0 == n1 || t0 == t1 {
            return None;
        }
        let root = (n1 as f64 + t1 * (n1 as f64 - n0 as f64) / (t0 - t1)).ceil();
        (root.is_finite() && root > bracket.lo as f64 && root < bracket.hi_samples() as f64)
            .then_some((root as usize, true))
    }

    /// The least `N` predicted to have `φ(N) ≥ 1`, if the model gives one, and whether it
    /// was interpolated through two points (not stepped from one at the cruise rate).
    fn root(&self, bracket: &Bracket) -> Option<(usize, bool)> {
        let feasible: Vec<_> = self.points.iter().filter(|p| p.1 >= 1.0).collect();
        // A flat feasible side (the start's own state binding) says nothing about where it
        // begins: extrapolate the infeasible side instead, and bisect when there is only one
        // infeasible probe or the last two probes were both feasible.
        let flat = feasible.windows(2).any(|w| {
            let (a, b) = (w[0], w[1]);
            (a.1 - b.1).abs() < 0.25 * self.cruise_rate * a.0.abs_diff(b.0) as f64
        });
        let at = |n: usize| self.points.iter().rev().find(|p| p.0 == n).copied();
        let ends = bracket
            .hi
            .as_ref()
            .and_then(|hi| Some((at(bracket.lo)?, at(hi.samples)?)));
        // On a flat side only the infeasible probes of the problem's own grid say where the
        // feasible side begins (the calibration's grid differs): their margins fall about in
        // proportion to the distance to N*.
        let infeasible: Vec<_> = self.points[self.calibration_points..]
            .iter()
            .filter(|p| p.1 < 1.0)
            .collect();
        let line = match (flat, infeasible.as_slice()) {
            (true, [.., a, b]) => return self.flat_root(**a, **b, bracket),
            (true, _) => return None,
            (false, _) => ends.or(match self.points.as_slice() {
                [.., a, b] => Some((*a, *b)),
                _ => None,
            }),
        };
        let (root, interpolated) = match (line, self.points.last()) {
            (Some(((n0, f0), (n1, f1))), _) if n0 != n1 && f1 != f0 => {
                let root = n0 as f64 + (1.0 - f0) * (n1 as f64 - n0 as f64) / (f1 - f0);
                (root, true)
            }
            (_, Some(&(n, f))) => (self.one_point(n, f), false),
            _ => (bracket.lo as f64 + 1.0, false),
        };
        let root = root.ceil();
        (root.is_finite() && root >= 0.0 && root < usize::MAX as f64)
            .then_some((root as usize, interpolated))
    }
}
