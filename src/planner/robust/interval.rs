//! The proof that a plan holds for every rope length of a range, not only the lengths its LP
//! held: the linearized pendulum's response in closed form at a grid of lengths, and a
//! bound on how fast that response can change between them.
//!
//! With `w = √(g/l)` the linearized pendulum `θ'' + w² θ = −(w²/g) a(t)` (eq. 2) driven by
//! the plan's trolley acceleration `a(t)` (piecewise constant, or piecewise linear in the jerk
//! model) has, over a sample where `a = a_k + j τ`, the exact solution
//! `θ = e − a/g` with `e'' + w² e = 0`: `(e, e'/w)` turns by the angle `w T`. So the swing
//! at every sample and the residual amplitude `A = √(θ_N² + ω_N²/w²)` at arrival (after it
//! `a = 0` and `A` stays) come out exactly at any `w`, with code that shares nothing with the
//! planner's matrix exponentials.
//!
//! Between grid points: with `ψ = (θ, ω/w)`,
//! `ψ(t) = R(w t) (θ_0, ω_0/w) − (w/g) ∫_0^t a(τ) (sin, cos)(w (t − τ)) dτ` (`R` a
//! rotation), so
//!
//! ```text
//! |∂θ/∂w|, |∂A/∂w| ≤ ‖∂ψ/∂w‖ ≤ B = t √(θ_0² + ω_0²/w_lo²) + |ω_0|/w_lo²
//!                                  + (1/g) (∫_0^t |a| dτ + w_hi ∫_0^t |a(τ)| (t − τ) dτ)
//! ```
//!
//! at `t = t_N` (`B` grows with `t`, so it serves every sample), for every `w` in
//! `[w_lo, w_hi]`, with `∫|a|` bounded step by step by `max(|a_k|, |a_{k+1}|) T`. On an
//! interval `[w_i, w_{i+1}]` of width `Δ` a value `f` with `|f'| ≤ B` stays below
//! `(|f(w_i)| + |f(w_{i+1})| + Δ B) / 2` (the two cones from the ends meet there). An
//! interval whose bound breaks a limit is halved, until every interval holds (the proof) or
//! a grid value breaks a limit (the plan does not hold: that length is the worst found) or
//! the work runs out. What is proven is the linearized pendulum's swing at the samples and
//! its residual amplitude, for every length of the range, up to rounding (the bounds carry
//! [`ROUNDING`] more).
//!
//! With `planner.between_samples` the swing counted is the largest at every instant of the
//! move: inside each sample its peak comes out exactly where `θ' = 0` ([`peak_within`]).
//! `B` bounds `|∂θ/∂w|` at every `t ≤ t_N`, not only at the samples, so the largest over
//! `t` changes with `w` no faster than `B` either, and the same cones prove it.

use crate::problem::{Problem, Robust, TwoAxisProblem};

/// Intervals of the first grid, uniform in `w`.
pub const FIRST_INTERVALS: usize = 128;
/// The most halvings of one first interval.
pub const MAX_DEPTH: u32 = 24;
/// Pendulum steps evaluated per check, at most (the grid's size times the horizon).
pub const MAX_STEPS: usize = 100_000_000;
/// Added to every bound for the rounding of the closed forms (rad).
pub const ROUNDING: f64 = 1e-12;

/// What the check found.
#[derive(Debug, Clone, PartialEq)]
pub struct IntervalCheck {
    /// Every length of the range holds both limits (proven).
    pub proven: bool,
    /// The proven bound on the swing at the samples over the range (rad); with `proven`
    /// false, the largest bound found.
    pub max_swing: f64,
    /// The proven bound on the residual swing amplitude over the range (rad).
    pub max_residual: f64,
    /// The largest grid value of the swing (rad) and of the residual amplitude (rad).
    pub grid_max: (f64, f64),
    /// The length (m) the plan should hold next when not proven: the grid length that breaks
    /// a limit most, or the middle of an interval the work ran out on.
    pub worst_length: Option<f64>,
    /// Lengths evaluated.
    pub evaluated: usize,
}

/// An interval of frequencies to check: its left end and the values there, its right end and
/// the values there, and how many halvings made it.
type Interval = (f64, (f64, f64), f64, (f64, f64), u32);

/// The trolley acceleration of a plan, sample by sample: `a_k` at the start of step `k` and
/// the jerk held over it (0 in the acceleration model).
#[derive(Debug, Clone)]
pub struct Drive {
    steps: Vec<(f64, f64)>,
    period: f64,
    start: (f64, f64),
    gravity: f64,
    /// `planner.between_samples`: the swing's peaks between the samples count too.
    between_samples: bool,
}

impl Drive {
    /// The drive of `inputs` (accelerations, or jerks in the jerk model) from `problem`'s
    /// start.
    pub fn of(problem: &Problem, inputs: &[f64]) -> Self {
        let t = problem.planner.sample_period;
        let jerk = problem.limits.jerk.is_some();
        let mut a = problem.start.acceleration;
        let steps = inputs
            .iter()
            .map(|&u| match jerk {
                true => {
                    let step = (a, u);
                    a += u * t;
                    step
                }
                false => (u, 0.0),
            })
            .collect();
        Drive {
            steps,
            period: t,
            start: (problem.start.swing_angle, problem.start.swing_rate),
            gravity: problem.crane.gravity,
            between_samples: problem.planner.between_samples,
        }
    }

    /// The largest `|θ|` at the samples `0 … N` (at every instant of the move with
    /// `between_samples`, [`peak_within`]) and the residual amplitude `√(θ_N² + ω_N²/w²)` of
    /// the pendulum of frequency `w` (rad/s) (module docs).
    pub fn response(&self, w: f64) -> (f64, f64) {
        let (g, t) = (self.gravity, self.period);
        let turn = ((w * t).cos(), (w * t).sin());
        let (mut theta, mut omega) = self.start;
        let mut largest = theta.abs();
        for &(a, j) in &self.steps {
            if self.between_samples {
                let excursion = (theta + a / g, omega + j / g);
                largest = largest.max(peak_within(excursion, (a, j), w, g, t));
            }
            (theta, omega) = self.step((theta, omega), (a, j), w, turn);
            largest = largest.max(theta.abs());
        }
        (largest, theta.hypot(omega / w))
    }

    /// `(θ_k, ω_k)` at the samples `0 … N` of the pendulum of frequency `w` (rad/s).
    pub fn samples(&self, w: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
        let t = self.period;
        let turn = ((w * t).cos(), (w * t).sin());
        let after = self.steps.iter().scan(self.start, move |state, &step| {
            *state = self.step(*state, step, w, turn);
            Some(*state)
        });
        std::iter::once(self.start).chain(after)
    }

    /// One sample of the exact solution: `(e, e'/w)` turns by `w T` (`turn`: its cosine and
    /// sine), `θ = e − a/g`.
    fn step(
        &self,
        (theta, omega): (f64, f64),
        (a, j): (f64, f64),
        w: f64,
        (c, s): (f64, f64),
    ) -> (f64, f64) {
        let (g, t) = (self.gravity, self.period);
        let (e, rate) = (theta + a / g, omega + j / g);
        let e_next = e * c + rate / w * s;
        let rate_next = -e * w * s + rate * c;
        (e_next - (a + j * t) / g, rate_next - j / g)
    }

    /// `B`: the bound on `|∂θ/∂w|` and `|∂A/∂w|` for `w` in `[w_lo, w_hi]` (module docs).
    pub fn slope_bound(&self, w_lo: f64, w_hi: f64) -> f64 {
        let t = self.period;
        let end = self.steps.len() as f64 * t;
        let (theta0, omega0) = self.start;
        let (mut integral, mut moment) = (0.0, 0.0);
        for (k, &(a, j)) in self.steps.iter().enumerate() {
            let largest = a.abs().max((a + j * t).abs());
            integral += largest * t;
            moment += largest * t * (end - k as f64 * t - t / 2.0);
        }
        end * theta0.hypot(omega0 / w_lo)
            + omega0.abs() / (w_lo * w_lo)
            + (integral + w_hi * moment) / self.gravity
    }
}

/// The largest `|θ(τ)|` for `τ` strictly inside one sample of length `t`, where
/// `θ(τ) = e(τ) − (a + j τ)/g` and `e(τ) = e₀ cos wτ + (ė₀/w) sin wτ` (the exact solution
/// under `a + j τ`, module docs), with `(e₀, ė₀) = (θ_k + a/g, ω_k + j/g)`: writing
/// `e = R cos(wτ − φ)`, `θ' = 0` where `sin(wτ − φ) = −j/(g R w)`; those instants inside the
/// sample are the candidates (the ends are the samples, counted apart).
pub fn peak_within((e0, rate0): (f64, f64), (a, j): (f64, f64), w: f64, g: f64, t: f64) -> f64 {
    let radius = e0.hypot(rate0 / w);
    let sine = -j / (g * radius * w);
    // No swing, or a drive that keeps θ monotone (or a NaN from either): the ends only.
    if radius == 0.0 || sine.is_nan() || sine.abs() > 1.0 {
        return 0.0;
    }
    let phase = (rate0 / w).atan2(e0);
    let theta = |tau: f64| radius * (w * tau - phase).cos() - (a + j * tau) / g;
    let mut largest = 0.0f64;
    for base in [sine.asin(), std::f64::consts::PI - sine.asin()] {
        // wτ = base + φ + 2πm inside (0, w t): at most two m, as w t ≤ π/2.
        let first = ((-base - phase) / std::f64::consts::TAU).floor() as i64;
        for m in first..=first + 2 {
            let tau = (base + phase + std::f64::consts::TAU * m as f64) / w;
            if tau > 0.0 && tau < t {
                largest = largest.max(theta(tau).abs());
            }
        }
    }
    largest
}

/// Checks `inputs` on every rope length of `range` (`problem`'s `[robust]`) against
/// `limits.swing_angle` and `range.residual_swing` (module docs).
pub fn check(problem: &Problem, range: &Robust, inputs: &[f64]) -> IntervalCheck {
    let drive = Drive::of(problem, inputs);
    let (w_lo, w_hi) = frequencies(problem, range);
    let slope = drive.slope_bound(w_lo, w_hi);
    check_response(problem, range, inputs.len(), slope, |w| drive.response(w))
}

/// [`check`] for the two axes of `problem` (with `[robust]`, one rope for both) driven by
/// `inputs`, against the total swing `max_k √(θ_x,k² + θ_y,k²)` at the samples and the total
/// residual `√(A_x² + A_y²)`, which bounds the total swing after arrival (each component
/// oscillates with its own amplitude and phase, at one frequency). Both change with `w` no
/// faster than `√(B_x² + B_y²)` (the norm's change is at most the change's norm), so the
/// same cones prove them. At the samples only (not between them).
pub fn check_total(problem: &TwoAxisProblem, range: &Robust, inputs: [&[f64]; 2]) -> IntervalCheck {
    let drives = [0, 1].map(|a| Drive::of(&problem.axes[a], inputs[a]));
    let x = &problem.axes[0];
    let (w_lo, w_hi) = frequencies(x, range);
    let slope = drives[0]
        .slope_bound(w_lo, w_hi)
        .hypot(drives[1].slope_bound(w_lo, w_hi));
    let steps = inputs[0].len().max(inputs[1].len());
    check_response(x, range, 2 * steps, slope, |w| {
        let mut swing = 0.0f64;
        // Both drives have the same samples (one horizon), the start at least.
        let mut last = [(0.0, 0.0); 2];
        for (sx, sy) in drives[0].samples(w).zip(drives[1].samples(w)) {
            swing = swing.max(sx.0.hypot(sy.0));
            last = [sx, sy];
        }
        let [ax, ay] = last.map(|(theta, omega)| theta.hypot(omega / w));
        (swing, ax.hypot(ay))
    })
}

/// The range's pendulum frequencies `(w_lo, w_hi)` (rad/s).
fn frequencies(problem: &Problem, robust: &Robust) -> (f64, f64) {
    let g = problem.crane.gravity;
    (
        (g / robust.rope_length_max).sqrt(),
        (g / robust.rope_length_min).sqrt(),
    )
}

/// The interval proof (module docs) of a `response(w) = (swing, residual)` whose values change
/// with `w` no faster than `slope`, against `problem`'s limits; `steps`, the pendulum steps
/// one evaluation takes, sets the budget ([`MAX_STEPS`]).
fn check_response(
    problem: &Problem,
    robust: &Robust,
    steps: usize,
    slope: f64,
    response: impl Fn(f64) -> (f64, f64),
) -> IntervalCheck {
    let g = problem.crane.gravity;
    let (swing_limit, residual_limit) = (problem.limits.swing_angle, robust.residual_swing);
    let (w_lo, w_hi) = frequencies(problem, robust);
    let budget = (MAX_STEPS / steps.max(1)).max(4 * FIRST_INTERVALS);
    let mut out = IntervalCheck {
        proven: true,
        max_swing: 0.0,
        max_residual: 0.0,
        grid_max: (0.0, 0.0),
        worst_length: None,
        evaluated: 0,
    };
    // The worst grid value against its limit, and the first interval left undecided.
    let mut worst = (1.0, None::<f64>);
    let mut undecided = None::<f64>;
    let mut evaluate = |w: f64, out: &mut IntervalCheck| {
        let (swing, residual) = response(w);
        out.evaluated += 1;
        out.grid_max = (out.grid_max.0.max(swing), out.grid_max.1.max(residual));
        let ratio = (swing / swing_limit).max(residual / residual_limit);
        if ratio > worst.0 {
            worst = (ratio, Some(w));
        }
        (swing, residual)
    };
    let width = (w_hi - w_lo) / FIRST_INTERVALS as f64;
    let grid: Vec<f64> = (0..=FIRST_INTERVALS)
        .map(|i| match i {
            _ if i == FIRST_INTERVALS => w_hi,
            _ => w_lo + i as f64 * width,
        })
        .collect();
    let values: Vec<(f64, f64)> = grid.iter().map(|&w| evaluate(w, &mut out)).collect();
    // Depth-first over the intervals: (left end, its values, right end, its values, depth).
    let mut stack: Vec<Interval> = (0..FIRST_INTERVALS)
        .rev()
        .map(|i| (grid[i], values[i], grid[i + 1], values[i + 1], 0))
        .collect();
    while let Some((a, va, b, vb, depth)) = stack.pop() {
        let spread = (b - a) * slope;
        let swing = (va.0 + vb.0 + spread) / 2.0 + ROUNDING;
        let residual = (va.1 + vb.1 + spread) / 2.0 + ROUNDING;
        if swing <= swing_limit && residual <= residual_limit {
            out.max_swing = out.max_swing.max(swing);
            out.max_residual = out.max_residual.max(residual);
            continue;
        }
        let broken = |v: (f64, f64)| v.0 > swing_limit || v.1 > residual_limit;
        if broken(va) || broken(vb) {
            out.proven = false;
            continue;
        }
        let middle = (a + b) / 2.0;
        if depth >= MAX_DEPTH || out.evaluated >= budget {
            out.proven = false;
            undecided.get_or_insert(middle);
            out.max_swing = out.max_swing.max(swing);
            out.max_residual = out.max_residual.max(residual);
            continue;
        }
        let vm = evaluate(middle, &mut out);
        stack.push((middle, vm, b, vb, depth + 1));
        stack.push((a, va, middle, vm, depth + 1));
    }
    if !out.proven {
        let w = worst.1.or(undecided);
        out.worst_length = w.map(|w| g / (w * w));
        out.max_swing = out.max_swing.max(out.grid_max.0);
        out.max_residual = out.max_residual.max(out.grid_max.1);
    }
    out
}

/// The residual swing amplitude (rad) of `inputs` at each of `lengths` (m).
pub fn residuals(problem: &Problem, inputs: &[f64], lengths: &[f64]) -> Vec<f64> {
    let drive = Drive::of(problem, inputs);
    let g = problem.crane.gravity;
    lengths
        .iter()
        .map(|&l| drive.response((g / l).sqrt()).1)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::{Crane, Limits};

    fn problem() -> Problem {
        Problem::new(Crane::new(1.2, 9.8), 1.0, Limits::new(0.1, 2.0, 1.0), 0.05)
    }

    #[test]
    fn the_closed_form_matches_the_pendulum_driven_by_a_constant_acceleration() {
        // From rest under a constant a: θ = (a/g)(cos(w t) − 1), ω = −(a w/g) sin(w t).
        let p = problem();
        let (a, n, w) = (0.7, 37, (9.8f64 / 1.2).sqrt());
        let drive = Drive::of(&p, &vec![a; n]);
        let t = n as f64 * 0.05;
        let (theta, omega) = (
            a / 9.8 * ((w * t).cos() - 1.0),
            -a * w / 9.8 * (w * t).sin(),
        );
        let (_, residual) = drive.response(w);
        assert!((residual - theta.hypot(omega / w)).abs() < 1e-14);
    }

    #[test]
    fn the_total_of_a_still_axis_is_the_moving_axis_s_own() {
        // A move on x alone, y at rest: the total swing and residual are x's, and so is the
        // proof's every bound.
        let mut x = problem();
        let range = Robust::new(1.0, 1.4, 0.01);
        x.robust = Some(range.clone());
        let inputs: Vec<f64> = (0..40).map(|k| if k < 20 { 0.5 } else { -0.5 }).collect();
        let still = vec![0.0; inputs.len()];
        let two = TwoAxisProblem::new(x.clone(), x.clone());
        let alone = check(&x, &range, &inputs);
        let total = check_total(&two, &range, [&inputs, &still]);
        assert_eq!(total, alone);
        // The same move on both axes: every angle `√2` times one axis's.
        let both = check_total(&two, &range, [&inputs, &inputs]);
        let ratio = both.grid_max.0 / alone.grid_max.0;
        assert!((ratio - 2f64.sqrt()).abs() < 1e-12, "{ratio}");
    }

    #[test]
    fn the_jerk_drive_matches_a_fine_integration() {
        // A jerk profile, against RK4 on θ'' = −(g/l)(θ + a/g) with a fine step.
        let mut p = problem();
        p.limits.jerk = Some(2.0);
        p.start.swing_angle = 0.02;
        p.start.swing_rate = -0.05;
        let jerks: Vec<f64> = (0..40).map(|k| 1.5 * ((k as f64) * 0.4).sin()).collect();
        let (l, g, t): (f64, f64, f64) = (1.2, 9.8, 0.05);
        let drive = Drive::of(&p, &jerks);
        let (largest, residual) = drive.response((g / l).sqrt());
        let f = |th: f64, a: f64| -(g / l) * th - a / l;
        let (mut th, mut om, mut a, mut big) = (0.02f64, -0.05f64, 0.0f64, 0.02f64);
        let h = t / 400.0;
        for &j in &jerks {
            for _ in 0..400 {
                let k1 = (om, f(th, a));
                let k2 = (om + h / 2.0 * k1.1, f(th + h / 2.0 * k1.0, a + h / 2.0 * j));
                let k3 = (om + h / 2.0 * k2.1, f(th + h / 2.0 * k2.0, a + h / 2.0 * j));
                let k4 = (om + h * k3.1, f(th + h * k3.0, a + h * j));
                th += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
                om += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
                a += h * j;
            }
            big = big.max(th.abs());
        }
        let w = (g / l).sqrt();
        assert!((largest - big).abs() < 1e-10, "{largest} vs {big}");
        assert!((residual - th.hypot(om / w)).abs() < 1e-10);
    }

    #[test]
    fn between_samples_the_peak_is_the_largest_swing_at_every_instant() {
        // A jerk profile whose swing peaks inside samples, against the closed form sampled
        // 2000 times per sample: the peak found is as large, and never larger.
        let mut p = problem();
        p.limits.jerk = Some(2.0);
        p.start.swing_angle = 0.03;
        p.start.swing_rate = 0.2;
        let jerks: Vec<f64> = (0..40).map(|k| 1.5 * ((k as f64) * 0.7).cos()).collect();
        let (g, t) = (9.8, 0.05);
        let w = (g / 1.2f64).sqrt();
        let at_samples = Drive::of(&p, &jerks).response(w).0;
        p.planner.between_samples = true;
        let everywhere = Drive::of(&p, &jerks).response(w).0;
        let (mut th, mut om, mut a, mut dense) = (0.03f64, 0.2f64, 0.0f64, 0.03f64);
        for &j in &jerks {
            let (e0, r0) = (th + a / g, om + j / g);
            let at = |tau: f64| {
                let e = e0 * (w * tau).cos() + r0 / w * (w * tau).sin();
                let rate = -e0 * w * (w * tau).sin() + r0 * (w * tau).cos();
                (e - (a + j * tau) / g, rate - j / g)
            };
            for i in 1..=2000 {
                dense = dense.max(at(t * i as f64 / 2000.0).0.abs());
            }
            (th, om) = at(t);
            a += j * t;
        }
        assert!(
            everywhere > at_samples + 1e-5,
            "{everywhere} vs {at_samples}"
        );
        assert!(everywhere >= dense - 1e-15, "{everywhere} vs {dense}");
        // Sampled 2000 times, the closed form misses the peak by at most ½ |θ''| (T/4000)².
        assert!(everywhere - dense < 1e-8, "{everywhere} vs {dense}");
    }

    #[test]
    fn a_peak_inside_a_sample_is_found_and_a_monotone_sample_has_none() {
        // θ = 0.1 cos(wτ − 0.3) from a = j = 0: its peak 0.1 at wτ = 0.3.
        let (g, w) = (9.8, 2.0);
        let (e0, r0) = (0.1 * 0.3f64.cos(), 0.1 * 0.3f64.sin() * w);
        let peak = peak_within((e0, r0), (0.0, 0.0), w, g, 0.5);
        assert!((peak - 0.1).abs() < 1e-15, "{peak}");
        // The peak at wτ = 0.3 lies beyond a sample of 0.1 s: none inside.
        assert_eq!(peak_within((e0, r0), (0.0, 0.0), w, g, 0.1), 0.0);
    }

    #[test]
    fn the_slope_bound_holds_against_finite_differences() {
        // Random drives: |ΔA/Δw| and |Δθ_max/Δw| never exceed B.
        let mut p = problem();
        p.start.swing_angle = 0.03;
        p.start.swing_rate = 0.1;
        let inputs: Vec<f64> = (0..120)
            .map(|k| ((k * 7919) % 13) as f64 / 6.0 - 1.0)
            .collect();
        let drive = Drive::of(&p, &inputs);
        let (w_lo, w_hi) = (2.0, 3.5);
        let bound = drive.slope_bound(w_lo, w_hi);
        let h = 1e-4;
        let mut w = w_lo;
        while w + h <= w_hi {
            let (s0, r0) = drive.response(w);
            let (s1, r1) = drive.response(w + h);
            assert!((s1 - s0).abs() <= bound * h, "swing slope at w = {w}");
            assert!((r1 - r0).abs() <= bound * h, "residual slope at w = {w}");
            w += 0.01;
        }
    }
}
