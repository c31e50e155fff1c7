//! A seeded soak over random problems of every kind the planner accepts: moving and swinging
//! starts, both input models, no_overshoot, between_samples, the nonlinear crane, the double
//! pendulum (a hook that swings too), hoisting while travelling, an uncertain rope length
//! (`[robust]`), two axes moving together (the total swing limited, or each component, on a
//! free or a straight path), moves from a nanometre to a hundred metres and limits at the
//! edges of the documented range.
//!
//! Every case is planned on the fast path. Every plan is re-simulated by this program's own
//! integrator (classical RK4 at 256 steps per sample, written here, sharing nothing with the
//! planner) and checked against every limit and the arrival at rest; a robust plan also at
//! five lengths across its range (RK4 at 64 steps per sample: the swing at the samples and the
//! residual swing at arrival). Every
//! `--reference-every`-th case (with a cap of at most 10 000 samples) is also planned on the
//! reference path, which must give the same status and `N*` (a
//! difference where one side's certificate is unproven is counted apart: the verified plan
//! stands, and the solver's unproven "infeasible" was wrong). A `--replans` share of the
//! cases is also replanned warm-started from a state a little off the plan a few samples in,
//! and must find a cold plan's `N*` from there, with a plan that passes the same check. Each
//! case's time and peak heap (a counting allocator) are recorded.
//!
//! Run: `cargo run --release --example soak -- --cases 1000 --seed 1` (`--help` lists the
//! options). Exit code 0 when no case panicked, failed the independent check or disagreed;
//! 1 otherwise; 2 on a bad option.

use clap::Parser;
use craneplan::planner::two_axes::plan_two_axes;
use craneplan::problem::{
    Crane, HoistMove, Limits, PathShape, Problem, Robust, SwingLimit, SwingModel, Target,
    TwoAxisProblem,
};
use craneplan::{Method, Outcome, Plan, PlanSettings};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// The system allocator, counting the bytes in use and their peak.
struct Counting;

static IN_USE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let now = IN_USE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        IN_USE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// SplitMix64: a seeded stream of uniform numbers.
struct Random(u64);

impl Random {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// Log-uniform in [lo, hi].
    fn log(&mut self, lo: f64, hi: f64) -> f64 {
        (lo.ln() + (hi.ln() - lo.ln()) * self.unit()).exp()
    }

    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
}

/// A random valid problem; its horizon stays in the thousands of samples (hundreds for the
/// nonlinear crane) so that a soak of 100 000 cases ends in hours.
fn problem(r: &mut Random, tiny: bool, kinds: Kinds) -> Problem {
    let l = r.log(0.2, 20.0);
    let g = if r.chance(0.9) {
        9.81
    } else {
        r.uniform(1.6, 25.0)
    };
    let extreme = r.chance(0.03);
    let mut limits = Limits::new(r.log(0.01, 0.5), r.log(0.1, 5.0), r.log(0.1, 5.0));
    if extreme {
        // Limits at the edge of the range: they never bind, the swing does.
        limits.velocity = 1e6;
        limits.acceleration = r.log(10.0, 1e6);
        limits.swing_angle = r.uniform(0.5, 1.5);
    }
    if r.chance(0.5) {
        limits.jerk = Some(r.log(0.5, 20.0));
    }
    let distance = if tiny || r.chance(0.1) {
        r.log(1e-9, 1e-3)
    } else {
        r.log(1e-3, 100.0)
    };
    let target = if r.chance(0.5) { distance } else { -distance };
    let w = (g / l).sqrt();
    let quarter = std::f64::consts::FRAC_PI_2 / w;
    let nonlinear = r.chance(0.02);
    // About 2 d / v + v / a seconds, sampled at least every quarter period; at most 2000
    // samples (250 for the nonlinear crane).
    let duration = 2.0 * distance / limits.velocity + 2.0 * limits.velocity / limits.acceleration;
    let cap = if nonlinear { 250.0 } else { 2000.0 };
    let t = quarter
        .min(r.log(0.002, 0.5))
        .max(duration / cap)
        .min(quarter);
    let mut p = Problem::new(Crane::new(l, g), target, limits, t);
    p.start.position = r.uniform(-10.0, 10.0);
    p.target.position = p.target.position.map(|x| x + p.start.position);
    if r.chance(0.4) {
        p.start.velocity = r.uniform(-0.9, 0.9) * limits.velocity;
        p.start.swing_angle = r.uniform(-0.9, 0.9) * limits.swing_angle;
        p.start.swing_rate = r.uniform(-0.5, 0.5) * limits.swing_angle * w;
        if limits.jerk.is_some() {
            p.start.acceleration = r.uniform(-0.9, 0.9) * limits.acceleration;
        }
    }
    p.planner.no_overshoot = r.chance(0.2);
    p.planner.between_samples = r.chance(0.2);
    if nonlinear {
        p.planner.model = SwingModel::Nonlinear;
        p.limits.swing_angle = p.limits.swing_angle.min(0.3);
        p.start.swing_angle = p.start.swing_angle.clamp(-0.9, 0.9) * p.limits.swing_angle;
    }
    p.planner.max_duration = Some((50.0 * duration).clamp(5.0 * t, 40_000.0 * t));
    // Drawn last, so that the other kinds keep the cases of earlier soaks.
    if r.chance(kinds.double_pendulums) {
        double_pendulum(r, &mut p);
    } else if r.chance(kinds.hoisting) {
        hoist(r, &mut p, duration);
    } else if r.chance(kinds.robust) {
        robust(r, &mut p);
    }
    // Drawn after the others for the same reason; not with what a velocity target refuses.
    let plain = !p.planner.no_overshoot && !nonlinear;
    if r.chance(kinds.velocity_targets) && plain {
        velocity_target(r, &mut p);
    }
    p
}

/// Makes `p` a joystick move: to a velocity within the limit (a third of them at full speed,
/// where the velocity limit has no slack at arrival), anywhere.
fn velocity_target(r: &mut Random, p: &mut Problem) {
    let v_max = p.limits.velocity;
    let v_f = if r.chance(0.33) {
        v_max
    } else {
        r.uniform(-1.0, 1.0) * v_max
    };
    p.target = Target::moving_at(v_f);
    // About |Δv| / a plus a few periods to settle a swinging start.
    let period = std::f64::consts::TAU / p.swing_frequency();
    let duration = (v_f - p.start.velocity).abs() / p.limits.acceleration + 4.0 * period;
    let t = p.planner.sample_period;
    p.planner.max_duration = Some((20.0 * duration).clamp(5.0 * t, 40_000.0 * t));
}

/// The fractions of the special kinds of case.
#[derive(Debug, Clone, Copy)]
struct Kinds {
    double_pendulums: f64,
    hoisting: f64,
    robust: f64,
    velocity_targets: f64,
    two_axes: f64,
}

/// Gives `p` an uncertain rope length (what `[robust]` supports: the linear model), sampled
/// within a quarter period of the shortest rope of the range.
fn robust(r: &mut Random, p: &mut Problem) {
    let l = p.crane.rope_length;
    let range = Robust::new(
        l * (1.0 - r.uniform(0.0, 0.3)),
        l * (1.0 + r.uniform(0.0, 0.3)),
        p.limits.swing_angle * r.log(0.01, 1.0),
    );
    p.planner.model = SwingModel::Linear;
    let quarter = std::f64::consts::FRAC_PI_2 / (p.crane.gravity / range.rope_length_min).sqrt();
    let t = p.planner.sample_period.min(quarter);
    p.planner.max_duration = Some(p.max_duration().min(40_000.0 * t));
    p.planner.sample_period = t;
    p.robust = Some(range);
}

/// With `[robust]`: the linearized pendulum at five lengths across the range (its ends, its
/// quarters), integrated by RK4 from the plan's trolley acceleration, against the swing limit
/// at the samples (at every step with `between_samples`) and the residual swing at arrival.
fn check_range(p: &Problem, inputs: &[f64]) -> Option<String> {
    let range = p.robust.as_ref()?;
    let slack = 1e-5;
    for l in range_lengths(p) {
        let (peaks, residual) = swing_on(p, inputs, l);
        if let Some(peak) = peaks
            .into_iter()
            .find(|&peak| peak > p.limits.swing_angle * (1.0 + slack) + 1e-12)
        {
            return Some(format!("on the rope of {l} m the swing reaches {peak}"));
        }
        if residual > range.residual_swing * (1.0 + slack) + 1e-12 {
            return Some(format!(
                "on the rope of {l} m the residual swing is {residual}, over {}",
                range.residual_swing
            ));
        }
    }
    None
}

/// [`check_range`] of both axes' total swing `√(θ_x² + θ_y²)` at the samples and their total
/// residual `√(A_x² + A_y²)`.
fn check_total_range(two: &TwoAxisProblem, inputs: [&[f64]; 2]) -> Option<String> {
    let p = &two.axes[0];
    let range = p.robust.as_ref()?;
    let slack = 1e-5;
    for l in range_lengths(p) {
        let [(px, rx), (py, ry)] = [0, 1].map(|a| swing_on(&two.axes[a], inputs[a], l));
        if let Some(total) = px
            .iter()
            .zip(&py)
            .map(|(x, y)| x.hypot(*y))
            .find(|&total| total > p.limits.swing_angle * (1.0 + slack) + 1e-12)
        {
            return Some(format!(
                "on the rope of {l} m the total swing reaches {total}"
            ));
        }
        let residual = rx.hypot(ry);
        if residual > range.residual_swing * (1.0 + slack) + 1e-12 {
            return Some(format!(
                "on the rope of {l} m the total residual swing is {residual}, over {}",
                range.residual_swing
            ));
        }
    }
    None
}

/// The five lengths [`check_range`] re-simulates: the range's ends and quarters (m).
fn range_lengths(p: &Problem) -> Vec<f64> {
    let range = p.robust.as_ref().expect("a robust problem");
    (0..5)
        .map(|i| {
            range.rope_length_min + (range.rope_length_max - range.rope_length_min) * i as f64 / 4.0
        })
        .collect()
}

/// The linearized pendulum of length `l` driven by `inputs` from `p`'s start, by RK4: `|θ|`
/// at each sample (its largest over the sample's steps with `between_samples`) and the
/// residual amplitude `√(θ_N² + (l/g) ω_N²)` at arrival.
fn swing_on(p: &Problem, inputs: &[f64], l: f64) -> (Vec<f64>, f64) {
    const STEPS: usize = 64;
    let (t, g) = (p.planner.sample_period, p.crane.gravity);
    let jerk_model = p.limits.jerk.is_some();
    let (mut th, mut om) = (p.start.swing_angle, p.start.swing_rate);
    let mut a = p.start.acceleration;
    let h = t / STEPS as f64;
    let f = |th: f64, a: f64| -(g * th + a) / l;
    let mut peaks = Vec::with_capacity(inputs.len());
    for &u in inputs {
        let j = if jerk_model { u } else { 0.0 };
        if !jerk_model {
            a = u;
        }
        let mut peak = 0.0f64;
        for _ in 0..STEPS {
            let (am, a1) = (a + j * h / 2.0, a + j * h);
            let k1 = (om, f(th, a));
            let k2 = (om + h / 2.0 * k1.1, f(th + h / 2.0 * k1.0, am));
            let k3 = (om + h / 2.0 * k2.1, f(th + h / 2.0 * k2.0, am));
            let k4 = (om + h * k3.1, f(th + h * k3.0, a1));
            th += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            om += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            a = a1;
            peak = peak.max(th.abs());
        }
        peaks.push(if p.planner.between_samples {
            peak
        } else {
            th.abs()
        });
    }
    (peaks, th.hypot(om * (l / g).sqrt()))
}

/// Gives `p` one or two hoist moves (hoisting supports the single pendulum), overlapping a
/// move of about `duration` seconds, sampled within a quarter period of the shortest rope.
fn hoist(r: &mut Random, p: &mut Problem, duration: f64) {
    let moves = 1 + usize::from(r.chance(0.3));
    for _ in 0..moves {
        let mut m = HoistMove::new(r.log(0.2, 20.0), r.log(0.05, 2.0), r.log(0.05, 2.0));
        if r.chance(0.5) {
            // Somewhere in the move, after the previous hoist move.
            let after = p.rope_profile().end_time();
            m = m.starting_at(after + r.uniform(0.0, 0.5) * duration);
        }
        p.hoist.push(m);
    }
    let quarter = std::f64::consts::FRAC_PI_2 / p.swing_frequency();
    let t = p.planner.sample_period.min(quarter);
    let profile = p.rope_profile();
    let end = profile.end_time();
    p.planner.sample_period = t;
    p.planner.max_duration = Some((p.max_duration() + end).min(40_000.0 * t));
    // Between samples (and on the nonlinear crane, which holds its limits there) the rope
    // must move far less than its length per sample.
    let (rate, _) = profile.fastest();
    if rate * t >= profile.shortest() - p.crane.gravity * t * t / 8.0 {
        p.planner.between_samples = false;
        p.planner.model = SwingModel::Linear;
    }
}

/// Makes `p` a double pendulum (on the linear model), the payload swinging at the start
/// when the hook does, sampled within a quarter of its fast mode's period.
fn double_pendulum(r: &mut Random, p: &mut Problem) {
    let (l1, g) = (p.crane.rope_length, p.crane.gravity);
    p.crane = Crane::double(
        l1,
        r.log(0.05, 1.0) * l1,
        r.log(0.1, 50.0),
        r.log(0.1, 50.0),
        g,
    );
    if p.start.swing_angle != 0.0 || p.start.swing_rate != 0.0 {
        let w = p.swing_frequency();
        p.start.swing_angle2 = r.uniform(-0.9, 0.9) * p.limits.swing_angle;
        p.start.swing_rate2 = r.uniform(-0.5, 0.5) * p.limits.swing_angle * w;
    }
    p.planner.model = SwingModel::Linear;
    let quarter = std::f64::consts::FRAC_PI_2 / p.swing_frequency();
    let t = p.planner.sample_period.min(quarter);
    let cap = p.max_duration().min(40_000.0 * t);
    p.planner.sample_period = t;
    p.planner.max_duration = Some(cap);
}

/// `[x, v, θ, ω, θ2, ω2, a]' = [v, a, ω, θ'', ω2, θ2'', j]`: on the linear crane
/// `θ'' = −(g θ + a + 2 l' ω)/l` (eq. 2, with the hoisting rope's `rope = (l, l')`) and `θ2`
/// unused, with `sin θ`, `cos θ` (eq. 1, the same `l'` term) on the nonlinear one; on the
/// double pendulum the
/// linearized pair
/// `(m1+m2) l1 θ'' + m2 l2 θ2'' = −(m1+m2)(a + g θ)`, `l1 θ'' + l2 θ2'' = −(a + g θ2)`.
fn derivative(
    y: [f64; 7],
    jerk: f64,
    crane: &Crane,
    (l, rate): (f64, f64),
    nonlinear: bool,
) -> [f64; 7] {
    let [_, v, theta, omega, theta2, omega2, a] = y;
    let g = crane.gravity;
    let (swing, swing2) = match (crane.rigging_length, crane.hook_mass, crane.payload_mass) {
        (Some(l2), Some(m1), Some(m2)) => {
            // Eliminate θ2'' from the first equation with the second.
            let swing = (-(m1 + m2) * (a + g * theta) + m2 * (a + g * theta2)) / (m1 * l);
            (swing, (-(a + g * theta2) - l * swing) / l2)
        }
        _ if nonlinear => (
            -(g * theta.sin() + theta.cos() * a + 2.0 * rate * omega) / l,
            0.0,
        ),
        _ => (-(g * theta + a + 2.0 * rate * omega) / l, 0.0),
    };
    [v, a, omega, swing, omega2, swing2, jerk]
}

/// What the independent re-simulation found wrong, if anything.
fn check(p: &Problem, inputs: &[f64]) -> Option<String> {
    check_tracing(p, inputs, None)
}

/// [`check`], recording `[x, θ, θ2]` at the start and at every point the swing is checked
/// (every RK4 step between samples, or the samples) into `trace` when given.
fn check_tracing(
    p: &Problem,
    inputs: &[f64],
    mut trace: Option<&mut Vec<[f64; 3]>>,
) -> Option<String> {
    const STEPS: usize = 256;
    let t = p.planner.sample_period;
    let nonlinear = p.planner.model == SwingModel::Nonlinear;
    let jerk_model = p.limits.jerk.is_some();
    let s = &p.start;
    // The position is integrated from the start, `x − x0`: rounding then scales with the
    // move, not with where it happens (a 100 nm move 10 m from the origin over half a million
    // steps would otherwise lose 1e-11 m to rounding alone).
    // A velocity target's position is free: `target` is then never compared.
    let target = p.reference_position() - s.position;
    let v_f = p.target.end_velocity();
    let mut y = [
        0.0,
        s.velocity,
        s.swing_angle,
        s.swing_rate,
        s.swing_angle2,
        s.swing_rate2,
        s.acceleration,
    ];
    let h = t / STEPS as f64;
    let lim = &p.limits;
    let slack = 1e-5;
    let (mut swing, mut speed, mut acc) = (y[2].abs(), y[1].abs(), y[6].abs());
    if let Some(trace) = trace.as_deref_mut() {
        trace.push([y[0] + s.position, y[2], y[4]]);
    }
    let mut x_travel = (y[0] - target).abs();
    let mut peaks = [0.0f64; 6];
    let between = p.planner.between_samples || nonlinear;
    // The rope's length and rate at `τ` (the problem's own profile: still without hoisting).
    let profile = p.rope_profile();
    let rope = |tau: f64| {
        let (l, rate, _) = profile.at(tau);
        (l, rate)
    };
    for (k, &u) in inputs.iter().enumerate() {
        let (jerk, held) = if jerk_model { (u, y[6]) } else { (0.0, u) };
        y[6] = held;
        acc = acc.max(held.abs());
        if jerk_model && u.abs() > lim.jerk.unwrap_or(0.0) * (1.0 + slack) {
            return Some(format!("jerk {u} over the limit"));
        }
        for step in 0..STEPS {
            let tau = k as f64 * t + step as f64 * h;
            let f = |tau: f64, y: [f64; 7]| derivative(y, jerk, &p.crane, rope(tau), nonlinear);
            let add = |y: [f64; 7], k: [f64; 7], c: f64| std::array::from_fn(|i| y[i] + c * k[i]);
            let k1 = f(tau, y);
            let k2 = f(tau + h / 2.0, add(y, k1, h / 2.0));
            let k3 = f(tau + h / 2.0, add(y, k2, h / 2.0));
            let k4 = f(tau + h, add(y, k3, h));
            y = std::array::from_fn(|i| {
                y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            });
            if between || step + 1 == STEPS {
                swing = swing.max(y[2].abs()).max(y[4].abs());
                speed = speed.max(y[1].abs());
                if let Some(trace) = trace.as_deref_mut() {
                    trace.push([y[0] + s.position, y[2], y[4]]);
                }
            }
        }
        x_travel = x_travel.max((y[0] - target).abs());
        // How far each component gets from its end value (v_f for the velocity).
        let end_value = |i: usize| if i == 0 { v_f } else { 0.0 };
        peaks = std::array::from_fn(|i| peaks[i].max((y[i + 1] - end_value(i)).abs()));
        // The plan was made on absolute positions: its rounding is about 1e-12 of their size.
        let rounding = 1e-12 * (p.start.position.abs() + p.reference_position().abs());
        if p.planner.no_overshoot && p.direction() * (y[0] - target) > 1e-5 * x_travel + rounding {
            return Some(format!("overshoots to x = {}", y[0] + s.position));
        }
    }
    acc = acc.max(if jerk_model { y[6].abs() } else { 0.0 });
    let over = |value: f64, limit: f64| value > limit * (1.0 + slack) + 1e-12;
    if over(swing, lim.swing_angle) {
        return Some(format!("swing {swing} over {}", lim.swing_angle));
    }
    if over(speed, lim.velocity) {
        return Some(format!("velocity {speed} over {}", lim.velocity));
    }
    if over(acc, lim.acceleration) {
        return Some(format!("acceleration {acc} over {}", lim.acceleration));
    }
    let miss = (y[0] - target).abs();
    let rounding = 1e-12 * (p.start.position.abs() + p.reference_position().abs());
    if p.target.position.is_some() && miss > 1e-5 * x_travel + rounding {
        return Some(format!(
            "ends {miss} m from the target (travel {x_travel} m)"
        ));
    }
    for (i, name) in ["v", "theta", "omega", "theta2", "omega2", "a"]
        .iter()
        .enumerate()
    {
        let end = match i {
            0 => y[1] - v_f,
            5 if !jerk_model => 0.0,
            _ => y[i + 1],
        };
        if end.abs() > 1e-5 * peaks[i] + 1e-12 {
            return Some(format!("ends with {name} = {end} (peak {})", peaks[i]));
        }
    }
    None
}

/// A second axis beside `p` (the first): its own start, target and drive limits under the
/// same crane, planner and swing limit (and `[robust]` range: per-axis limits on a free path
/// between samples, what two axes support with it); `None` for what two axes do not support
/// (the nonlinear crane) or a draw they refuse.
fn second_axis(r: &mut Random, p: &Problem) -> Option<TwoAxisProblem> {
    if p.planner.model != SwingModel::Linear {
        return None;
    }
    let mut y = p.clone();
    y.limits.velocity = r.log(0.1, 5.0);
    y.limits.acceleration = r.log(0.1, 5.0);
    y.limits.jerk = p.limits.jerk.map(|_| r.log(0.5, 20.0));
    y.start = Default::default();
    y.start.position = r.uniform(-10.0, 10.0);
    let distance = if r.chance(0.1) {
        r.log(1e-9, 1e-3)
    } else {
        r.log(1e-3, 50.0)
    };
    let distance = if r.chance(0.5) { distance } else { -distance };
    y.target = match p.target.position {
        Some(_) => Target::at(y.start.position + distance),
        None => Target::moving_at(r.uniform(-1.0, 1.0) * y.limits.velocity),
    };
    if r.chance(0.4) {
        let w = p.swing_frequency();
        y.start.velocity = r.uniform(-0.9, 0.9) * y.limits.velocity;
        y.start.swing_angle = r.uniform(-0.9, 0.9) * y.limits.swing_angle;
        y.start.swing_rate = r.uniform(-0.5, 0.5) * y.limits.swing_angle * w;
        if y.limits.jerk.is_some() {
            y.start.acceleration = r.uniform(-0.9, 0.9) * y.limits.acceleration;
        }
    }
    let mut x = p.clone();
    // One planner: the cap of the slower axis.
    let duration = 2.0 * distance.abs() / y.limits.velocity
        + 2.0 * y.limits.velocity / y.limits.acceleration
        + 4.0 * std::f64::consts::TAU / p.swing_frequency();
    let t = p.planner.sample_period;
    let cap = p
        .max_duration()
        .max((50.0 * duration).clamp(5.0 * t, 40_000.0 * t));
    x.planner.max_duration = Some(cap.min(40_000.0 * t));
    y.planner = x.planner;
    let mut two = TwoAxisProblem::new(x, y);
    two.swing_limit = if r.chance(0.7) {
        SwingLimit::Total
    } else {
        SwingLimit::PerAxis
    };
    if r.chance(0.2) {
        two.path = PathShape::Straight;
        along_the_line(r, &mut two);
    }
    // [robust] with the total swing on a free path holds it at the samples only.
    if p.robust.is_some() && two.path == PathShape::Free && p.planner.between_samples {
        two.swing_limit = SwingLimit::PerAxis;
    }

    // The start within the total swing.
    let limit = p.limits.swing_angle;
    let [sx, sy] = [two.axes[0].start.swing_angle, two.axes[1].start.swing_angle];
    let scale = (0.9 * limit / sx.hypot(sy)).min(1.0);
    for a in &mut two.axes {
        a.start.swing_angle *= scale;
        a.start.swing_rate *= scale;
        a.start.swing_angle2 = 0.0;
        a.start.swing_rate2 = 0.0;
    }
    if two.validate().is_err() {
        two.path = PathShape::Free;
    }
    if two.validate().is_err() {
        two.swing_limit = SwingLimit::PerAxis;
    }
    two.validate().is_ok().then_some(two)
}

/// A straight path's start: at rest (half the draws), or moving and swinging as the first
/// axis does, with the second axis in the line's proportion `ρ` (of the move, or of the
/// commanded velocity), both scaled down together into the second axis's limits.
fn along_the_line(r: &mut Random, two: &mut TwoAxisProblem) {
    let [x, y] = &mut two.axes;
    let ratio = match (x.target.position, y.target.position) {
        (Some(xf), Some(yf)) => (yf - y.start.position) / (xf - x.start.position),
        _ => y.target.end_velocity() / x.target.end_velocity(),
    };
    if r.chance(0.5) || !ratio.is_finite() {
        for a in [x, y] {
            let at = a.start.position;
            a.start = Default::default();
            a.start.position = at;
        }
        return;
    }
    let (sx, sy) = (&mut x.start, &mut y.start);
    let limits = [
        (sx.velocity, y.limits.velocity),
        (sx.acceleration, y.limits.acceleration),
    ];
    let scale = limits
        .iter()
        .filter(|(w, _)| *w != 0.0)
        .map(|(w, limit)| 0.9 * limit / (ratio * w).abs())
        .fold(1.0f64, f64::min);
    for (wx, wy) in [
        (&mut sx.velocity, &mut sy.velocity),
        (&mut sx.swing_angle, &mut sy.swing_angle),
        (&mut sx.swing_rate, &mut sy.swing_rate),
        (&mut sx.acceleration, &mut sy.acceleration),
    ] {
        *wx *= scale;
        *wy = ratio * *wx;
    }
}

/// `two` as a problem file: the first axis's tables, each value that differs on the second
/// axis written `[x, y]`, and the planner's `swing_limit` and `path`.
fn two_axis_toml(two: &TwoAxisProblem) -> String {
    let tables = two
        .axes
        .each_ref()
        .map(|a| toml::Table::try_from(a).unwrap_or_default());
    let mut out = tables[0].clone();
    for (name, values) in out.iter_mut() {
        let (Some(values), Some(toml::Value::Table(other))) =
            (values.as_table_mut(), tables[1].get(name))
        else {
            continue;
        };
        for (key, value) in values.iter_mut() {
            match other.get(key) {
                Some(y) if y != value => {
                    *value = toml::Value::Array(vec![value.clone(), y.clone()])
                }
                _ => {}
            }
        }
        for (key, y) in other {
            if !values.contains_key(key) {
                let zero = toml::Value::Float(0.0);
                values.insert(key.clone(), toml::Value::Array(vec![zero, y.clone()]));
            }
        }
    }
    if let Some(toml::Value::Table(planner)) = out.get_mut("planner") {
        let name = |s: &str| toml::Value::String(s.to_string());
        planner.insert("swing_limit".into(), name(two.swing_limit.name()));
        planner.insert("path".into(), name(two.path.name()));
    }
    toml::to_string(&out).unwrap_or_default()
}

/// Plans the two-axis case `two` (on the reference path too when `reference`), checks every
/// plan by this program's own re-simulation of each axis and of the coupling, and counts it.
fn soak_two_axes(
    two: &TwoAxisProblem,
    index: usize,
    reference: bool,
    verbose: bool,
    tally: &mut Tally,
) {
    let run = |method| {
        PEAK.store(IN_USE.load(Ordering::Relaxed), Ordering::Relaxed);
        let before = IN_USE.load(Ordering::Relaxed);
        let started = Instant::now();
        let settings = PlanSettings::with_method(method);
        let plan = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            plan_two_axes(two, &settings)
        }));
        let seconds = started.elapsed().as_secs_f64();
        let bytes = PEAK.load(Ordering::Relaxed).saturating_sub(before);
        (plan, seconds, bytes)
    };
    let (plan, seconds, bytes) = run(Method::Fast);
    let plan = match plan {
        Ok(Ok(plan)) => plan,
        Ok(Err(e)) => {
            tally
                .bad
                .push(format!("two-axis case {index}: refused: {e}"));
            return;
        }
        Err(_) => {
            tally.bad.push(format!("two-axis case {index}: panicked"));
            return;
        }
    };
    let status = plan.status().name();
    *tally.counts.entry(status).or_default() += 1;
    *tally.counts.entry("of which two-axis").or_default() += 1;
    tally.times.push(seconds);
    tally.memory.push(bytes as f64);
    let samples = plan.optimal().map(|o| o.samples);
    if verbose {
        eprintln!(
            "two-axis case {index}: {status} {samples:?} in {:.1} ms ({}, {})",
            seconds * 1e3,
            two.swing_limit.name(),
            two.path.name()
        );
    }
    if let Some(o) = plan.optimal() {
        let proven = o
            .certificate
            .infeasibility
            .as_ref()
            .map(|i| i.farkas.proven);
        if proven == Some(false) {
            tally.unproven += 1;
        }
        if let Some(why) = check_two_axes(two, [&o.axes[0].inputs, &o.axes[1].inputs]) {
            tally
                .bad
                .push(format!("two-axis case {index}: independent check: {why}"));
        }
    }
    if status == "solver_failure" {
        tally.failures.push(format!(
            "two-axis case {index}: {}",
            plan.message().unwrap_or_default()
        ));
    }
    if reference {
        tally.reference_runs += 1;
        let (other, seconds, bytes) = run(Method::Reference);
        tally.reference_times.push(seconds);
        tally.reference_memory.push(bytes as f64);
        match other {
            Ok(Ok(other)) => {
                let both = status != "solver_failure" && other.status().name() != "solver_failure";
                let theirs = other.optimal().map(|o| o.samples);
                if both && (other.status() != plan.status() || theirs != samples) {
                    tally.bad.push(format!(
                        "two-axis case {index}: disagreement: fast {status} {samples:?}, \
                         reference {} {theirs:?}",
                        other.status().name()
                    ));
                }
            }
            _ => tally.bad.push(format!(
                "two-axis case {index}: reference refused or panicked"
            )),
        }
    }
}

/// Each axis re-simulated by [`check_tracing`], then the total swing (with
/// [`SwingLimit::Total`]) at every point traced and the straight path at the samples.
fn check_two_axes(two: &TwoAxisProblem, inputs: [&[f64]; 2]) -> Option<String> {
    let mut traces = [Vec::new(), Vec::new()];
    for a in 0..2 {
        let why = check_tracing(&two.axes[a], inputs[a], Some(&mut traces[a]))
            .or_else(|| check_range(&two.axes[a], inputs[a]));
        if let Some(why) = why {
            return Some(format!("axis {a}: {why}"));
        }
    }
    if two.swing_limit == SwingLimit::Total {
        if let Some(why) = check_total_range(two, inputs) {
            return Some(why);
        }
    }
    let limit = two.axes[0].limits.swing_angle;
    if two.swing_limit == SwingLimit::Total {
        for (px, py) in traces[0].iter().zip(&traces[1]) {
            for b in 1..3 {
                let total = px[b].hypot(py[b]);
                if total > limit * (1.0 + 1e-5) + 1e-12 {
                    return Some(format!("total swing {total} over {limit}"));
                }
            }
        }
    }
    if two.path == PathShape::Straight {
        let l = two.axes[0].crane.rope_length;
        let [sx, sy] = [&two.axes[0].start, &two.axes[1].start];
        let p0 = [
            sx.position + l * sx.swing_angle,
            sy.position + l * sy.swing_angle,
        ];
        // The line from the payload's start to the target, or along the commanded velocity
        // (the soak commands a speed on its lines, never a stop).
        let (pf, (dx, dy)) = match (two.axes[0].target.position, two.axes[1].target.position) {
            (Some(xf), Some(yf)) => ([xf, yf], (xf - p0[0], yf - p0[1])),
            _ => (
                p0,
                (
                    two.axes[0].target.end_velocity(),
                    two.axes[1].target.end_velocity(),
                ),
            ),
        };
        let length = dx.hypot(dy);
        // Samples only: without between_samples the trace holds just them.
        let samples = !two.axes[0].planner.between_samples;
        for (px, py) in traces[0].iter().zip(&traces[1]).filter(|_| samples) {
            let (x, y) = (px[0] + l * px[1] - p0[0], py[0] + l * py[1] - p0[1]);
            let off = (dx * y - dy * x).abs() / length;
            let rounding = 1e-12 * (p0[0].abs() + p0[1].abs() + pf[0].abs() + pf[1].abs());
            if off > 1.01e-6 + rounding {
                return Some(format!("payload {off} m off the straight line"));
            }
        }
    }
    None
}

/// Problems whose cap is at most this many samples are also planned on the reference path
/// (Clarabel on every LP needs seconds and hundreds of MiB per LP beyond it).
const REFERENCE_SAMPLES: usize = 10_000;

/// A summary is printed on standard error every this many cases.
const PROGRESS_EVERY: usize = 5000;

/// What the soak has counted so far.
#[derive(Default)]
struct Tally {
    counts: std::collections::BTreeMap<&'static str, usize>,
    unproven: usize,
    reference_runs: usize,
    /// Seconds and peak heap bytes per case, on the fast and the reference path.
    times: Vec<f64>,
    memory: Vec<f64>,
    reference_times: Vec<f64>,
    reference_memory: Vec<f64>,
    failures: Vec<String>,
    explained: Vec<String>,
    /// Cases the reference path failed on (the fast path's answer stands).
    reference_failures: Vec<String>,
    bad: Vec<String>,
}

impl Tally {
    /// The summary's lines.
    fn lines(&self) -> Vec<String> {
        let sorted = |v: &[f64]| {
            let mut v = v.to_vec();
            v.sort_by(f64::total_cmp);
            v
        };
        let (times, memory) = (sorted(&self.times), sorted(&self.memory));
        let (reference_times, reference_memory) = (
            sorted(&self.reference_times),
            sorted(&self.reference_memory),
        );
        let mut out: Vec<String> = self
            .counts
            .iter()
            .map(|(status, n)| format!("  {status:<26} {n}"))
            .collect();
        out.push(format!("  unproven certificates      {}", self.unproven));
        let spread = |label: &str, v: &[f64], unit: f64, digits: usize| {
            let at = |q: f64| percentile(v, q) / unit;
            format!(
                "  {label:<26} p50 {:.digits$}, p90 {:.digits$}, p99 {:.digits$}, max {:.digits$}",
                at(0.5),
                at(0.9),
                at(0.99),
                at(1.0)
            )
        };
        let ms = |v: &[f64], q: f64| percentile(v, q) * 1e3;
        let mib = |v: &[f64], q: f64| percentile(v, q) / (1024.0 * 1024.0);
        out.push(spread("time per case (ms)", &times, 1e-3, 1));
        out.push(spread(
            "peak heap per case (MiB)",
            &memory,
            1024.0 * 1024.0,
            2,
        ));
        out.push(format!(
            "  reference path (ms, MiB)   {} cases: p50 {:.1}, p99 {:.1}, max {:.1}; heap p50 {:.2}, max {:.2}",
            self.reference_runs,
            ms(&reference_times, 0.5),
            ms(&reference_times, 0.99),
            ms(&reference_times, 1.0),
            mib(&reference_memory, 0.5),
            mib(&reference_memory, 1.0)
        ));
        out.extend(
            self.failures
                .iter()
                .map(|f| format!("  solver failure: {f}")),
        );
        out.extend(
            self.explained
                .iter()
                .map(|e| format!("  disagreement with an unproven certificate: {e}")),
        );
        out.extend(
            self.reference_failures
                .iter()
                .map(|e| format!("  reference solver failure: {e}")),
        );
        out.extend(self.bad.iter().map(|b| format!("  FAILED {b}")));
        out
    }

    fn print(&self) {
        for line in self.lines() {
            println!("{line}");
        }
    }

    fn eprint(&self) {
        for line in self.lines() {
            eprintln!("{line}");
        }
    }
}

/// One case's result.
/// A warm-started replan of `p` (whose plan has `n` samples) a few samples in, from a state a
/// little off the plan: its `N*` must be a cold plan's from that state, and its plan must pass
/// [`check`] from there. The outcome to count when it agrees, `None` when it does not apply
/// (the nonlinear crane, hoisting, `[robust]`, a plan too short to replan), the failure
/// otherwise.
fn check_replan(r: &mut Random, p: &Problem, n: usize) -> Result<Option<&'static str>, String> {
    use craneplan::planner::replan::{Measured, ReplanStatus, Replanner};
    if p.planner.model != SwingModel::Linear || p.hoists() || p.robust.is_some() || n < 4 {
        return Ok(None);
    }
    let settings = PlanSettings::default();
    let mut replanner = Replanner::new(p, &settings).map_err(|e| e.to_string())?;
    let s = &p.start;
    let first = replanner.replan(&Measured {
        position: s.position,
        velocity: s.velocity,
        swing_angle: s.swing_angle,
        swing_rate: s.swing_rate,
        swing_angle2: s.swing_angle2,
        swing_rate2: s.swing_rate2,
        acceleration: s.acceleration,
        rope_length: None,
    });
    match first.status {
        ReplanStatus::Planned => {}
        // A move within rounding of the target is held, not planned.
        ReplanStatus::AtTarget => return Ok(None),
        other => return Err(format!("the first replan is {other:?}, not the plan")),
    }
    let m = 1 + (r.unit() * (n / 2) as f64) as usize;
    for _ in 1..m {
        replanner.follow();
    }
    let plan = replanner
        .plan()
        .ok_or("no plan after the first replan")?
        .clone();
    let mut measured = Measured::at_sample(&plan, replanner.progress());
    // Off the plan by up to 1e-4 of the swing limit and of a millimetre: a measurement's.
    measured.swing_angle += r.uniform(-1e-4, 1e-4) * p.limits.swing_angle;
    measured.position +=
        r.uniform(-1e-3, 1e-3) * (p.start.position - p.reference_position()).abs().min(1.0);
    let warm = replanner.replan(&measured);
    if warm.status != ReplanStatus::Planned {
        return Ok(Some("replans not planned (limits loosened, or kept)"));
    }
    let mut cold = p.clone();
    let c = &mut cold.start;
    c.position = measured.position;
    c.velocity = measured.velocity;
    c.swing_angle = measured.swing_angle;
    c.swing_rate = measured.swing_rate;
    c.swing_angle2 = measured.swing_angle2;
    c.swing_rate2 = measured.swing_rate2;
    c.acceleration = if p.limits.jerk.is_some() {
        measured.acceleration
    } else {
        0.0
    };
    let (cold_case, _) = run(&cold, Method::Fast)?;
    let Some(expected) = cold_case.samples else {
        return Ok(Some("replans whose cold plan is not optimal"));
    };
    let got = warm.remaining_samples + 1;
    // Below as many samples as states too: the dynamics alone decide those horizons, before
    // a warm start or a solver is asked, on both paths alike.
    if got != expected {
        return Err(format!(
            "{m} samples in, the warm replan arrives in {got} samples, a cold plan in \
             {expected} (from {measured:?})"
        ));
    }
    let tr = replanner.plan().ok_or("no plan after the replan")?;
    let inputs = match &tr.jerk {
        Some(jerk) => jerk[..tr.samples()].to_vec(),
        None => tr.a[..tr.samples()].to_vec(),
    };
    match check(&cold, &inputs) {
        Some(why) => Err(why),
        None if warm.warm_started == 2 => Ok(Some("replans decided by the warm start alone")),
        None => Ok(Some("replans decided with LPs")),
    }
}

struct Case {
    status: &'static str,
    samples: Option<usize>,
    proven: Option<bool>,
    seconds: f64,
    bytes: usize,
    message: Option<String>,
}

fn run(p: &Problem, method: Method) -> Result<(Case, Option<Vec<f64>>), String> {
    PEAK.store(IN_USE.load(Ordering::Relaxed), Ordering::Relaxed);
    let before = IN_USE.load(Ordering::Relaxed);
    let started = Instant::now();
    let plan: Plan = match std::panic::catch_unwind(|| craneplan::plan_by(p, method)) {
        Ok(Ok(plan)) => plan,
        Ok(Err(e)) => return Err(format!("refused a generated problem: {e}")),
        Err(_) => return Err("panicked".to_string()),
    };
    let seconds = started.elapsed().as_secs_f64();
    let bytes = PEAK.load(Ordering::Relaxed).saturating_sub(before);
    let (samples, proven) = match &plan.outcome {
        Outcome::Optimal(o) => (
            Some(o.certificate.samples),
            o.certificate
                .infeasibility
                .as_ref()
                .map(|i| i.farkas.proven),
        ),
        _ => (None, None),
    };
    let case = Case {
        status: plan.status().name(),
        samples,
        proven,
        seconds,
        bytes,
        message: plan.message(),
    };
    Ok((case, plan.optimal().map(|o| o.inputs.clone())))
}

fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

/// Writes `p` to `path` as a problem file; a failure to write is said, not fatal.
fn save_case(path: &std::path::Path, p: &Problem) {
    let written = toml::to_string(p)
        .map_err(|e| e.to_string())
        .and_then(|text| std::fs::write(path, text).map_err(|e| e.to_string()));
    if let Err(e) = written {
        eprintln!("soak: could not save {}: {e}", path.display());
    }
}

/// The soak's command line.
#[derive(Parser)]
#[command(about = "A seeded soak over random problems, each plan checked independently")]
struct Options {
    /// Number of cases.
    #[arg(long, default_value_t = 300)]
    cases: usize,
    /// The seed: the same seed gives the same cases.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Plan every K-th case on the reference path too (0: never).
    #[arg(long, value_name = "K", default_value_t = 10)]
    reference_every: usize,
    /// Write each failing case and each solver failure to this directory as a problem file.
    #[arg(long, value_name = "DIR")]
    save: Option<std::path::PathBuf>,
    /// A line per case on standard error.
    #[arg(long)]
    verbose: bool,
    /// Only moves of 1e-9 to 1e-3 m.
    #[arg(long)]
    tiny: bool,
    /// Print case N as a problem file, and stop (of a two-axis case, its first axis).
    #[arg(long, value_name = "N")]
    dump: Option<u64>,
    /// The fraction of cases made double pendulums (0 to 1).
    #[arg(long, value_name = "P", default_value_t = DOUBLE_PENDULUMS, value_parser = fraction)]
    double_pendulums: f64,
    /// The fraction of the other cases given hoist moves (0 to 1).
    #[arg(long, value_name = "P", default_value_t = HOISTING, value_parser = fraction)]
    hoisting: f64,
    /// The fraction of the cases left given an uncertain rope length (`[robust]`, 0 to 1).
    #[arg(long, value_name = "P", default_value_t = ROBUST, value_parser = fraction)]
    robust: f64,
    /// The fraction of the cases (but robust, nonlinear and no-overshoot ones) given a
    /// velocity target instead of a position (0 to 1).
    #[arg(long, value_name = "P", default_value_t = VELOCITY_TARGETS, value_parser = fraction)]
    velocity_targets: f64,
    /// The fraction of the cases (but nonlinear ones) made two-axis moves: a second axis
    /// drawn beside the case, the total swing limited (70 %) or each component, a straight
    /// path where allowed (20 %); a robust case on a free path between samples holds each
    /// component.
    #[arg(long, value_name = "P", default_value_t = TWO_AXES, value_parser = fraction)]
    two_axes: f64,
    /// The fraction of the one-axis cases with a plan (on the linear crane, one rope, without
    /// `[robust]`) also replanned warm-started, a few samples into the plan from a state a
    /// little off it; the replan's `N*` must be a cold plan's from that state (0 to 1).
    #[arg(long, value_name = "P", default_value_t = REPLANS, value_parser = fraction)]
    replans: f64,
}

/// The default `--replans`.
const REPLANS: f64 = 0.1;

/// The default `--two-axes`.
const TWO_AXES: f64 = 0.1;
/// The default `--double-pendulums`.
const DOUBLE_PENDULUMS: f64 = 0.15;
/// The default `--hoisting`.
const HOISTING: f64 = 0.15;
/// The default `--robust`.
const ROBUST: f64 = 0.15;
/// The default `--velocity-targets`.
const VELOCITY_TARGETS: f64 = 0.15;

fn fraction(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(p) if (0.0..=1.0).contains(&p) => Ok(p),
        _ => Err(format!("{text} is not a fraction from 0 to 1")),
    }
}

fn main() {
    let Options {
        cases,
        seed,
        reference_every: every,
        save,
        verbose,
        tiny,
        dump,
        double_pendulums,
        hoisting,
        robust,
        velocity_targets,
        two_axes,
        replans,
    } = Options::parse();
    let kinds = Kinds {
        double_pendulums,
        hoisting,
        robust,
        velocity_targets,
        two_axes,
    };
    if let Some(dir) = &save {
        if let Err(e) = std::fs::create_dir_all(dir) {
            eprintln!("soak: --save {}: {e}", dir.display());
            std::process::exit(2);
        }
    }
    if let Some(index) = dump {
        let mut r = Random(seed.wrapping_mul(1_000_003).wrapping_add(index));
        let p = problem(&mut r, tiny, kinds);
        let mut r2 = Random(seed.wrapping_mul(7_000_003).wrapping_add(index));
        match r2
            .chance(kinds.two_axes)
            .then(|| second_axis(&mut r2, &p))
            .flatten()
        {
            Some(two) => print!("{}", two_axis_toml(&two)),
            None => print!("{}", toml::to_string(&p).unwrap_or_default()),
        }
        return;
    }
    std::panic::set_hook(Box::new(|_| {}));

    let mut tally = Tally::default();
    let started = Instant::now();
    for index in 0..cases {
        if index > 0 && index % PROGRESS_EVERY == 0 {
            eprintln!("after {index} cases, {} s:", started.elapsed().as_secs());
            tally.eprint();
        }
        let mut r = Random(seed.wrapping_mul(1_000_003).wrapping_add(index as u64));
        let p = problem(&mut r, tiny, kinds);
        // Drawn from a generator of its own, so that the other cases stay those of earlier
        // soaks.
        let mut r2 = Random(seed.wrapping_mul(7_000_003).wrapping_add(index as u64));
        if let Some(two) = r2
            .chance(kinds.two_axes)
            .then(|| second_axis(&mut r2, &p))
            .flatten()
        {
            let reference = every > 0 && index % every == 0 && p.max_samples() <= REFERENCE_SAMPLES;
            soak_two_axes(&two, index, reference, verbose, &mut tally);
            continue;
        }
        let mut report = |what: String| {
            if let Some(dir) = &save {
                save_case(&dir.join(format!("case-{seed}-{index}.toml")), &p);
            }
            eprintln!("FAILED case {index}: {what}");
            tally.bad.push(format!("case {index}: {what}"));
        };
        let (fast, inputs) = match run(&p, Method::Fast) {
            Ok(result) => result,
            Err(why) => {
                *tally.counts.entry("panic or refusal").or_default() += 1;
                report(why);
                continue;
            }
        };
        *tally.counts.entry(fast.status).or_default() += 1;
        if verbose {
            eprintln!(
                "case {index}: {} {:?} in {:.1} ms, {} kB ({}, {} model, T = {} s)",
                fast.status,
                fast.samples,
                fast.seconds * 1e3,
                fast.bytes / 1024,
                match p.target.position {
                    Some(x_f) =>
                        format!("{} m", craneplan::numbers::approx(x_f - p.start.position)),
                    None => format!(
                        "to {} m/s",
                        craneplan::numbers::approx(p.target.end_velocity())
                    ),
                },
                p.model_kind().name(),
                p.planner.sample_period
            );
        }
        tally.times.push(fast.seconds);
        tally.memory.push(fast.bytes as f64);
        if fast.proven == Some(false) {
            tally.unproven += 1;
        }
        if fast.status == "solver_failure" {
            if let Some(dir) = &save {
                save_case(&dir.join(format!("failure-{seed}-{index}.toml")), &p);
            }
            tally.failures.push(format!(
                "case {index}: {}",
                fast.message.clone().unwrap_or_default()
            ));
        }
        let checked = inputs.and_then(|u| check(&p, &u).or_else(|| check_range(&p, &u)));
        if let Some(why) = checked {
            report(format!("independent check: {why}"));
        }
        // Drawn from a generator of its own, as the second axis is.
        let mut r3 = Random(seed.wrapping_mul(9_000_011).wrapping_add(index as u64));
        let replanned = match (fast.samples, r3.chance(replans)) {
            (Some(n), true) => check_replan(&mut r3, &p, n),
            _ => Ok(None),
        };
        if let Err(why) = &replanned {
            report(format!("replan: {why}"));
        }
        let small = p.max_samples() <= REFERENCE_SAMPLES;
        if every > 0 && index % every == 0 && p.planner.model == SwingModel::Linear && small {
            tally.reference_runs += 1;
            match run(&p, Method::Reference) {
                Ok((reference, _)) => {
                    tally.reference_times.push(reference.seconds);
                    tally.reference_memory.push(reference.bytes as f64);
                    let both =
                        fast.status != "solver_failure" && reference.status != "solver_failure";
                    let differ =
                        reference.status != fast.status || reference.samples != fast.samples;
                    let proven = fast.proven != Some(false) && reference.proven != Some(false);
                    let what = format!(
                        "fast {} {:?} (certificate proven: {:?}), reference {} {:?} (proven: {:?})",
                        fast.status,
                        fast.samples,
                        fast.proven,
                        reference.status,
                        reference.samples,
                        reference.proven
                    );
                    if both && differ && proven {
                        report(format!("disagreement: {what}"));
                    } else if both && differ {
                        // A verified plan and an unproven "infeasible" at the same horizon:
                        // the plan stands, the solver's word was wrong.
                        *tally
                            .counts
                            .entry("disagreement, unproven side")
                            .or_default() += 1;
                        tally.explained.push(format!("case {index}: {what}"));
                    }
                    if reference.status == "solver_failure" {
                        *tally.counts.entry("reference solver_failure").or_default() += 1;
                        tally
                            .reference_failures
                            .push(format!("case {index}: {what}"));
                    }
                }
                Err(why) => report(format!("reference: {why}")),
            }
        }
        if let Ok(Some(outcome)) = replanned {
            *tally.counts.entry(outcome).or_default() += 1;
        }
    }
    println!(
        "soak: {cases} cases, seed {seed}, {} s; {} also on the reference path",
        started.elapsed().as_secs(),
        tally.reference_runs
    );
    tally.print();
    std::process::exit(if tally.bad.is_empty() { 0 } else { 1 });
}
