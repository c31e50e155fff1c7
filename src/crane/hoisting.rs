//! The crane with a prescribed rope length `l(t)` (`[[hoist]]`): its time-varying linear
//! model and the exact map of every sample interval.
//!
//! **The swing with a varying rope.** The payload (mass `m`) hangs at
//! `(x + l sin θ, −l cos θ)` with `x` the trolley and `l = l(t)` given. Its kinetic energy is
//! `T = m/2 (x'² + l'² + l² θ'² + 2 x' l' sin θ + 2 x' l θ' cos θ)`, the potential
//! `V = −m g l cos θ`. With `∂T/∂θ' = m (l² θ' + x' l cos θ)` and
//! `∂T/∂θ = m (x' l' cos θ − x' l θ' sin θ)`, Lagrange's equation
//! `d/dt ∂T/∂θ' − ∂T/∂θ + ∂V/∂θ = 0` is `m (l² θ'' + 2 l l' θ' + x'' l cos θ + g l sin θ) = 0`:
//!
//! ```text
//! l θ'' + 2 l' θ' + g sin θ + x'' cos θ = 0,
//! ```
//!
//! linearized (`sin θ ≈ θ`, `cos θ ≈ 1`, `x'' = a`): `l θ'' + 2 l' θ' + g θ = −a`. The
//! pendulum block is then `(θ, ω)' = A(t) (θ, ω) + B(t) a` with
//!
//! ```text
//! A(t) = [[0, 1], [−g/l, −2 l'/l]],   B(t) = [0, −1/l]ᵀ.
//! ```
//!
//! Lifting (`l' < 0`) makes the `ω` term negative damping: it pumps energy into the swing;
//! lowering damps it. Rest (`θ = ω = 0`, `a = 0`) stays rest whatever `l` does.
//!
//! **The stage maps.** With the input held over `[t_k, t_{k+1}]`, the state's transition is
//! `q_{k+1} = G_k q_k + H_k u_k` with `[G_k H_k] ` the top rows of `Y(t_{k+1})` for the
//! augmented system `Y' = [[A_q(t), B_q(t)], [0, 0]] Y`, `Y(t_k) = I` (`A_q`, `B_q` the whole
//! crane's, [`ContinuousModel::driven`] of the block above). Where the rope is still over the
//! whole interval this is the matrix exponential of today's model ([`zero_order_hold`]);
//! where it moves, Gauss–Legendre collocation ([`crate::crane::gauss_legendre`], order 6
//! with step doubling to 1e-13), on each piece of the interval between the profile's
//! breakpoints, where `l` is a polynomial and `A_q`, `B_q` are smooth. After the last hoist
//! move the rope keeps its final length and every map is that length's exponential.

use crate::crane::discretize::{zero_order_hold, AffineStep, DiscreteModel};
use crate::crane::gauss_legendre::transition;
use crate::crane::model::{ContinuousModel, ModelKind, Pendulum};
use crate::problem::{Problem, RopeProfile};
use nalgebra::{DMatrix, DVector};

/// The pendulum block on a rope of length `l` (m) changing at `l'` (m/s) (module docs).
pub fn pendulum(l: f64, rate: f64, gravity: f64) -> Pendulum {
    Pendulum {
        a: DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -gravity / l, -2.0 * rate / l]),
        b: DVector::from_vec(vec![0.0, -1.0 / l]),
    }
}

/// The linearized crane at time `t` of `profile`.
pub fn model_at(kind: ModelKind, profile: &RopeProfile, gravity: f64, t: f64) -> ContinuousModel {
    let (l, rate, _) = profile.at(t);
    ContinuousModel::driven(kind, &pendulum(l, rate, gravity))
}

/// The maps of a problem with hoisting: one per sample interval until the last hoist move
/// has ended, then the final length's.
#[derive(Debug, Clone, PartialEq)]
pub struct StageMaps {
    /// `q_{k+1} = G_k q_k + H_k u_k` for `k < stages.len()` (the constants are 0), up to the
    /// last hoist move's end or the horizon cap, whichever is first.
    pub stages: Vec<AffineStep>,
    /// The model at the final rope length, for every later interval.
    pub after: DiscreteModel,
}

impl StageMaps {
    /// The maps of `problem`'s rope profile and input model.
    pub fn of(problem: &Problem) -> Self {
        let profile = problem.rope_profile();
        let (kind, g) = (problem.model_kind(), problem.crane.gravity);
        let t = problem.planner.sample_period;
        let still = |length: f64| {
            zero_order_hold(
                &ContinuousModel::driven(kind, &Pendulum::single(length, g)),
                t,
            )
        };
        let after = still(profile.final_length());
        // No horizon past the cap is ever built: a hoist that ends later needs no maps there
        // (the lower bound already says no plan).
        let count = ((profile.end_time() / t).ceil() as usize).min(problem.max_samples());
        let breakpoints = profile.breakpoints();
        // Still intervals in a row share their length: one exponential for all of them.
        let mut held: Option<(f64, DiscreteModel)> = None;
        let stages = (0..count)
            .map(|k| {
                let (from, to) = (k as f64 * t, (k + 1) as f64 * t);
                let map = if profile.is_still(from, to) {
                    let length = profile.length(from);
                    match &held {
                        Some((l, map)) if *l == length => map.clone(),
                        _ => held.insert((length, still(length))).1.clone(),
                    }
                } else {
                    moving(kind, &profile, g, from, to, &breakpoints)
                };
                let n = map.g.nrows();
                AffineStep {
                    g: map.g,
                    h: map.h,
                    c: DVector::zeros(n),
                }
            })
            .collect();
        StageMaps { stages, after }
    }

    /// `G_k`.
    pub fn g(&self, k: usize) -> &DMatrix<f64> {
        self.stages.get(k).map_or(&self.after.g, |s| &s.g)
    }

    /// `H_k`.
    pub fn h(&self, k: usize) -> &DVector<f64> {
        self.stages.get(k).map_or(&self.after.h, |s| &s.h)
    }

    /// The maps from sample `m` on: those of the same profile on the hoist moves' clock
    /// `m T` later ([`crate::problem::HoistClock`]), whose interval `k` is this one's
    /// `m + k`. A replan takes them instead of discretizing the rope again.
    pub fn from_sample(&self, m: usize) -> StageMaps {
        StageMaps {
            stages: self
                .stages
                .get(m..)
                .map_or_else(Vec::new, <[AffineStep]>::to_vec),
            after: self.after.clone(),
        }
    }
}

/// The maps from the start of interval `k` (of `sample_period` s, input model `kind`, gravity
/// `g`) on the rope `profile` to each of `offsets` into it: the check points between samples
/// ([`crate::planner::lp::intersample`]). Where the rope is still over the interval, the
/// matrix exponential of that length.
pub fn maps_into(
    (kind, g, sample_period): (ModelKind, f64, f64),
    profile: &RopeProfile,
    k: usize,
    offsets: &[f64],
) -> Vec<DiscreteModel> {
    let from = k as f64 * sample_period;
    if profile.is_still(from, from + sample_period) {
        let model = ContinuousModel::driven(kind, &Pendulum::single(profile.length(from), g));
        return offsets
            .iter()
            .map(|&tau| zero_order_hold(&model, tau))
            .collect();
    }
    // From one check point to the next, each map the previous one continued:
    // G(τ_i) = G(τ_i ← τ_{i−1}) G(τ_{i−1}), H(τ_i) = G(τ_i ← τ_{i−1}) H(τ_{i−1}) + H(τ_i ← τ_{i−1}).
    let breakpoints = profile.breakpoints();
    let mut maps: Vec<DiscreteModel> = Vec::with_capacity(offsets.len());
    let mut reached = 0.0;
    for &tau in offsets {
        let piece = moving(kind, profile, g, from + reached, from + tau, &breakpoints);
        let map = match maps.last() {
            None => piece,
            Some(before) => DiscreteModel {
                layout: piece.layout,
                sample_period: tau,
                g: &piece.g * &before.g,
                h: &piece.g * &before.h + &piece.h,
            },
        };
        maps.push(map);
        reached = tau;
    }
    maps
}

/// The map over `[from, to]` where the rope moves: the product of the transitions of the
/// pieces between breakpoints (module docs).
fn moving(
    kind: ModelKind,
    profile: &RopeProfile,
    gravity: f64,
    from: f64,
    to: f64,
    breakpoints: &[f64],
) -> DiscreteModel {
    let mut cuts = vec![from];
    cuts.extend(breakpoints.iter().copied().filter(|&b| b > from && b < to));
    cuts.push(to);
    let layout = model_at(kind, profile, gravity, from).layout;
    let n = layout.dim();
    let augmented = |t: f64| {
        let model = model_at(kind, profile, gravity, t);
        let mut m = DMatrix::zeros(n + 1, n + 1);
        m.view_mut((0, 0), (n, n)).copy_from(&model.a);
        m.view_mut((0, n), (n, 1)).copy_from(&model.b);
        m
    };
    let phi = cuts
        .windows(2)
        .fold(DMatrix::identity(n + 1, n + 1), |phi, w| {
            // On the piece (w[0], w[1]) the profile is smooth; its ends are evaluated as limits
            // from inside by nudging the time a rounding step in (the collocation nodes are
            // interior anyway).
            transition(augmented, w[0], w[1]) * phi
        });
    DiscreteModel {
        layout,
        sample_period: to - from,
        g: phi.view((0, 0), (n, n)).into_owned(),
        h: phi.view((0, n), (n, 1)).column(0).into_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::{Crane, HoistMove, Limits};

    fn problem(kind: ModelKind, moves: Vec<HoistMove>, t: f64) -> Problem {
        let mut p = Problem::new(Crane::new(3.0, 9.8), 10.0, Limits::new(0.1, 2.0, 1.0), t);
        if kind == ModelKind::Jerk {
            p.limits.jerk = Some(2.0);
        }
        p.hoist = moves;
        p
    }

    #[test]
    fn the_maps_from_a_sample_on_are_those_of_the_problem_on_the_later_clock() {
        // A lift that starts 0.3 s in and a lowering after it: still, moving and still again.
        let p = problem(
            ModelKind::Jerk,
            vec![
                HoistMove::new(1.5, 0.5, 0.5).starting_at(0.3),
                HoistMove::new(2.5, 0.4, 0.3),
            ],
            0.05,
        );
        let maps = StageMaps::of(&p);
        assert!(maps.stages.len() > 100, "{}", maps.stages.len());
        let profile = p.rope_profile();
        for m in [0, 3, 40, 97, maps.stages.len() - 1, maps.stages.len() + 5] {
            let t = m as f64 * p.planner.sample_period;
            let mut later = p.clone();
            later.crane.rope_length = profile.length(t);
            later.hoist_clock = Some(crate::problem::HoistClock {
                initial_length: p.crane.rope_length,
                time: t,
            });
            let (own, moved) = (StageMaps::of(&later), maps.from_sample(m));
            for k in 0..maps.stages.len() + 3 {
                let differ = (own.g(k) - moved.g(k))
                    .amax()
                    .max((own.h(k) - moved.h(k)).amax());
                assert!(differ < 1e-12, "m = {m}, k = {k}: {differ:e}");
            }
        }
    }

    /// An independent integration of `q' = A(t) q + B(t) u` over `[from, to]` from `q`:
    /// classical RK4 on the state (not the transition matrix), `steps` equal steps.
    fn rk4(
        kind: ModelKind,
        profile: &RopeProfile,
        from: f64,
        to: f64,
        q: &DVector<f64>,
        u: f64,
        steps: usize,
    ) -> DVector<f64> {
        let f = |t: f64, q: &DVector<f64>| {
            let m = model_at(kind, profile, 9.8, t);
            &m.a * q + &m.b * u
        };
        let h = (to - from) / steps as f64;
        let mut q = q.clone();
        for i in 0..steps {
            let t = from + i as f64 * h;
            let k1 = f(t, &q);
            let k2 = f(t + h / 2.0, &(&q + &k1 * (h / 2.0)));
            let k3 = f(t + h / 2.0, &(&q + &k2 * (h / 2.0)));
            let k4 = f(t + h, &(&q + &k3 * h));
            q += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        }
        q
    }

    #[test]
    fn where_the_rope_is_still_the_maps_are_the_matrix_exponential() {
        // The lift starts at 1 s: the first 50 maps are those of 3 m, and after it ends
        // (6 s) those of 1 m; the collocation of a still interval agrees with them too.
        let p = problem(
            ModelKind::Acceleration,
            vec![HoistMove::new(1.0, 0.5, 0.5).starting_at(1.0)],
            0.02,
        );
        let maps = StageMaps::of(&p);
        assert_eq!(maps.stages.len(), 300);
        let at = |l: f64| {
            zero_order_hold(
                &ContinuousModel::crane(ModelKind::Acceleration, l, 9.8),
                0.02,
            )
        };
        assert_eq!(maps.g(10), &at(3.0).g);
        assert_eq!(maps.g(400), &at(1.0).g);
        let profile = p.rope_profile();
        let collocated = moving(ModelKind::Acceleration, &profile, 9.8, 0.2, 0.22, &[]);
        assert!((collocated.g - at(3.0).g).amax() < 1e-13);
        assert!((collocated.h - at(3.0).h).amax() < 1e-13);
    }

    #[test]
    fn where_the_rope_moves_the_maps_match_an_independent_integrator() {
        // Lifting and lowering, across the profile's breakpoints, both input models: the map
        // applied to a state and an input equals RK4 on the state with 4096 steps to 1e-10.
        for kind in [ModelKind::Acceleration, ModelKind::Jerk] {
            let p = problem(
                kind,
                vec![HoistMove::new(1.0, 0.5, 0.5), HoistMove::new(2.2, 0.8, 1.0)],
                0.05,
            );
            let maps = StageMaps::of(&p);
            let profile = p.rope_profile();
            let n = maps.after.g.nrows();
            for k in [0, 19, 20, 50, 79, 80, 100, 104, maps.stages.len() - 1] {
                let q = DVector::from_fn(n, |i, _| 0.3 - 0.17 * i as f64);
                let u = 0.7;
                let (from, to) = (k as f64 * 0.05, (k + 1) as f64 * 0.05);
                let got = maps.g(k) * &q + maps.h(k) * u;
                let want = rk4(kind, &profile, from, to, &q, u, 4096);
                let scale = want.amax().max(1.0);
                assert!(
                    (&got - &want).amax() < 1e-10 * scale,
                    "{kind:?} k = {k}: {got} vs {want}"
                );
                assert!(!profile.is_still(from, to), "k = {k} moves");
            }
        }
    }

    #[test]
    fn the_check_point_maps_chained_are_the_maps_to_each_check_point() {
        // Interval 21 of the lift moves (across its breakpoint at 1 s for T = 0.05 s with a
        // 1.02 s start): each chained map equals the direct map from the interval's start.
        let p = problem(
            ModelKind::Jerk,
            vec![HoistMove::new(1.0, 0.5, 0.5).starting_at(0.02)],
            0.05,
        );
        let profile = p.rope_profile();
        let offsets = [0.01, 0.02, 0.035, 0.045];
        let from = 20.0 * 0.05;
        let chained = maps_into((ModelKind::Jerk, 9.8, 0.05), &profile, 20, &offsets);
        for (map, &tau) in chained.iter().zip(&offsets) {
            let direct = moving(
                ModelKind::Jerk,
                &profile,
                9.8,
                from,
                from + tau,
                &profile.breakpoints(),
            );
            assert!((&map.g - &direct.g).amax() < 1e-12, "G at {tau}");
            assert!((&map.h - &direct.h).amax() < 1e-12, "H at {tau}");
        }
    }

    #[test]
    fn lifting_pumps_the_swing_and_lowering_damps_it() {
        // A free swing (no input) over the whole move: its energy-like amplitude
        // θ² + (l/g) ω² grows while lifting and shrinks while lowering.
        let amplitude = |moves: Vec<HoistMove>| {
            let p = problem(ModelKind::Acceleration, moves, 0.05);
            let maps = StageMaps::of(&p);
            let profile = p.rope_profile();
            let mut q = DVector::from_vec(vec![0.0, 0.0, 0.05, 0.0]);
            for k in 0..maps.stages.len() {
                q = maps.g(k) * q;
            }
            let l = profile.final_length();
            let start = 0.05f64;
            ((q[2] * q[2] + l / 9.8 * q[3] * q[3]).sqrt()) / start
        };
        assert!(amplitude(vec![HoistMove::new(1.0, 0.5, 0.5)]) > 1.2);
        assert!(amplitude(vec![HoistMove::new(5.0, 0.5, 0.5)]) < 0.9);
    }
}
