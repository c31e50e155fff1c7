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
//!   solves it for the sign of its margin only, together with its neighbour below.
//!
//! It is a guess, never trusted: the bracket keeps only what probes showed, candidates are
//! clamped inside it, and after [`MAX_GUESSES`] probes, or when a probe says nothing about the
//! margin (the target out of reach whatever the limits), it bisects. With a moving start the
//! start's own state can bind, and `t*` is flat in `N` once feasible: then only the
//! infeasible probes are extrapolated, with bisection whenever that overshoots twice.

use super::{bounds, Bracket, HorizonOracle, Precision, Probe};
use crate::planner::lp::{LpAnswer, LpBackend};
use crate::problem::Problem;

/// Interpolated probes before falling back to bisection.
pub const MAX_GUESSES: usize = 8;
/// A guess interpolated within this many samples of a probe, or within `N /`
/// [`NEAR_FRACTION`], is taken as a certification probe, solved only for the sign of its
/// margin ([`LpBackend::solve_for_sign`]). On the paper's simulation cases the
/// interpolation from the first probe on the problem's grid, 4 to 14 samples away, gives
/// `N*` itself (T = 0.02 to 0.005 s); on the experiment cases and the jerk case at the finest
/// periods it falls 1 to 5 samples short (`φ` is convex there).
pub const NEAR: usize = 8;
/// See [`NEAR`].
pub const NEAR_FRACTION: usize = 50;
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
    calibration_solves: usize,
}

/// The margin LP of `problem` at `samples` on the grid of period `factor · T`.
fn coarse_lp(
    problem: &Problem,
    factor: usize,
    samples: usize,
    backend: &dyn LpBackend,
) -> LpAnswer {
    let mut coarse = problem.clone();
    coarse.planner.sample_period *= factor as f64;
    HorizonOracle::new(&coarse, backend)
        .solve(samples, Precision::Margin)
        .1
}

impl Secant {
    /// The model, calibrated by one LP on a coarse grid when the horizon is long.
    pub fn new(problem: &Problem, backend: &dyn LpBackend) -> Self {
        let length = (problem.target.position - problem.start.position).abs();
        let t = problem.planner.sample_period;
        let mut this = Secant {
            cruise_rate: problem.limits.velocity * t / length,
            points: Vec::new(),
            probed: Vec::new(),
            misses: 0,
            before: (0, false),
            from_rest: problem.start.is_at_rest(),
            blind: false,
            step: 1,
            calibration_solves: 0,
        };
        let lower = bounds::lower_bound_samples(problem);
        // The coarse period stays within a quarter of the pendulum period, like any other.
        let quarter = std::f64::consts::FRAC_PI_2 / problem.swing_frequency();
        let factor = (lower / CALIBRATION_SAMPLES).min((quarter / t).floor() as usize);
        if factor >= 2 {
            let coarse = lower.div_ceil(factor);
            this.calibration_solves = 1;
            if let LpAnswer::Margin { margin, .. } = coarse_lp(problem, factor, coarse, backend) {
                if margin > -1.0 && margin.is_finite() {
                    this.points.push((coarse * factor, 1.0 / (1.0 + margin)));
                }
            }
        }
        this
    }

    /// LPs solved on the coarse grid (not probes of the search).
    pub fn calibration_solves(&self) -> usize {
        self.calibration_solves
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
        let guess = (!self.blind && self.points.len() < MAX_GUESSES)
            .then(|| self.root(bracket))
            .flatten();
        match (guess, &bracket.hi) {
            (Some((root, interpolated)), _) => {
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
        let infeasible: Vec<_> = self.points.iter().filter(|p| p.1 < 1.0).collect();
        let feasible_twice =
            matches!(self.points.as_slice(), [.., a, b] if a.1 >= 1.0 && b.1 >= 1.0);
        let line = match (flat, infeasible.as_slice()) {
            (true, _) if feasible_twice => return None,
            (true, [.., a, b]) => Some((**a, **b)),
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
            (_, Some(&(n, f))) => (n as f64 + (1.0 - f) / self.cruise_rate, false),
            _ => (bracket.lo as f64 + 1.0, false),
        };
        let root = root.ceil();
        (root.is_finite() && root >= 0.0 && root < usize::MAX as f64)
            .then_some((root as usize, interpolated))
    }
}
