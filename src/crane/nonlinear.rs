//! The nonlinear crane, paper eq. (1): `l θ'' + cos θ x'' + g sin θ = 0`, driven by the
//! trolley's acceleration, integrated with classical fixed-step RK4.
//!
//! The state is `[x, v, θ, ω, a]` with `x' = v`, `v' = a`, `θ' = ω`,
//! `ω' = −(g/l) sin θ − (cos θ / l) a`, and `a' = j` (constant `j` over a step; in the
//! acceleration model `a` is the held input and `j = 0`). With hoisting the rope is the
//! problem's `l(t)` and `ω' = −(g sin θ + cos θ a + 2 l' ω)/l` ([`crate::crane::hoisting`]
//! derives it). [`step_map`] linearizes one sample interval of this flow for the
//! successive-linearization planner ([`crate::planner::refine`]).

use crate::crane::closed_form::CraneState;
use crate::crane::discretize::AffineStep;
use crate::crane::model::ModelKind;
use crate::crane::rk4;
use crate::problem::{Problem, RopeProfile};
use nalgebra::{DMatrix, DVector};

/// Fewest RK4 steps per sample interval in planning.
pub const SUBSTEPS: usize = 20;
/// Largest `w h` of a planning step (`w = √(g/l)`): at 0.02 the RK4 error per step is
/// about `0.02⁵/120 ≈ 3e-11` of the swing.
pub const STEP_RATE: f64 = 0.02;

/// RK4 steps per sample interval of `problem`: [`SUBSTEPS`], or more when the sample period
/// is long against the pendulum ([`STEP_RATE`]).
pub fn substeps(problem: &Problem) -> usize {
    let rate = problem.swing_frequency() * problem.planner.sample_period / STEP_RATE;
    SUBSTEPS.max(rate.ceil() as usize)
}

/// `[x, v, θ, ω, a]' = [v, a, ω, −(g sin θ + cos θ a + 2 l' ω)/l, j]` on a rope of length
/// `l` changing at `l'` (`rope = (l, l')`; `l' = 0` without hoisting).
fn rhs(y: &[f64; 5], jerk: f64, (l, rate): (f64, f64), g: f64) -> [f64; 5] {
    let [_, v, theta, omega, a] = *y;
    [
        v,
        a,
        omega,
        // Written as before hoisting existed, the rope's term apart: a still rope (`l' = 0`)
        // gives the fixed rope's numbers bit for bit.
        -(g / l) * theta.sin() - theta.cos() / l * a - 2.0 * rate * omega / l,
        jerk,
    ]
}

/// Advances `state` by `duration` under constant `jerk` with `substeps` RK4 steps.
pub fn flow(
    state: CraneState,
    jerk: f64,
    duration: f64,
    substeps: usize,
    l: f64,
    g: f64,
) -> CraneState {
    flow_on_rope(state, jerk, duration, substeps, |_| (l, 0.0), g)
}

/// [`flow`] on a rope whose length and rate at time `τ` into the flow are `rope(τ)`.
pub fn flow_on_rope(
    state: CraneState,
    jerk: f64,
    duration: f64,
    substeps: usize,
    rope: impl Fn(f64) -> (f64, f64),
    g: f64,
) -> CraneState {
    let h = duration / substeps as f64;
    let mut y = [state.x, state.v, state.theta, state.omega, state.a];
    for i in 0..substeps {
        y = rk4::step(|tau, y| rhs(y, jerk, rope(tau), g), i as f64 * h, &y, h);
    }
    let [x, v, theta, omega, a] = y;
    CraneState {
        x,
        v,
        theta,
        omega,
        a,
    }
}

/// The model's state vector as a crane state, with input `u` (the held acceleration in the
/// acceleration model); returns the state and the jerk to hold.
fn with_input(kind: ModelKind, q: &DVector<f64>, u: f64) -> (CraneState, f64) {
    let (a, jerk) = match kind {
        ModelKind::Acceleration => (u, 0.0),
        ModelKind::Jerk => (q[4], u),
    };
    let s = CraneState {
        x: q[0],
        v: q[1],
        theta: q[2],
        omega: q[3],
        a,
    };
    (s, jerk)
}

fn to_vector(kind: ModelKind, s: &CraneState) -> DVector<f64> {
    let q = DVector::from_vec(vec![s.x, s.v, s.theta, s.omega]);
    match kind {
        ModelKind::Acceleration => q,
        ModelKind::Jerk => q.push(s.a),
    }
}

/// Sample interval `k` of the nonlinear flow on the problem's rope `rope` as a map of the
/// model's state and input.
pub fn step(
    problem: &Problem,
    rope: &RopeProfile,
    k: usize,
    q: &DVector<f64>,
    u: f64,
    substeps: usize,
) -> DVector<f64> {
    let t = problem.planner.sample_period;
    step_over(problem, rope, k as f64 * t, q, u, t, substeps)
}

/// The nonlinear flow from time `from` over `duration` with the input held, as a map of state
/// and input, on `rope` (the problem's [`Problem::rope_profile`]: still without hoisting, and
/// then the same numbers as [`flow`]).
fn step_over(
    problem: &Problem,
    rope: &RopeProfile,
    from: f64,
    q: &DVector<f64>,
    u: f64,
    duration: f64,
    substeps: usize,
) -> DVector<f64> {
    let kind = problem.model_kind();
    let (s, jerk) = with_input(kind, q, u);
    let at = |tau: f64| {
        let (l, rate, _) = rope.at(from + tau);
        (l, rate)
    };
    let state = flow_on_rope(s, jerk, duration, substeps, at, problem.crane.gravity);
    to_vector(kind, &state)
}

/// The affine map `q_{k+1} ≈ F(q̄, ū) + G (q − q̄) + H (u − ū)` of interval `k` (on `rope`) about
/// `(q̄, ū)`, with `G`, `H` from central differences of the RK4 flow (steps of `1e-7`).
pub fn step_map(
    problem: &Problem,
    rope: &RopeProfile,
    k: usize,
    q_bar: &DVector<f64>,
    u_bar: f64,
) -> AffineStep {
    let substeps = substeps(problem);
    let mut maps = linearize(q_bar, u_bar, |q, u| {
        vec![step(problem, rope, k, q, u, substeps)]
    });
    maps.swap_remove(0)
}

/// The maps of [`step_map`] from the start of interval `k` to each of its check points
/// `τ_i = i T / M`, `i = 1 … M−1` (`M = subintervals`; the limits between samples), from one
/// pass along it: each perturbed flow is integrated once, with `⌈S / M⌉` RK4 steps per
/// sub-interval (`S` = [`substeps`]), and read at every check point.
pub fn check_point_maps(
    problem: &Problem,
    rope: &RopeProfile,
    k: usize,
    q_bar: &DVector<f64>,
    u_bar: f64,
    subintervals: usize,
) -> Vec<AffineStep> {
    let t = problem.planner.sample_period;
    let h = t / subintervals as f64;
    let steps = substeps(problem).div_ceil(subintervals).max(1);
    linearize(q_bar, u_bar, |q, u| {
        let mut q = q.clone();
        (1..subintervals)
            .map(|i| {
                let from = k as f64 * t + (i - 1) as f64 * h;
                q = step_over(problem, rope, from, &q, u, h, steps);
                q.clone()
            })
            .collect()
    })
}

/// The affine maps about `(q̄, ū)` of every point `flows` returns, by central differences.
fn linearize(
    q_bar: &DVector<f64>,
    u_bar: f64,
    flows: impl Fn(&DVector<f64>, f64) -> Vec<DVector<f64>>,
) -> Vec<AffineStep> {
    let n = q_bar.len();
    let delta = 1e-7;
    let difference = |plus: Vec<DVector<f64>>, minus: Vec<DVector<f64>>| -> Vec<DVector<f64>> {
        plus.into_iter()
            .zip(minus)
            .map(|(p, m)| (p - m) / (2.0 * delta))
            .collect()
    };
    let f0 = flows(q_bar, u_bar);
    let mut g = vec![DMatrix::zeros(n, n); f0.len()];
    for j in 0..n {
        let (mut plus, mut minus) = (q_bar.clone(), q_bar.clone());
        plus[j] += delta;
        minus[j] -= delta;
        let columns = difference(flows(&plus, u_bar), flows(&minus, u_bar));
        for (g, column) in g.iter_mut().zip(&columns) {
            g.set_column(j, column);
        }
    }
    let h = difference(flows(q_bar, u_bar + delta), flows(q_bar, u_bar - delta));
    f0.into_iter()
        .zip(g)
        .zip(h)
        .map(|((f0, g), h)| {
            let c = &f0 - &g * q_bar - &h * u_bar;
            AffineStep { g, h, c }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::crane::closed_form::advance;

    #[test]
    fn small_swings_follow_the_linear_closed_form() {
        // At 1e-4 rad the nonlinearity is 1e-8 relative: RK4 agrees with the exact linear
        // solution to that order.
        let s = CraneState {
            theta: 1e-4,
            omega: -2e-4,
            a: 1e-3,
            ..Default::default()
        };
        let (l, g) = (1.2, 9.8);
        let nl = flow(s, 0.0, 0.5, 200, l, g);
        let lin = advance(s, 0.0, 0.5, l, g);
        assert!(
            (nl.theta - lin.theta).abs() < 1e-11,
            "{} vs {}",
            nl.theta,
            lin.theta
        );
        assert!((nl.x - lin.x).abs() < 1e-14);
    }

    #[test]
    fn the_check_point_maps_are_the_flow_and_its_linearization_to_each_check_point() {
        // About rest the nonlinear crane's linearization is the linear one: the map to
        // τ_i must be the ZOH model of length τ_i; about a wide swing each map must give
        // the flow to τ_i itself at the linearization point.
        use crate::crane::discretize::zero_order_hold;
        use crate::crane::model::ContinuousModel;
        use crate::problem::{Crane, Limits};
        for jerk in [None, Some(2.0)] {
            let mut p = Problem::new(Crane::new(1.2, 9.8), 1.0, Limits::new(0.1, 2.0, 1.0), 0.3);
            p.limits.jerk = jerk;
            let kind = p.model_kind();
            let continuous = ContinuousModel::crane(kind, 1.2, 9.8);
            let m = 5;
            let rest = DVector::zeros(kind.state_dim());
            let rope = p.rope_profile();
            let maps = check_point_maps(&p, &rope, 0, &rest, 0.0, m);
            assert_eq!(maps.len(), m - 1);
            for (i, map) in maps.iter().enumerate() {
                let tau = (i + 1) as f64 * 0.3 / m as f64;
                let exact = zero_order_hold(&continuous, tau);
                assert!((&map.g - &exact.g).amax() < 1e-7, "G at τ = {tau}");
                assert!((&map.h - &exact.h).amax() < 1e-7, "H at τ = {tau}");
                assert!(map.c.amax() < 1e-12);
            }
            let mut wide = rest.clone();
            wide[2] = 0.8;
            wide[3] = -0.5;
            let maps = check_point_maps(&p, &rope, 0, &wide, 0.7, m);
            for (i, map) in maps.iter().enumerate() {
                let tau = (i + 1) as f64 * 0.3 / m as f64;
                let there = step_over(&p, &rope, 0.0, &wide, 0.7, tau, 400);
                let at = map.apply(&wide, 0.7);
                assert!(
                    (&at - &there).amax() < 1e-9,
                    "at τ = {tau}: {at} vs {there}"
                );
            }
        }
    }
}
